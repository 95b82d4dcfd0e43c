"""The Record MIDI operators: play an Action, play music on a MIDI keyboard
that fits it, and keep the pair as a new piece of the example set.

Thin: the work is in the step functions of ``blender/midi_record.py``, which
the modal operator's timer calls and the tests drive directly in background
mode.
"""

import bpy

from ..blender import midi_record
from ..blender.core import midimotion
from .poll import poll_message

TIMER_S = 1.0 / 30.0


class MIDIMOTION_OT_midi_inputs_refresh(bpy.types.Operator):
    """List the MIDI input ports of the ALSA sequencer"""
    bl_idname = "midimotion.midi_inputs_refresh"
    bl_label = "Refresh MIDI Inputs"

    def execute(self, context):
        from ..props import midi_record as props

        found = midimotion._core.capture.enumerate_midi()
        props.set_ports(found["devices"])
        self.report({"INFO"} if found["devices"] else {"WARNING"}, found["message"])
        return {"FINISHED"}


class MIDIMOTION_OT_midi_record(bpy.types.Operator):
    """Record MIDI against the Action: count-in, then the Action plays from its first frame while you play; it stops at the last frame or on Esc"""
    bl_idname = "midimotion.midi_record"
    bl_label = "Record MIDI"
    bl_options = {"REGISTER", "UNDO"}

    _timer = None

    @classmethod
    def poll(cls, context):
        return poll_message(cls, midi_record.why_not(context))

    def invoke(self, context, event):
        try:
            midi_record.open_input(context.scene)
            midi_record.start_take(context)
        except (midimotion.MidiMotionError, OSError, ValueError) as exc:
            if midi_record.state["take"] is not None:
                midi_record.restore_action()
            midi_record.close_input()
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        midi_record.state["modal"] = True
        self._timer = context.window_manager.event_timer_add(TIMER_S, window=context.window)
        context.window_manager.modal_handler_add(self)
        self.report({"INFO"}, "Recording from %s: playback starts in %.1f s (Esc stops)" % (
            midi_record.session().device_info["name"], context.scene.midimotion_midi_record.count_in_s))
        return {"RUNNING_MODAL"}

    def execute(self, context):
        return self.invoke(context, None)

    def modal(self, context, event):
        if midi_record.session() is None:
            return self._end(context, {"CANCELLED"})
        if event.type == "ESC" and event.value == "PRESS":
            return self._finish(context)
        if event.type == "TIMER":
            try:
                phase = midi_record.record_step(context)
            except (midimotion.MidiMotionError, OSError) as exc:
                self.report({"ERROR"}, str(exc))
                return self._finish(context)
            if phase not in ("count_in", "recording"):
                return self._finish(context)
            if context.area is not None:
                context.area.tag_redraw()
            return {"RUNNING_MODAL"} if phase == "count_in" else {"PASS_THROUGH"}
        return {"PASS_THROUGH"}

    def _finish(self, context):
        try:
            result = midi_record.finish_take(context)
        except (midimotion.MidiMotionError, OSError) as exc:
            self.report({"ERROR"}, str(exc))
            return self._end(context, {"CANCELLED"})
        for w in result["warnings"]:
            self.report({"WARNING"}, w)
        self.report({"INFO"}, "Added piece '%s' with song '%s'" % (result["piece"].name, result["song"].name))
        return self._end(context, {"FINISHED"})

    def _end(self, context, result):
        if self._timer is not None:
            context.window_manager.event_timer_remove(self._timer)
            self._timer = None
        midi_record.stop_playback(context)
        if midi_record.state["take"] is not None:  # the take was not kept: the armature gets its Action back
            midi_record.restore_action()
        midi_record.close_input()
        midi_record.state["modal"] = False
        return result

    def cancel(self, context):
        self._end(context, {"CANCELLED"})


CLASSES = (MIDIMOTION_OT_midi_inputs_refresh, MIDIMOTION_OT_midi_record)

