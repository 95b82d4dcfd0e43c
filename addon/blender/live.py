"""Live Dance in Blender (issue 15): the selected armature dances, in the
viewport, to MIDI as it is played, with a trained model; when it stops the
arms return to their pose from before, and the notes (a song of the .blend,
as Record MIDI keeps them) and the motion (a new Action) can be kept.

Plain step functions (``start``, ``step``, ``finish``, ``close``) that the
Live Dance operator's modal timer calls (``ops/live_ops.py``) and that the
tests drive directly in background mode. The MIDI input, its recorder thread
and the native causal generator live in ``midimotion.live.LiveSession``; the
input is the one chosen for Record MIDI (``midi_record.input_choice``), the
rig is read as Generate reads it (``generate.rig_arms``: the bone mapping and
the mapped bones' rest and pose), and the model's frame rate is the scene's.
Each step poses the six mapped arm bones from the newest frame, each in its
own rotation mode (the core solved them so); nothing is keyed while dancing.

Timeline: seconds since the dance started (the session's); frame 0 of the
kept Action is the scene frame that was current then.

``state``: the open session (None when closed), whether the modal operator
runs (``modal``) and the dance (``dance``: the armature's name, its mapped
bones, their rotation modes and their pose from before, the start frame and
the model's name). It lives as long as Blender runs, never in the .blend.
"""

import numpy as np

import bpy

from . import generate, keyframes, midi_record, models, posemap, rig
from .core import error, midimotion, scene_fps
from ..midimotion import live as mm_live
from ..midimotion import training as mm_training

state = {"session": None, "modal": False, "dance": None}

# Name of the kept Actions (Blender numbers clashes); tagged as MIDI Motion's.
ACTION_NAME = "Live Dance"


def session():
    """The open LiveSession, or None."""
    return state["session"]


def why_not(context):
    """Why Live Dance cannot start now ('' when it can), for the operator's poll."""
    if state["modal"]:
        return "A live dance is running"
    if midi_record.state["modal"]:
        return "A MIDI take is being recorded"
    obj = context.active_object
    if obj is None or obj.type != "ARMATURE":
        return "Select the armature to dance"
    if not context.scene.midimotion_live.model:
        return "Choose a trained model"
    return ""


def _armature(context):
    obj = context.active_object
    if obj is None or obj.type != "ARMATURE":
        raise error("select the armature to dance (the active object is %s)"
                    % ("none" if obj is None else "%r, a %s" % (obj.name, obj.type.lower())), "armature")
    return obj


def _model(scene):
    """The chosen model and a warning when it was not trained to hear music live."""
    name = scene.midimotion_live.model
    if not name:
        raise error("choose a trained model for Live Dance (Train, or import one)", "model")
    model = models.load_model(scene, name)
    preset = mm_training.preset_of(model)
    if int(model.learn.peak_rows) == 1:
        raise error("model %r (the %s method) places its peaks at the onsets of a whole song, which a live dance "
                    "does not know in advance; train with the Causal (Live) method for Live Dance" % (name, preset),
                    "model")
    warnings = []
    if preset != "causal":
        warnings.append("model %r was trained with the %s method, on whole songs: live it hears only the music "
                        "so far, so it follows its performer less well; train with the Causal (Live) method for "
                        "Live Dance" % (name, preset))
    return model, warnings


def _params(scene):
    """The dance's GenerateParams: the panel's speed and seed, Generate's wrist exaggeration, the scene's fps."""
    live = scene.midimotion_live
    return generate.make_params(scene, {"speed": live.speed,
                                        "wrist_exaggeration": scene.midimotion_generate.wrist_exaggeration},
                                live.seed)


def start(context, clock=None, script=None, jitter_s=0.0, disconnect_at_s=-1.0):
    """Opens the chosen MIDI input and starts the dance on the active armature
    (the fake's script, jitter, disconnection and clock are for tests).
    Everything is checked before the input opens. Returns (session,
    warnings); raises MidiMotionError naming what is missing."""
    close()
    scene = context.scene
    obj = _armature(context)
    model, warnings = _model(scene)
    arms = generate.rig_arms(obj)  # raises when the bone mapping is incomplete
    params = _params(scene)
    names = arms["rest"]["names"]
    s = mm_live.LiveSession.open(clock=clock, script=script, jitter_s=jitter_s, disconnect_at_s=disconnect_at_s,
                                 **midi_record.input_choice(scene))
    try:
        s.start(model, params, rig=arms["native"])
    except Exception:
        s.stop()
        raise
    state["session"] = s
    state["dance"] = {"object": obj.name, "names": names, "modes": arms["rest"]["rotation_modes"],
                      "pose": posemap.save_pose(obj, names[1:]), "frame": scene.frame_current,
                      "model": scene.midimotion_live.model}
    scene.midimotion_live.status = ""
    return s, warnings


