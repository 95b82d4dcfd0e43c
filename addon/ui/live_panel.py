"""The Live Dance panel (3D View > Sidebar > MIDI Motion > Live Dance): pick
the model and the MIDI input (Record MIDI's), and dance the selected
armature live; what to keep when it stops."""

import bpy

from .main_panel import SidebarPanel, draw_wrapped
from .midi_record_panel import draw_midi_input

ORDER = 66


class MIDIMOTION_PT_live(SidebarPanel, bpy.types.Panel):
    bl_label = "Live Dance"
    bl_idname = "MIDIMOTION_PT_live"
    bl_parent_id = "MIDIMOTION_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        from ..blender import live as live_dance

        scene = context.scene
        layout = self.layout
        p, record = scene.midimotion_live, scene.midimotion_midi_record
        s = live_dance.session()
        col = layout.column()
        col.enabled = s is None
        col.prop_search(p, "model", scene, "midimotion_models")
        draw_midi_input(col, record)
        col.prop(p, "speed")
        col.prop(p, "seed")
        obj = context.active_object
        col.label(text="Armature: %s" % (obj.name if obj is not None and obj.type == "ARMATURE" else "none"),
                  icon="ARMATURE_DATA")
        row = col.row(align=True)
        row.prop(p, "keep_notes")
        row.prop(p, "keep_motion")
        sub = col.column()
        sub.enabled = p.keep_notes
        sub.prop(record, "bpm")
        sub.prop(record, "render_sound")
        if s is None:
            layout.operator("midimotion.live_dance", icon="PLAY")
        else:
            frame = s.latest()
            layout.label(text="Dancing: %.1f s, %d messages (Esc or right-click stops)"
                         % (frame["time_s"] if frame else 0.0, s.status()["messages"]), icon="REC")
        if p.status:
            draw_wrapped(layout, context, p.status, "INFO")


CLASSES = (MIDIMOTION_PT_live,)
