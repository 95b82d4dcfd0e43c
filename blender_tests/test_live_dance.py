"""Live Dance on the sample rigs, with the fake keyboard on a simulated clock:
each step poses the mapped arm bones (in each bone's rotation mode) from the
session's newest frame, so the rig moves; when the dance stops the bones are
back in their pose from before; the notes are kept as a song (a MIDI file
that reads back) and the motion as a new Action, when asked, and the user's
Action is never written; what is missing is said before the input opens.
Driven through the step functions the Live Dance operator's modal timer
calls (background mode has no event loop, so the test steps the timeline).
"""

import importlib
import json
import os
import types

import bpy
import numpy as np
import pytest

from blender_version import ADDON, action_fcurves

FPS = 30
ARM_ROLES = ("left_upper_arm", "left_forearm", "left_hand", "right_upper_arm", "right_forearm", "right_hand")


def _live():
    return importlib.import_module(ADDON + ".blender.live")


def _rotation(pb):
    prop = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(pb.rotation_mode,
                                                                                         "rotation_euler")
    return pb.rotation_mode, tuple(getattr(pb, prop))


def _scene(make_rigs, model_json, kind="metarig"):
    """A scene at FPS with a rig (active), the tiny model chosen and the fake keyboard."""
    mm = importlib.import_module(ADDON + ".midimotion")
    models = importlib.import_module(ADDON + ".blender.models")
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = FPS, 1.0
    scene.frame_current = 7
    rig = make_rigs.build(kind)
    bpy.context.view_layer.objects.active = rig
    models.store_model(scene, mm._core.learn.Model.from_json(model_json, "test"), "tiny")
    live = scene.midimotion_live
    live.model, live.seed, live.speed = "tiny", 2, "fast"
    live.keep_notes = live.keep_motion = False
    record = scene.midimotion_midi_record
    record.source, record.bpm, record.render_sound = "fake", 90.0, False
    return scene, rig, mm


def _arm_bones(rig):
    rig_mod = importlib.import_module(ADDON + ".blender.rig")
    names = rig_mod.mapping(rig)
    return [names[role] for role in ARM_ROLES]


def _dance(mm, frames, script):
    """Starts the dance on a simulated clock (the fake plays its script at
    once), then steps the timeline frame by frame; returns the session, the
    phases and each step's pose of the arm bones."""
    live = _live()
    s, warnings = live.start(bpy.context, clock=mm._core.capture.SimulatedClock(0.0), script=script)
    assert s.recorder.wait(10.0)
    phases, poses = [], []
    rig = bpy.context.active_object
    bones = _arm_bones(rig)
    for i in range(frames):
        phases.append(live.step(bpy.context, i / FPS))
        poses.append([_rotation(rig.pose.bones[b]) for b in bones])
    return s, warnings, phases, poses


def _script(mm):
    return mm._core.capture.fake_midi_script(notes=14, step_s=0.2, start_s=0.2)


@pytest.mark.parametrize("kind", ["metarig", "mixamo"])
def test_the_rig_dances_each_bone_in_its_mode_and_gets_its_pose_back(make_rigs, model_json, kind):
    scene, rig, mm = _scene(make_rigs, model_json, kind)
    bones = _arm_bones(rig)
    rig.pose.bones[bones[0]].rotation_quaternion = (0.9, 0.1, 0.2, 0.3)  # a pose of the user's, kept
    before = [_rotation(rig.pose.bones[b]) for b in bones]
    modes = [m for m, _ in before]
    actions_before = len(bpy.data.actions)
    bpy.context.view_layer.update()
    hand_before = np.array(rig.pose.bones[bones[2]].matrix)
    s, warnings, phases, poses = _dance(mm, 3 * FPS, _script(mm))
    assert set(phases) == {"recording"}
    assert any("Causal" in w for w in warnings), warnings  # the tiny model is a thesis one
    # Each step posed the bones from the newest frame, in their own modes.
    frame = s.latest()
    assert frame["frame"] == 3 * FPS - 1
    for name, role, (mode, value) in zip(bones, ARM_ROLES, poses[-1]):
        assert mode == rig.pose.bones[name].rotation_mode
        assert np.allclose(value, frame["bones"][role], atol=1e-6), (name, mode)
    moved = max(np.abs(np.subtract(p[1], b[1])).max() for p, b in zip(poses[-1], before))
    assert moved > 1e-3, "the arms did not move"
    assert len({tuple(np.round(p[0][1], 6)) for p in poses}) > 3, "the pose did not change from step to step"
    assert [m for m, _ in poses[-1]] == modes
    # The evaluated rig moved too (what the viewport draws).
    bpy.context.view_layer.update()
    assert np.abs(np.array(rig.pose.bones[bones[2]].matrix) - hand_before).max() > 1e-4
    result = _live().finish(bpy.context)
    assert [_rotation(rig.pose.bones[b]) for b in bones] == before
    assert result["song"] is None and result["action"] is None and len(bpy.data.actions) == actions_before
    assert result["frames"] == 3 * FPS and result["notes"] == 14
    assert "Live Dance: 90 frames" in scene.midimotion_live.status
    assert _live().session() is None


