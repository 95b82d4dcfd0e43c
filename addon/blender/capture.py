"""Live capture in Blender: the open device's session, the hand empties it
moves, and the takes it records into the example set.

Plain step functions (``open_session``, ``live_step``, ``calibrate_pose``,
``start_take``, ``finish_take``, ``close_session``) that the Capture
operators' modal timer calls (``ops/capture_ops.py``) and that the tests drive
directly in background mode. The device and its recorder thread live in
``midimotion.capture.CaptureSession`` (no maths or parsing here).

``state``: the open session (None when closed), whether the live view's
modal operator runs (``modal``) and was asked to stop (``stop``), and whether
the take started playback (``playing``). It lives as long as Blender runs,
never in the .blend.
"""

import os
import tempfile

import bpy

from . import examples, songs
from .core import error, midimotion
from ..midimotion import capture as mm_capture

EMPTY_NAMES = ("MIDI Motion Left Hand", "MIDI Motion Right Hand")

state = {"session": None, "modal": False, "stop": False, "playing": False}


def session():
    """The open CaptureSession, or None."""
    return state["session"]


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
    state["session"] = s
    _hand_empties(scene)
    return s


def close_session():
    s = state["session"]
    state["session"] = None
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
    s = state["session"]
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
            state["playing"] = True


def _stop_music(context):
    if state["playing"] and not bpy.app.background:
        screen = getattr(context, "screen", None)
        if screen is not None and screen.is_animation_playing:
            bpy.ops.screen.animation_cancel(restore_frame=False)
    state["playing"] = False


def calibrate_pose(scene, pose):
    """Stores the 'shoulders' or 'rest' pose; returns the calibration once both are in."""
    s = _require_session()
    s.capture_pose(pose)
    if "shoulders" in s.poses and "rest" in s.poses:
        return s.calibrate()
    return None


def target_piece(scene):
    """(piece index, song PG, why not) of the take to record: the example
    set's active piece and its song; ``why`` is '' when both are there."""
    ex = getattr(scene, "midimotion_examples", None)
    if ex is None or not len(ex.pieces):
        return None, None, "add a piece to the example set first"
    i = ex.piece_index
    if not 0 <= i < len(ex.pieces):
        return None, None, "choose a piece of the example set"
    song = songs.find_song(scene, ex.pieces[i].song)
    if song is None:
        return i, None, "the piece has no song in the scene"
    return i, song, ""


def start_take(context):
    """Starts recording a take to the active piece's song (count-in first)."""
    s = _require_session()
    i, song, why = target_piece(context.scene)
    if song is None:
        raise error(why, field="piece")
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
    i, song, why = target_piece(scene)
    if i is None:
        raise error(why, field="piece")
    info = s.end_take(fps=p.fps)
    source = "capture:%s" % s.device_info["name"]
    raw_path = _save_raw(scene, info["raw"], scene.midimotion_examples.pieces[i].name) if p.save_raw else None
    if raw_path:
        source = raw_path
    pg = examples.add_take(scene, i, info["take"], source, info["offset_s"], hands=p.hands)
    return pg, [w["message"] for w in info["warnings"]]


def free_path(folder, base, ext):
    """A file name ``<base>_NNN<ext>`` in ``folder`` (made if missing) that is
    not taken yet (nothing is overwritten)."""
    os.makedirs(folder, exist_ok=True)
    n = 1
    while os.path.exists(os.path.join(folder, "%s_%03d%s" % (base, n, ext))):
        n += 1
    return os.path.join(folder, "%s_%03d%s" % (base, n, ext))


def _save_raw(scene, raw, piece_name):
    if bpy.data.filepath:
        folder = bpy.path.abspath("//capture")
    else:
        folder = os.path.join(tempfile.gettempdir(), "midimotion_capture")
    path = free_path(folder, bpy.path.clean_name(piece_name or "take"), ".mmraw")
    midimotion._core.io.write_raw_recording(raw, path)
    return bpy.path.relpath(path) if bpy.data.filepath else path


def _require_session():
    s = state["session"]
    if s is None:
        raise error("start the live view first", field="device", kind="device")
    return s


def why_not_live(context):
    """Why the live view's operators cannot run ("" when a device is open)."""
    return "" if state["session"] is not None else "Start the live view first"


def unregister():
    close_session()
    state["modal"] = False
