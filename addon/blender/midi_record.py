"""Recording MIDI against an animation (SPEC 6, thesis B.4) in Blender: play
an Action, play music on a MIDI keyboard that fits it, and keep the pair as a
new piece of the example set with that Action as its take.

Plain step functions (``open_input``, ``start_take``, ``record_step``,
``finish_take``, ``close_input``) that the Record MIDI operator's modal timer
calls (``ops/midi_record_ops.py``) and that the tests drive directly in
background mode. The input and its recorder thread live in
``midimotion.midi_record.MidiRecordSession`` (no parsing or maths here).
Timeline: seconds since the Action's first frame, which is music time 0 of
the recorded song; the scene's frame range becomes the Action's, as Import
MIDI makes it the song's.

``state``: the open session (None when closed), whether the modal operator
runs (``modal``), whether the take started playback (``playing``, with the
scene's ``sync_mode`` to restore), and the take being recorded (``take``:
its armature, Action and the Action it replaced). It lives as long as
Blender runs, never in the .blend.
"""

import os
import tempfile

import bpy

from . import armature_io, compat, examples, songs
from .capture import free_path
from .core import error, midimotion, scene_fps
from ..midimotion import midi_record as mm_midi_record

FOLDER = "midi_recorded"

state = {"session": None, "modal": False, "playing": False, "take": None}


def session():
    """The open MidiRecordSession, or None."""
    return state["session"]


def input_choice(scene):
    """The MIDI input chosen in the panel, as the ``open`` arguments of a
    MidiRecordSession (or a LiveSession): {'source', 'port', 'path'}."""
    p = scene.midimotion_midi_record
    return {"source": p.source, "port": p.port if p.source == "alsa" else "",
            "path": bpy.path.abspath(p.raw_path) if p.source == "replay" else ""}


def open_input(scene, clock=None, script=None, jitter_s=0.0, disconnect_at_s=-1.0):
    """Opens and starts the input chosen in the panel (the fake's script,
    jitter, disconnection and clock are for tests)."""
    close_input()
    s = mm_midi_record.MidiRecordSession.open(clock=clock, script=script, jitter_s=jitter_s,
                                              disconnect_at_s=disconnect_at_s, **input_choice(scene))
    s.start()
    state["session"] = s
    return s


def close_input():
    s = state["session"]
    state["session"] = None
    state["take"] = None
    if s is not None:
        s.stop()


def why_not(context):
    """Why Record MIDI cannot start now ('' when it can), for the operator's poll."""
    from . import live  # live builds on this module

    if state["modal"]:
        return "A take is being recorded"
    if live.state["modal"]:
        return "A live dance is running"
    why = target(context)[2]
    return why[:1].upper() + why[1:]


def target(context):
    """(armature, Action, why not): what the take plays; `why` is '' when both are there."""
    action = context.scene.midimotion_midi_record.action
    obj = examples.take_armature(context)
    if action is None:
        return obj, None, "choose the Action to play against"
    if obj is None:
        return None, action, "choose the Example Set's armature (Bone Mapping) or make an armature active"
    return obj, action, ""


def _action_frames(action):
    start, end = action.frame_range
    return int(round(start)), max(int(round(start)) + 1, int(round(end)))


def start_take(context):
    """Plays the Action on the armature from its first frame after the
    count-in (the armature gets its own Action back when the take ends); the
    take ends at the Action's last frame. Returns the session's phase."""
    s = _require_session()
    obj, action, why = target(context)
    if why:
        raise error(why, field="action")
    scene = context.scene
    anim = obj.animation_data or obj.animation_data_create()
    previous, slot = anim.action, compat.action_slot(anim)
    state["take"] = {"object": obj.name, "action": action.name,
                      "previous": previous.name if previous is not None and previous != action else None,
                      "previous_slot": getattr(slot, "identifier", "")}
    if anim.action != action:
        anim.action = action
    if compat.action_slot(anim) is None:
        compat.set_action_slot(anim, compat.object_slot(action))
    first, last = _action_frames(action)
    state["take"].update(first=first, last=last)
    scene.frame_start, scene.frame_end = first, last
    scene.frame_current = first
    p = scene.midimotion_midi_record
    phase = s.begin_take(0.0, (last - first) / scene_fps(scene), count_in_s=p.count_in_s)
    if phase == "recording":
        _start_playback(context)
    return phase


def record_step(context):
    """One timer tick: advances the take (count-in -> recording -> done or
    disconnected, or 'stopped' when the user stopped playback) and starts or
    stops playback at the transitions."""
    s = state["session"]
    if s is None:
        return "idle"
    before = s.phase
    phase = s.tick()
    if before == "count_in" and phase == "recording":
        _start_playback(context)
        s.recorder.anchor(s.start_s)  # again, now that playback has started
    elif phase == "recording" and state["playing"] and not _screen_playing(context):
        state["playing"] = False
        return "stopped"  # the user stopped playback (Space): the take ends as on Esc
    if before in ("count_in", "recording") and phase not in ("count_in", "recording"):
        stop_playback(context)
    return phase


def _screen_playing(context):
    screen = getattr(context, "screen", None)
    return screen is not None and screen.is_animation_playing


def _start_playback(context):
    """Plays from the first frame in real time: the recorder's timeline runs
    on the clock, so "Play Every Frame" (which slows down when drawing is
    slow) becomes "Frame Dropping" for the take (restored afterwards)."""
    scene = context.scene
    scene.frame_current = scene.frame_start
    screen = getattr(context, "screen", None)
    if not bpy.app.background and screen is not None and not screen.is_animation_playing:
        if scene.sync_mode == "NONE":
            state["sync_mode"] = scene.sync_mode
            scene.sync_mode = "FRAME_DROP"
        bpy.ops.screen.animation_play()
        state["playing"] = True


