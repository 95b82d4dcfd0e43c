"""The Live Dance operator: the selected armature dances in the viewport to
the MIDI input, live, until Esc or a right-click; the arms then return to
their pose, and the notes and motion are kept when the panel says so.

Thin: the work is in the step functions of ``blender/live.py``, which the
modal operator's timer calls (60 times a second; each tick computes only the
frames since the last, so the UI never waits) and the tests drive directly
in background mode.
"""

import bpy

from ..blender import live
from ..blender.core import midimotion
from .poll import poll_message

TIMER_S = 1.0 / 60.0
STOP_EVENTS = ("ESC", "RIGHTMOUSE")
ERRORS = (midimotion.MidiMotionError, OSError, ValueError)


class MIDIMOTION_OT_live_dance(bpy.types.Operator):
    """Dance the selected armature live to the MIDI input with the chosen model; Esc or right-click stops, and the arms return to their pose"""
    bl_idname = "midimotion.live_dance"
    bl_label = "Live Dance"
    bl_options = {"REGISTER", "UNDO"}

    _timer = None

    @classmethod
    def poll(cls, context):
        if not hasattr(context.scene, "midimotion_live"):
            return False
        return poll_message(cls, live.why_not(context))

    def invoke(self, context, event):
        try:
            s, warnings = live.start(context)
        except ERRORS as exc:
            live.close()
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        for w in warnings:
            self.report({"WARNING"}, w)
        live.state["modal"] = True
        self._timer = context.window_manager.event_timer_add(TIMER_S, window=context.window)
        context.window_manager.modal_handler_add(self)
        self.report({"INFO"}, "Live Dance from %s: play (Esc or right-click stops)" % s.device_info["name"])
        return {"RUNNING_MODAL"}

    def execute(self, context):
        return self.invoke(context, None)

    def modal(self, context, event):
        if live.session() is None:
            return self._end(context, {"CANCELLED"})
        if event.type in STOP_EVENTS and event.value == "PRESS":
            return self._finish(context)
        if event.type == "TIMER":
            try:
                phase = live.step(context)
            except ERRORS as exc:
                self.report({"ERROR"}, str(exc))
                return self._finish(context)
            if phase != "recording":
                return self._finish(context)
            _redraw(context)
        return {"PASS_THROUGH"}

    def _finish(self, context):
        try:
            result = live.finish(context)
        except ERRORS as exc:
            self.report({"ERROR"}, str(exc))
            return self._end(context, {"CANCELLED"})
        for w in result["warnings"]:
            self.report({"WARNING"}, w)
        self.report({"INFO"}, result["summary"])
        return self._end(context, {"FINISHED"})

    def _end(self, context, result):
        if self._timer is not None:
            context.window_manager.event_timer_remove(self._timer)
            self._timer = None
        live.close()  # after finish() nothing is left open; otherwise the pose comes back
        live.state["modal"] = False
        _redraw(context)
        return result

    def cancel(self, context):
        self._end(context, {"CANCELLED"})


def _redraw(context):
    screen = getattr(context, "screen", None)
    for area in (screen.areas if screen is not None else ()):
        if area.type == "VIEW_3D":
            area.tag_redraw()


CLASSES = (MIDIMOTION_OT_live_dance,)
