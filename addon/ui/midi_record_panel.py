"""The Record MIDI panel (3D View > Sidebar > MIDI Motion > Record MIDI):
pick the MIDI input and the Action to play against, and record; the result
is a song in the .blend and a new piece of the example set with the Action
as its take."""

import bpy

from .main_panel import SidebarPanel

ORDER = 65


def draw_midi_input(layout, record):
    """The MIDI input chooser of Record MIDI (``scene.midimotion_midi_record``):
    the source and its port (with Refresh) or recording."""
    layout.prop(record, "source")
    if record.source == "alsa":
        row = layout.row(align=True)
        row.prop(record, "port", text="")
        row.operator("midimotion.midi_inputs_refresh", text="", icon="FILE_REFRESH")
    elif record.source == "replay":
        layout.prop(record, "raw_path")


class MIDIMOTION_PT_midi_record(SidebarPanel, bpy.types.Panel):
    bl_label = "Record MIDI"
    bl_idname = "MIDIMOTION_PT_midi_record"
    bl_parent_id = "MIDIMOTION_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        from ..blender import midi_record

        layout = self.layout
        p = context.scene.midimotion_midi_record
        s = midi_record.session()
        col = layout.column()
        col.enabled = s is None
        draw_midi_input(col, p)
        col.prop(p, "action")
        obj = midi_record.target(context)[0]
        col.label(text="Armature: %s" % (obj.name if obj is not None else "none"), icon="ARMATURE_DATA")
        col.prop(p, "count_in_s")
        col.prop(p, "bpm")
        row = col.row(align=True)
        row.prop(p, "render_sound")
        row.prop(p, "save_raw")
        if s is None:
            layout.operator("midimotion.midi_record", icon="REC")
        elif s.phase == "count_in":
            layout.label(text="Count-in: %.1f s" % s.count_in_left(), icon="TIME")
        else:
            st = s.status()
            layout.label(text="Recording: %d messages (Esc stops)" % st["messages"], icon="REC")
        if p.status:
            layout.label(text=p.status, icon="INFO")


CLASSES = (MIDIMOTION_PT_midi_record,)
