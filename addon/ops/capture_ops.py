"""Capture operators: live view, calibration and recording takes into the
example set, all driven by one modal timer so the UI never blocks.

Thin: the work is in the step functions of ``blender/capture.py``, which
these call and the tests drive directly in background mode.
"""

import bpy

from ..blender import capture
from ..blender.core import midimotion, report_errors
from .poll import poll_message

TIMER_S = 1.0 / 30.0


class MIDIMOTION_OT_capture_list(bpy.types.Operator):
    """List the trackers that are connected (and how to get permission for them)"""
    bl_idname = "midimotion.capture_list"
    bl_label = "List Devices"

    def execute(self, context):
        found = midimotion._core.capture.enumerate()
        for d in found["devices"]:
            self.report({"INFO"}, "%s %s: %s%s" % (d["kind"], d["path"], d["name"],
                                                  "" if d["accessible"] else " (no permission: %s)" % d["hint"]))
        self.report({"INFO"} if found["devices"] else {"WARNING"}, found["message"])
        return {"FINISHED"}


class MIDIMOTION_OT_capture_live(bpy.types.Operator):
    """Start the tracker and show both hands live in the viewport (Esc stops; during a take, Esc ends it)"""
    bl_idname = "midimotion.capture_live"
    bl_label = "Start Live View"

    _timer = None

    @classmethod
    def poll(cls, context):
        return poll_message(cls, "" if not capture.state["modal"] else "The live view is already running")

    def invoke(self, context, event):
        try:
            capture.open_session(context.scene)
        except (midimotion.MidiMotionError, OSError, ValueError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        capture.state["modal"] = True
        capture.state["stop"] = False
        self._timer = context.window_manager.event_timer_add(TIMER_S, window=context.window)
        context.window_manager.modal_handler_add(self)
        self.report({"INFO"}, "Live: %s" % capture.session().device_info["name"])
        return {"RUNNING_MODAL"}

    def execute(self, context):
        return self.invoke(context, None)

    def modal(self, context, event):
        s = capture.session()
        if s is None or capture.state["stop"]:
            return self._finish(context)
        if event.type == "ESC":
            if s.phase in ("count_in", "recording"):
                self._end_take(context)
                return {"RUNNING_MODAL"}
            return self._finish(context)
        if event.type == "TIMER":
            try:
                phase = capture.live_step(context)
            except (midimotion.MidiMotionError, OSError) as exc:
                self.report({"ERROR"}, str(exc))
                return self._finish(context)
            if phase in ("done", "disconnected") and s.take_start_time is not None:
                self._end_take(context)
            if context.area is not None:
                context.area.tag_redraw()
        return {"PASS_THROUGH"}

    def _end_take(self, context):
        try:
            pg, warnings = capture.finish_take(context)
        except (midimotion.MidiMotionError, OSError) as exc:
            self.report({"ERROR"}, str(exc))
            return
        for w in warnings:
            self.report({"WARNING"}, w)
        self.report({"INFO"}, "Added take '%s' (%d frames, offset %.2f s)" % (pg.name, pg.frames, pg.offset_s))

    def _finish(self, context):
        if self._timer is not None:
            context.window_manager.event_timer_remove(self._timer)
            self._timer = None
        capture.close_session()
        capture.state["modal"] = False
        return {"CANCELLED"}


class MIDIMOTION_OT_capture_stop(bpy.types.Operator):
    """Stop the tracker and the live view"""
    bl_idname = "midimotion.capture_stop"
    bl_label = "Stop"

    @classmethod
    def poll(cls, context):
        return poll_message(cls, capture.why_not_live(context))

    def execute(self, context):
        capture.state["stop"] = True
        if not capture.state["modal"]:
            capture.close_session()
        return {"FINISHED"}


class MIDIMOTION_OT_capture_calibrate(bpy.types.Operator):
    """Take a calibration pose: hold it still for a moment before pressing"""
    bl_idname = "midimotion.capture_calibrate"
    bl_label = "Calibrate"

    pose: bpy.props.EnumProperty(items=(
        ("shoulders", "Shoulders", "Each hand's sensor touches its own shoulder"),
        ("rest", "Rest", "Both arms hang straight down"),
    ))

    @classmethod
    def poll(cls, context):
        return poll_message(cls, capture.why_not_live(context))

    @report_errors
    def execute(self, context):
        cal = capture.calibrate_pose(context.scene, self.pose)
        if cal is None:
            self.report({"INFO"}, "Pose '%s' stored; now the other one" % self.pose)
        else:
            self.report({"INFO"}, "Calibrated: arms %.2f m / %.2f m" % (cal.left_arm_length, cal.right_arm_length))
        return {"FINISHED"}


class MIDIMOTION_OT_capture_record(bpy.types.Operator):
    """Record a take to the active piece's song: count-in, then the song plays from the start (Esc ends early)"""
    bl_idname = "midimotion.capture_record"
    bl_label = "Record Take"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        why = capture.why_not_live(context)
        if not why:
            s = capture.session()
            if s.phase in ("count_in", "recording"):
                why = "A take is being recorded"
            else:
                why = capture.target_piece(context.scene)[2]
        return poll_message(cls, why)

    @report_errors
    def execute(self, context):
        capture.start_take(context)
        self.report({"INFO"}, "Recording: the music starts in %.1f s" % context.scene.midimotion_capture.count_in_s)
        return {"FINISHED"}


CLASSES = (MIDIMOTION_OT_capture_list, MIDIMOTION_OT_capture_live, MIDIMOTION_OT_capture_stop,
           MIDIMOTION_OT_capture_calibrate, MIDIMOTION_OT_capture_record)

