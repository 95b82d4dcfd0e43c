"""The Pose Map sub-panel: build settings, Build Pose Map with progress, the Pose Map tool."""

import bpy

from ..blender import posemap
from .main_panel import SidebarPanel

ORDER = 60


class MIDIMOTION_UL_pose_map_choices(bpy.types.UIList):
    """A tick and a name per Action or bone offered for the pose map."""

    def draw_item(self, _context, layout, _data, item, _icon, _active_data, _active_prop, _index):
        layout.prop(item, "use", text="")
        layout.label(text=item.name)


def _draw_lists(layout, settings):
    """The Action and bone lists (or, when a script named them, the names)."""
    if settings.actions or settings.bones:
        col = layout.column(align=True)
        col.prop(settings, "actions")
        col.prop(settings, "bones")
    if not settings.actions:
        layout.label(text="Actions")
        layout.template_list("MIDIMOTION_UL_pose_map_choices", "actions", settings, "action_choices", settings,
                             "action_index", rows=3)
    if not settings.bones:
        layout.label(text="Bones")
        layout.template_list("MIDIMOTION_UL_pose_map_choices", "bones", settings, "bone_choices", settings,
                             "bone_index", rows=4)
    layout.operator("midimotion.pose_map_lists", icon="FILE_REFRESH")


class MIDIMOTION_PT_pose_map(SidebarPanel, bpy.types.Panel):
    bl_label = "Pose Map"
    bl_idname = "MIDIMOTION_PT_pose_map"
    bl_parent_id = "MIDIMOTION_PT_main"
    bl_order = 60
    bl_options = {"DEFAULT_CLOSED"}

    @classmethod
    def poll(cls, context):
        return hasattr(context.scene, "midimotion_pose_map")

    def draw(self, context):
        settings = context.scene.midimotion_pose_map
        layout = self.layout
        _draw_lists(layout, settings)
        col = layout.column(align=True)
        col.prop(settings, "method")
        col.prop(settings, "neighbours")
        if settings.method == "isomap":
            col.prop(settings, "landmarks")
        if settings.running:
            row = layout.row()
            row.enabled = False
            row.prop(settings, "progress", text="Building (Esc cancels)", slider=True)
        else:
            layout.operator("midimotion.pose_map_build", icon="MESH_GRID")
        if settings.status:
            layout.label(text=settings.status)
        col = layout.column(align=True)
        col.prop(settings, "k")
        col.prop(settings, "tolerance_deg")
        col.operator("midimotion.pose_map", icon="HAND")
        obj = posemap.find_map(context)
        if obj is not None:
            layout.label(text="Map: %s" % obj.name)


CLASSES = (MIDIMOTION_UL_pose_map_choices, MIDIMOTION_PT_pose_map)