def _dancer():
    info = state["dance"]
    obj = bpy.data.objects.get(info["object"]) if info else None
    if obj is None or obj.type != "ARMATURE":
        raise error("the dancing armature was removed", "armature")
    return obj, info


def pose_frame(obj, info, bones):
    """Poses the mapped arm bones from one frame's {role: rotation in the
    bone's mode} (what the core solved, in the modes read at the start)."""
    pose_bones = obj.pose.bones
    for role, values in bones.items():
        i = rig.ROLES.index(role)
        pb = pose_bones[info["names"][i]]
        setattr(pb, keyframes.rotation_property(info["modes"][i])[0], tuple(np.asarray(values, dtype=np.float64)))


def step(context, timeline_s=None):
    """One timer tick: the notes that arrived go to the dance, the frames up
    to the timeline's now (or `timeline_s`) are computed and the rig takes
    the newest pose. Returns the session's phase ('recording' while the
    dance goes on; 'idle' when no dance is open)."""
    s = state["session"]
    if s is None:
        return "idle"
    frame = s.tick(timeline_s)
    if frame is not None and frame["bones"]:
        obj, info = _dancer()
        pose_frame(obj, info, frame["bones"])
    return s.phase


def restore_pose():
    """The dancing armature's arm bones back in their pose from before the dance."""
    info = state["dance"]
    obj = bpy.data.objects.get(info["object"]) if info else None
    if obj is not None:
        posemap.restore_pose(obj, info["pose"])


def keep_motion(scene, obj, info, motion):
    """The dance's history as a new Action on the armature (bulk F-curve
    writes, a key per frame from the start frame), tagged as MIDI Motion's and
    with a fake user (a live take cannot be made again). The user's Action
    is never written: it moves, unchanged, onto an NLA track below, as
    Generate layers it. Returns the Action."""
    frames = info["frame"] + np.arange(np.asarray(motion["left"]).shape[0], dtype=np.float64)
    channels = keyframes.new_action("%s - %s" % (ACTION_NAME, info["model"]), slot_name=obj.name, generated=True)
    pose_bones = obj.pose.bones
    for role, values in motion["bones"].items():
        pb = pose_bones[info["names"][rig.ROLES.index(role)]]
        keyframes.write_bone_rotation(channels, pb, frames, np.asarray(values), interpolation="LINEAR",
                                      rotation_mode=motion["modes"][role])
    channels.action.use_fake_user = True
    keyframes.layer_user_action(obj)
    keyframes.assign_action(obj, channels)
    return channels.action


def finish(context):
    """Ends the dance (on Esc, right-click, or when the input vanished): the
    rig gets its pose back; with Keep Notes the notes are saved as a MIDI
    file and stored as a song (as Record MIDI does), with Keep Motion the
    motion becomes a new Action. Returns {'summary', 'warnings', 'song'
    (PropertyGroup or None), 'action' (or None), 'frames', 'notes'}."""
    s = state["session"]
    if s is None:
        raise error("no live dance is running", "dance")
    scene = context.scene
    live, record = scene.midimotion_live, scene.midimotion_midi_record
    obj, info = _dancer()
    out = s.stop(bpm=record.bpm, name="%s (%s)" % (ACTION_NAME, info["model"]))
    state["session"] = None
    restore_pose()
    warnings = list(out["warnings"])
    frames = int(np.asarray(out["motion"]["left"]).shape[0])
    result = {"song": None, "action": None, "frames": frames, "notes": int(out["song"].note_count),
              "warnings": warnings}
    if live.keep_notes:
        base = bpy.path.clean_name("live %s" % info["model"]) or "live"
        result["song"] = midi_record.keep_song(scene, out["song"], base, record.render_sound, warnings)[0]
    if live.keep_motion and frames:
        result["action"] = keep_motion(scene, obj, info, out["motion"])
    state["dance"] = None
    kept = [what for what in ("song %r" % result["song"].name if result["song"] else "",
                              "Action %r" % result["action"].name if result["action"] else "") if what]
    result["summary"] = "Live Dance: %d frames (%.1f s), %d notes%s%s" % (
        frames, frames / scene_fps(scene), result["notes"], "; kept " if kept else "", " and ".join(kept))
    if out["status"]["state"] in ("disconnected", "failed"):
        result["summary"] += " (input lost)"
    live.status = result["summary"]
    return result


def close():
    """Ends a dance without keeping anything: the input stops, the pose comes back."""
    s = state["session"]
    state["session"] = None
    if s is not None:
        try:
            s.stop()
        except midimotion.MidiMotionError:
            pass  # the input is gone either way; the pose still comes back
    restore_pose()
    state["dance"] = None


def unregister():
    close()
    state["modal"] = False