def stop_playback(context):
    """Stops the playback the take started and restores the scene's sync mode."""
    screen = getattr(context, "screen", None)
    if state["playing"] and screen is not None and screen.is_animation_playing:
        bpy.ops.screen.animation_cancel(restore_frame=False)
    state["playing"] = False
    if state.get("sync_mode"):
        context.scene.sync_mode = state.pop("sync_mode")


def restore_action(info=None):
    """Gives the armature back the Action it had before the take (the take's
    Action played only while recording)."""
    info = info or state["take"]
    obj = bpy.data.objects.get(info["object"]) if info else None
    if obj is None or obj.animation_data is None:
        return
    previous = bpy.data.actions.get(info["previous"]) if info["previous"] else None
    if previous is None:
        return
    anim = obj.animation_data
    anim.action = previous
    if compat.action_slot(anim) is None:
        slots = [sl for sl in getattr(previous, "slots", ()) if sl.identifier == info["previous_slot"]]
        compat.set_action_slot(anim, slots[0] if slots else compat.object_slot(previous))


def _temporary_folder():
    return os.path.join(tempfile.gettempdir(), "midimotion_" + FOLDER)


def _folder():
    if bpy.data.filepath:
        return bpy.path.abspath("//" + FOLDER)
    return _temporary_folder()


def _write_kept(write, base, ext, warnings):
    """Writes a take's file with ``write(path)`` into the take folder; where
    that folder cannot be written (a .blend in a read-only folder), into the
    temporary folder instead, with a warning: a played take is never lost
    because its folder was not writable. Returns the path written."""
    try:
        path = free_path(_folder(), base, ext)
        write(path)
        return path
    except (midimotion.MidiMotionError, OSError) as exc:
        path = free_path(_temporary_folder(), base, ext)
        write(path)
        warnings.append("the take's folder could not be written (%s); saved as %s instead" % (exc, path))
        return path


def keep_song(scene, song, base, render_sound, warnings):
    """A take's notes kept: ``song`` (an io.Song) saved as a MIDI file named
    after ``base`` in the take folder (see _write_kept) and stored in the
    .blend as a song, as Import MIDI does (its sound rendered when
    ``render_sound``); what went wrong on the way is appended to
    ``warnings``. Returns (song PropertyGroup, native Song, path)."""
    path = _write_kept(lambda f: midimotion._core.io.write_midi(song, f), base, ".mid", warnings)
    song_pg, native = songs.import_song(scene, path)
    if bpy.data.filepath and not path.startswith(_temporary_folder()):
        song_pg.filepath = bpy.path.relpath(path)
    if not native.note_count:
        warnings.append("no notes were played during the take")
    if render_sound:
        try:
            songs.render_sound(scene, song_pg)
        except RuntimeError as exc:
            warnings.append("no sound: %s" % exc)
    return song_pg, native, path


def finish_take(context):
    """Ends the take (at the end frame, on Esc or after a disconnection):
    the notes so far are saved as a MIDI file at the panel's tempo, stored
    in the .blend as a song (as Import MIDI does, its sound rendered), and
    a new piece of the example set gets that song with the Action as its
    take. Returns {'piece', 'song', 'path' (the MIDI file), 'raw_path' (the
    raw recording, when kept), 'warnings'}."""
    s = _require_session()
    info = state["take"]
    if info is None:
        raise error("no take was started", field="take")
    stop_playback(context)
    scene = context.scene
    p = scene.midimotion_midi_record
    obj, action = bpy.data.objects.get(info["object"]), bpy.data.actions.get(info["action"])
    if obj is None or action is None:
        raise error("the armature or Action of the take was removed while recording", field="action")
    base = bpy.path.clean_name(action.name) or "take"
    out = s.end_take(bpm=p.bpm, name="%s (recorded)" % action.name)
    warnings = list(out["warnings"])
    raw_path = None
    if p.save_raw:  # first: the raw bytes are the take itself
        raw_path = _write_kept(lambda f: midimotion._core.io.write_raw_recording(out["raw"], f), base, ".mmraw",
                               warnings)
    song_pg, song, path = keep_song(scene, out["song"], base, p.render_sound, warnings)
    piece = examples.add_piece(scene, action.name, song_pg.name, 0)
    take = armature_io.take_from_action(scene, obj)
    fps = scene_fps(scene)
    # Music time 0 is the Action's first frame; the take starts at its first whole frame.
    offset_s = (info["first"] - armature_io.action_frames(obj)[0]) / fps
    restore_action(info)
    state["take"] = None
    index = len(scene.midimotion_examples.pieces) - 1
    examples.add_take(scene, index, take, "action:%s/%s" % (obj.name, action.name), offset_s, name=action.name)
    p.status = "%s: %d notes, %.2f s%s" % (song_pg.name, song.note_count, song.duration_s,
                                          " (input lost: kept what was recorded)"
                                          if out["status"]["state"] in ("disconnected", "failed") else "")
    return {"piece": piece, "song": song_pg, "path": path, "raw_path": raw_path, "warnings": warnings}


def _require_session():
    s = state["session"]
    if s is None:
        raise error("open the MIDI input first", field="device", kind="device")
    return s


def unregister():
    close_input()
    state["modal"] = False
