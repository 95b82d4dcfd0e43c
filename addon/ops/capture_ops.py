"""Capture operators: live view, calibration and recording takes into the
example set, all driven by one modal timer so the UI never blocks.

The work is in plain step functions (``open_session``, ``live_step``,
``calibrate_pose``, ``start_take``, ``finish_take``, ``close_session``) that the
operators call and that the tests drive directly in background mode. The
device and its recorder thread live in ``midimotion.capture.CaptureSession``
(no maths or parsing here).
"""

import os
import tempfile

import bpy

from ..blender.core import midimotion, report_errors
from ..midimotion import capture as mm_capture

EMPTY_NAMES = ("MIDI Motion Left Hand", "MIDI Motion Right Hand")
TIMER_S = 1.0 / 30.0

_state = {"session": None, "modal": False, "stop": False, "playing": False}


def session():
    """The open CaptureSession, or None."""
    return _state["session"]


# ---- step functions -----------------------------------------------------

def open_session(scene):
    """Opens and starts the device chosen in the scene's capture settings."""
    close_session()
    p = scene.midimotion_capture
    kwargs = {}
    if p.source == "fake":
        kwargs = dict(layout=p.fake_layout, rate_hz=p.fake_rate)
    s = mm_capture.CaptureSession.open(p.source, path=bpy.path.abspath(p.raw_path) if p.source == "replay"
                                       else p.device_path, baud=p.baud, **kwargs)
    s.start()
    _state["session"] = s
    _hand_empties(scene)
    return s


def close_session():
    s = _state["session"]
    _state["session"] = None
    if s is not None:
        s.stop()


def _hand_empties(scene):
    found = []
    for name, size in zip(EMPTY_NAMES, (0.06, 0.06)):
        obj = bpy.data.objects.get(name)
        if obj is None:
            obj = bpy.data.objects.new(name, None)
            obj.empty_display_type = "SPHERE"
            obj.empty_display_size = size
        if scene.collection.objects.get(name) is None:
            scene.collection.objects.link(obj)
        found.append(obj)
    return found


def live_step(context):
    """One timer tick: moves the hand empties to the newest positions and
    advances a take (count-in -> music -> done). Returns the take phase."""
    s = _state["session"]
    if s is None:
        return "idle"
    scene = context.scene
    p = scene.midimotion_capture
    latest = s.latest()
    world = mm_capture.body_to_blender(latest, p.shoulder_height)
    for obj, xyz in zip(_hand_empties(scene), world):
        obj.location = xyz
    before = s.phase
    phase = s.tick()
    if before == "count_in" and phase in ("recording", "done"):
        _start_music(context)
    if before in ("count_in", "recording") and phase in ("done", "disconnected"):
        _stop_music(context)
    return phase


def _start_music(context):
    scene = context.scene
    scene.frame_current = scene.frame_start
    window = getattr(context, "window", None)
    if window is not None and not bpy.app.background:
        screen = context.screen
        if screen is not None and not screen.is_animation_playing:
            bpy.ops.screen.animation_play()
            _state["playing"] = True


def _stop_music(context):
    if _state["playing"] and not bpy.app.background:
        screen = getattr(context, "screen", None)
        if screen is not None and screen.is_animation_playing:
            bpy.ops.screen.animation_cancel(restore_frame=False)
    _state["playing"] = False


def calibrate_pose(scene, pose):
    """Stores the 'shoulders' or 'rest' pose; returns the calibration once both are in."""
    s = _require_session()
    s.capture_pose(pose)
    if "shoulders" in s.poses and "rest" in s.poses:
        return s.calibrate()
    return None


def _target_piece(scene):
    ex = getattr(scene, "midimotion_examples", None)
    if ex is None or not len(ex.pieces):
        return None, None, "add a piece to the example set first"
    i = ex.piece_index
    if not 0 <= i < len(ex.pieces):
        return None, None, "choose a piece of the example set"
    from ..blender import songs

    song = songs.find_song(scene, ex.pieces[i].song)
    if song is None:
        return i, None, "the piece has no song in the scene"
    return i, song, ""


def start_take(context):
    """Starts recording a take to the active piece's song (count-in first)."""
    s = _require_session()
    i, song, why = _target_piece(context.scene)
    if song is None:
        raise mm_capture._error(why, field="piece")
    s.begin_take(duration_s=float(song.duration_s), count_in_s=context.scene.midimotion_capture.count_in_s)
    if context.scene.midimotion_capture.count_in_s <= 0:
        _start_music(context)
    return s.music_start_time


