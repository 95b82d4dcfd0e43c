"""The Pose Map sub-panel: build settings, Build Pose Map with progress, the Pose Map tool."""

import bpy

from ..blender import posemap
from .main_panel import SidebarPanel

ORDER = 60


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
        col = layout.column(align=True)
        col.prop(settings, "actions")
        col.prop(settings, "bones")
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


CLASSES = (MIDIMOTION_PT_pose_map,)
