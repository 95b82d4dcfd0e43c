"""Sidebar panels of the Generate step: settings, performers, bone mapping."""

import bpy

from .bone_map import draw_bone_map
from .main_panel import SidebarPanel

ORDER = 60


class MIDIMOTION_UL_performers(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index=0):
        row = layout.row(align=True)
        row.prop(item, "use", text="")
        row.prop(item, "track", text="Track")
        row.prop(item, "armature", text="")


class MIDIMOTION_PT_generate(SidebarPanel, bpy.types.Panel):
    bl_label = "Generate"
    bl_idname = "MIDIMOTION_PT_generate"
    bl_parent_id = "MIDIMOTION_PT_main"
    bl_order = 60

    def draw(self, context):
        scene = context.scene
        settings = scene.midimotion_generate
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        col = layout.column()
        if hasattr(scene, "midimotion_models"):
            col.prop_search(settings, "model", scene, "midimotion_models")
        else:
            col.prop(settings, "model")
        if hasattr(scene, "midimotion_songs"):
            col.prop_search(settings, "song", scene, "midimotion_songs")
        else:
            col.prop(settings, "song")
        sub = col.column()
        sub.enabled = not any(p.use for p in settings.performers)
        sub.prop(settings, "track")
        if sub.enabled:
            from ..blender.generate import chosen_track
            from ..blender.songs import find_song

            index, name, why = chosen_track(find_song(scene, settings.song) if settings.song else None,
                                            settings.track)
            if settings.song:
                from .main_panel import draw_wrapped

                text = ("Dances to track %d %s (%s)" % (index, name, why)) if index is not None else why
                draw_wrapped(sub, context, text, "INFO")
        col.prop(settings, "speed")
        col.prop(settings, "seed")
        col.prop(settings, "variations")
        col.prop(settings, "wrist_exaggeration")
        col.prop(settings, "interpolation")
        col.prop(settings, "sparse_keys")
        sub = col.column()
        sub.enabled = not settings.sparse_keys
        sub.prop(settings, "reduce_keys")
        sub = col.column()
        sub.enabled = settings.reduce_keys or settings.sparse_keys
        sub.prop(settings, "tolerance_deg")
        col.prop(settings, "add_markers")
        col.prop(settings, "layering")
        layout.operator("midimotion.generate", icon="PLAY_SOUND")
        from ..blender.core import WARNING_PREFIX
        from .main_panel import draw_report

        draw_report(layout, context, settings.last_report, WARNING_PREFIX)


class MIDIMOTION_PT_generate_performers(SidebarPanel, bpy.types.Panel):
    """Several tracks at once, each on its own armature."""

    bl_label = "Performers"
    bl_idname = "MIDIMOTION_PT_generate_performers"
    bl_parent_id = "MIDIMOTION_PT_generate"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        settings = context.scene.midimotion_generate
        row = self.layout.row()
        row.template_list("MIDIMOTION_UL_performers", "", settings, "performers", settings, "performer_index", rows=3)
        col = row.column(align=True)
        col.operator("midimotion.performer_add", icon="ADD", text="")
        col.operator("midimotion.performer_remove", icon="REMOVE", text="")
        if not len(settings.performers):
            self.layout.label(text="Empty: the selected armature dances the track above", icon="INFO")


class MIDIMOTION_PT_generate_bones(SidebarPanel, bpy.types.Panel):
    """The active armature's bone mapping (shared with the Example Set)."""

    bl_label = "Bone Mapping"
    bl_idname = "MIDIMOTION_PT_generate_bones"
    bl_parent_id = "MIDIMOTION_PT_generate"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        draw_bone_map(self.layout, context.active_object)


CLASSES = (MIDIMOTION_UL_performers, MIDIMOTION_PT_generate, MIDIMOTION_PT_generate_performers,
           MIDIMOTION_PT_generate_bones)