def finish_take(context):
    """Ends the take (at the song's end, on Esc or after a disconnection) and
    adds it to the active piece. Returns (take PG, warnings)."""
    s = _require_session()
    _stop_music(context)
    scene = context.scene
    p = scene.midimotion_capture
    i, song, why = _target_piece(scene)
    if i is None:
        raise mm_capture._error(why, field="piece")
    info = s.end_take(fps=p.fps)
    source = "capture:%s" % s.device_info["name"]
    raw_path = _save_raw(scene, info["raw"], scene.midimotion_examples.pieces[i].name) if p.save_raw else None
    if raw_path:
        source = raw_path
    from ..blender import examples

    pg = examples.add_take(scene, i, info["take"], source, info["offset_s"], hands=p.hands)
    return pg, [w["message"] for w in info["warnings"]]


def _save_raw(scene, raw, piece_name):
    if bpy.data.filepath:
        folder = bpy.path.abspath("//capture")
    else:
        folder = os.path.join(tempfile.gettempdir(), "midimotion_capture")
    os.makedirs(folder, exist_ok=True)
    base = bpy.path.clean_name(piece_name or "take")
    n = 1
    while os.path.exists(os.path.join(folder, "%s_%03d.mmraw" % (base, n))):
        n += 1
    path = os.path.join(folder, "%s_%03d.mmraw" % (base, n))
    midimotion._core.io.write_raw_recording(raw, path)
    return bpy.path.relpath(path) if bpy.data.filepath else path


def _require_session():
    s = _state["session"]
    if s is None:
        raise mm_capture._error("start the live view first", field="device", kind="device")
    return s


def _why_not_live(context):
    return "" if _state["session"] is not None else "Start the live view first"


# ---- operators ------------------------------------------------------------

def _poll_message(cls, text):
    if text and hasattr(cls, "poll_message_set"):
        cls.poll_message_set(text)
    return not text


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
        return _poll_message(cls, "" if not _state["modal"] else "The live view is already running")

    def invoke(self, context, event):
        try:
            open_session(context.scene)
        except (midimotion.MidiMotionError, OSError, ValueError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        _state["modal"] = True
        _state["stop"] = False
        self._timer = context.window_manager.event_timer_add(TIMER_S, window=context.window)
        context.window_manager.modal_handler_add(self)
        self.report({"INFO"}, "Live: %s" % session().device_info["name"])
        return {"RUNNING_MODAL"}

    def execute(self, context):
        return self.invoke(context, None)

    def modal(self, context, event):
        s = session()
        if s is None or _state["stop"]:
            return self._finish(context)
        if event.type == "ESC":
            if s.phase in ("count_in", "recording"):
                self._end_take(context)
                return {"RUNNING_MODAL"}
            return self._finish(context)
        if event.type == "TIMER":
            try:
                phase = live_step(context)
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
            pg, warnings = finish_take(context)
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
        close_session()
        _state["modal"] = False
        return {"CANCELLED"}


class MIDIMOTION_OT_capture_stop(bpy.types.Operator):
    """Stop the tracker and the live view"""
    bl_idname = "midimotion.capture_stop"
    bl_label = "Stop"

    @classmethod
    def poll(cls, context):
        return _poll_message(cls, _why_not_live(context))

    def execute(self, context):
        _state["stop"] = True
        if not _state["modal"]:
            close_session()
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
        return _poll_message(cls, _why_not_live(context))

    @report_errors
    def execute(self, context):
        cal = calibrate_pose(context.scene, self.pose)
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
        why = _why_not_live(context)
        if not why:
            s = session()
            if s.phase in ("count_in", "recording"):
                why = "A take is being recorded"
            else:
                why = _target_piece(context.scene)[2]
        return _poll_message(cls, why)

    @report_errors
    def execute(self, context):
        start_take(context)
        self.report({"INFO"}, "Recording: the music starts in %.1f s" % context.scene.midimotion_capture.count_in_s)
        return {"FINISHED"}


CLASSES = (MIDIMOTION_OT_capture_list, MIDIMOTION_OT_capture_live, MIDIMOTION_OT_capture_stop,
           MIDIMOTION_OT_capture_calibrate, MIDIMOTION_OT_capture_record)


def unregister():
    close_session()
    _state["modal"] = False
