"""The Train sub-panel: settings, the Train button with progress, stored models."""

import bpy

from ..blender import compat, models
from .main_panel import SidebarPanel

ORDER = 30


class MIDIMOTION_UL_models(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.prop(item, "name", text="", emboss=False, icon="NETWORK_DRIVE")


class MIDIMOTION_PT_train(SidebarPanel, bpy.types.Panel):
    bl_label = "Train"
    bl_idname = "MIDIMOTION_PT_train"
    bl_parent_id = "MIDIMOTION_PT_main"
    bl_order = 30

    @classmethod
    def poll(cls, context):
        return hasattr(context.scene, "midimotion_train")

    def draw(self, context):
        scene = context.scene
        settings = scene.midimotion_train
        layout = self.layout
        col = layout.column(align=True)
        col.prop(settings, "model_name")
        col.prop(settings, "preset")
        col.prop(settings, "held_out_check")
        col.prop(settings, "hidden_units")
        col.prop(settings, "max_iterations")
        col.prop(settings, "seed")
        col.prop(settings, "weight_decay")
        col.prop(settings, "threads")
        if settings.running:
            compat.progress_bar(layout, settings, "progress", settings.progress,
                                "Training %d%% (Esc cancels)" % (100 * settings.progress))
        else:
            layout.operator("midimotion.train", icon="PLAY")
        from ..blender.core import WARNING_PREFIX
        from .main_panel import draw_report, draw_wrapped

        draw_report(layout, context, settings.status, WARNING_PREFIX)

        layout.label(text="Models in this file:")
        layout.template_list("MIDIMOTION_UL_models", "", scene, "midimotion_models", scene,
                             "midimotion_model_index", rows=2)
        pg = models.active_model(scene)
        if pg is not None:
            draw_wrapped(layout, context, pg.summary)
            # The held-out fidelity (training.held_out_lines), wrapped, its warnings marked.
            draw_report(layout, context, pg.held_out, "warning: ")
        row = layout.row(align=True)
        row.operator("midimotion.model_import", text="Load", icon="IMPORT")
        row.operator("midimotion.model_export", text="Export", icon="EXPORT")
        row.operator("midimotion.model_remove", text="", icon="X")
        row = layout.row(align=True)
        row.prop(settings, "show_piece")
        row.operator("midimotion.show_learned", text="Show Curves", icon="GRAPH")


CLASSES = (MIDIMOTION_UL_models, MIDIMOTION_PT_train)