def _users_action(rig, bone):
    pb = rig.pose.bones[bone]
    for frame, angle in ((1, 0.0), (20, 0.5)):
        pb.rotation_quaternion = (np.cos(angle / 2), np.sin(angle / 2), 0.0, 0.0)
        pb.keyframe_insert("rotation_quaternion", frame=frame)
    action = rig.animation_data.action
    action.name = "Mine"
    return action, [tuple(k.co) for fc in action_fcurves(action) for k in fc.keyframe_points]


def test_the_notes_and_the_motion_are_kept_when_asked_and_the_users_action_is_not_written(make_rigs, model_json):
    scene, rig, mm = _scene(make_rigs, model_json)
    scene.midimotion_live.keep_notes = scene.midimotion_live.keep_motion = True
    bones = _arm_bones(rig)
    mine, keys = _users_action(rig, "spine.004")
    scene.frame_current = 7
    s, _warnings, _phases, poses = _dance(mm, 2 * FPS, _script(mm))
    history = poses
    result = _live().finish(bpy.context)
    live = _live()
    # The song: a MIDI file beside the temporary folder, stored as an imported song.
    song_pg = result["song"]
    assert song_pg.name in scene.midimotion_songs and song_pg.note_count == 14
    path = bpy.path.abspath(song_pg.filepath)
    back = mm._core.io.read_midi(path)
    assert back.note_count == 14 and back.summary()["tempo_map"][0]["bpm"] == pytest.approx(90.0, abs=1e-3)
    script = _script(mm)
    onsets = [t for t, st, v in zip(script["time_s"], script["status"], script["data2"]) if st & 0xF0 == 0x90 and v]
    assert np.abs(np.asarray(back.tracks[0].notes.onset_s) - onsets).max() <= 60.0 / 90.0 / 960
    # The motion: a new Action, ours, active, a key per frame from the start frame for each arm bone.
    action = result["action"]
    anim = rig.animation_data
    assert anim.action == action and action != mine and action.get("midimotion_generated")
    assert action.use_fake_user
    curves = {(fc.data_path, fc.array_index): fc for fc in action_fcurves(action)}
    for k, name in enumerate(bones):
        pb = rig.pose.bones[name]
        prop = live.keyframes.rotation_property(pb.rotation_mode)[0]
        for j in range(len(history[0][k][1])):
            fc = curves[(pb.path_from_id(prop), j)]
            co = np.array([tuple(p.co) for p in fc.keyframe_points])
            assert co.shape == (2 * FPS, 2) and co[0, 0] == 7.0 and co[-1, 0] == 7.0 + 2 * FPS - 1
            assert np.allclose(co[:, 1], [h[k][1][j] for h in history], atol=1e-6)
    # The user's Action: unchanged, playing below on an NLA track.
    assert [tuple(k.co) for fc in action_fcurves(mine) for k in fc.keyframe_points] == keys
    assert any(st.action == mine for t in anim.nla_tracks for st in t.strips)
    os.remove(path)


def test_what_is_missing_is_said_before_the_input_opens(make_rigs, model_json):
    scene, rig, mm = _scene(make_rigs, model_json)
    models = importlib.import_module(ADDON + ".blender.models")
    live = _live()
    err = mm._core.MidiMotionError
    scene.midimotion_live.model = ""
    with pytest.raises(err, match="choose a trained model") as e:
        live.start(bpy.context)
    assert e.value.field == "model"
    scene.midimotion_live.model = "gone"
    with pytest.raises(err, match="no model named 'gone'"):
        live.start(bpy.context)
    onsets = json.loads(model_json)
    onsets["learn"]["peak_rows"] = 1  # a fidelity model: peaks at the onsets of a whole song
    models.store_model(scene, mm._core.learn.Model.from_json(json.dumps(onsets), "fidelity"), "whole songs")
    scene.midimotion_live.model = "whole songs"
    with pytest.raises(err, match="Causal \\(Live\\) method") as e:
        live.start(bpy.context)
    assert e.value.field == "model"
    scene.midimotion_live.model = "tiny"
    bpy.ops.mesh.primitive_cube_add()
    with pytest.raises(err, match="select the armature") as e:
        live.start(bpy.context)
    assert e.value.field == "armature"
    bpy.context.view_layer.objects.active = rig
    for old, new in (("upper_arm.L", "Top.L"), ("forearm.L", "Mid.L"), ("hand.L", "End.L")):
        rig.data.bones[old].name = new
    with pytest.raises(err, match="bone mapping"):
        live.start(bpy.context)
    for old, new in (("upper_arm.L", "Top.L"), ("forearm.L", "Mid.L"), ("hand.L", "End.L")):
        rig.data.bones[new].name = old
    scene.midimotion_midi_record.source, scene.midimotion_midi_record.raw_path = "replay", ""
    with pytest.raises(err, match="raw MIDI recording") as e:
        live.start(bpy.context)
    assert e.value.field == "path"
    assert live.session() is None and live.state["dance"] is None


def test_the_operator_reports_a_missing_midi_input(make_rigs, model_json):
    mm = importlib.import_module(ADDON + ".midimotion")
    if not mm._core.capture.alsa_midi_available():
        pytest.skip("this build has no ALSA backend")
    if os.path.exists("/dev/snd/seq"):
        pytest.skip("this machine has an ALSA sequencer")
    scene, rig, mm = _scene(make_rigs, model_json)
    scene.midimotion_midi_record.source = "alsa"
    with pytest.raises(RuntimeError, match="/dev/snd/seq"):
        bpy.ops.midimotion.live_dance()
    assert _live().session() is None and not _live().state["modal"]


def test_poll_says_why_not(make_rigs, model_json):
    scene, rig, mm = _scene(make_rigs, model_json)
    assert bpy.ops.midimotion.live_dance.poll()
    scene.midimotion_live.model = ""
    assert not bpy.ops.midimotion.live_dance.poll()
    assert _live().why_not(bpy.context) == "Choose a trained model"
    scene.midimotion_live.model = "tiny"
    bpy.context.view_layer.objects.active = None
    assert _live().why_not(bpy.context) == "Select the armature to dance"


def test_record_midi_waits_while_a_live_dance_runs(make_rigs, model_json):
    midi_record = importlib.import_module(ADDON + ".blender.midi_record")
    _scene(make_rigs, model_json)
    live = _live()
    assert midi_record.why_not(bpy.context) != "A live dance is running"
    live.state["modal"] = True
    try:
        assert midi_record.why_not(bpy.context) == "A live dance is running"
        assert not bpy.ops.midimotion.midi_record.poll()
    finally:
        live.state["modal"] = False


def test_the_panel_draws_with_this_blenders_layout(make_rigs, model_json):
    from test_compat import _Layout

    scene, _rig, _mm = _scene(make_rigs, model_json)
    scene.midimotion_midi_record.source = "alsa"
    calls = []
    bpy.types.MIDIMOTION_PT_live.draw(types.SimpleNamespace(layout=_Layout(calls)), bpy.context)
    props = [a[1] for name, a, _kw in calls if name in ("prop", "prop_search")]
    assert {"model", "source", "port", "speed", "seed", "keep_notes", "keep_motion", "bpm"} <= set(props)
    ops = [a[:1] for name, a, _kw in calls if name == "operator"]
    assert ("midimotion.live_dance",) in ops and ("midimotion.midi_inputs_refresh",) in ops


def test_the_train_panel_offers_the_causal_method():
    scene = bpy.context.scene
    scene.midimotion_train.preset = "causal"
    models = importlib.import_module(ADDON + ".blender.models")
    music, _motion, learn = models.preset_params(scene)
    assert music.causal == 1 and learn.preset == 2 and music.note_cues == 1
