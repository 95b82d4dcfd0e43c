"""Generate onto the sample rigs: the hands go where the native core says, in
new Actions, nothing of the user's changed, one undo step, reduced keys
within their tolerance, quaternion and Euler bones.

A tiny model is trained in-test (the learn pipeline on the bundled synthetic
example set, few iterations: only the plumbing is under test here, not the
model's quality) and the held-out synthetic piece is danced to.
"""

import importlib
import math
import os

import bpy
import numpy as np
import pytest

from blender_version import ADDON, action_fcurves
HELD_OUT = os.path.join("examples", "synthetic", "songs", "synthetic_heldout.mid")
FPS = 30
MM_TOL = 1e-3  # metres: evaluated hand positions against the native targets


def _gen():
    return importlib.import_module(ADDON + ".blender.generate")


def _scene_with(make_rigs, repo_dir, model_json, kinds=("metarig",), moved=False):
    """Scene at FPS with the rigs, the held-out song and the model; settings filled in."""
    mm = importlib.import_module(ADDON + ".midimotion")
    models = importlib.import_module(ADDON + ".blender.models")
    scene = bpy.context.scene
    scene.render.fps = FPS
    scene.render.fps_base = 1.0
    scene.frame_start = 1
    rigs = []
    for kind in kinds:
        rig = make_rigs.build(kind)
        if moved:
            # Off the origin and turned: world and armature space differ.
            rig.location = (0.7, -0.4, 0.1)
            rig.rotation_euler = (0.0, 0.0, math.radians(25.0))
        rigs.append(rig)
    bpy.context.view_layer.update()
    result = bpy.ops.midimotion.import_midi(filepath=os.path.join(repo_dir, HELD_OUT), add_sound=False)
    assert "FINISHED" in result
    model = mm._core.learn.Model.from_json(model_json, "test")
    models.store_model(scene, model, "tiny")
    settings = scene.midimotion_generate
    settings.model = "tiny"
    settings.song = scene.midimotion_songs[len(scene.midimotion_songs) - 1].name
    settings.track = 1
    settings.speed = "fast"
    settings.seed = 3
    settings.variations = 1
    settings.interpolation = "LINEAR"
    settings.sparse_keys = False  # a key at every frame: what most tests here compare (sparse keys are the default)
    bpy.context.view_layer.objects.active = rigs[0]
    return scene, settings, rigs


def _native_targets(scene, settings, rig, seed):
    """The same generation through the API (no Blender writes): per side the
    armature-space wrist targets and where the IK put the wrist."""
    gen = _gen()
    songs = importlib.import_module(ADDON + ".blender.songs")
    models = importlib.import_module(ADDON + ".blender.models")
    song = songs.load_song(songs.find_song(scene, settings.song))
    track = song.tracks[settings.track]
    arms = gen.rig_arms(rig)
    opts = {"speed": settings.speed, "wrist_exaggeration": settings.wrist_exaggeration}
    _motion, _peaks, _report, solution, _s = gen.solve_variation(
        scene, arms, models.load_model(scene, settings.model), track.notes, int(track.program),
        float(song.duration_s), opts, seed)
    return arms, solution


def _world_hands(rig, bone_names, frames):
    """Evaluated world positions of the bones' heads at the frames."""
    scene = bpy.context.scene
    out = np.empty((len(frames), len(bone_names), 3))
    for i, f in enumerate(frames):
        scene.frame_set(int(f))
        mw = rig.matrix_world
        for j, name in enumerate(bone_names):
            out[i, j] = np.array(mw @ rig.pose.bones[name].head)
    return out


def _to_world(rig, points):
    m = np.array(rig.matrix_world)
    return points @ m[:3, :3].T + m[:3, 3]


@pytest.mark.parametrize("kind", ["metarig", "mixamo"])
def test_hands_reach_the_native_targets(make_rigs, repo_dir, model_json, kind):
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, (kind,), moved=(kind == "mixamo"))
    result = bpy.ops.midimotion.generate()
    assert result == {"FINISHED"}, settings.last_report
    action = rig.animation_data.action
    assert action is not None and action.name.startswith(settings.song)
    assert "seed 3" in action.name and "fast" in action.name

    arms, solution = _native_targets(scene, settings, rig, settings.seed)
    n = solution["left"]["targets"].shape[0]
    assert n > 5 * FPS  # the whole held-out piece, not a stub
    frames = np.linspace(0, n - 1, 25).astype(int)
    hands = [arms["map"]["left_hand"], arms["map"]["right_hand"]]
    got = _world_hands(rig, hands, scene.frame_start + frames)
    moved_somewhere = 0.0
    for j, side in enumerate(("left", "right")):
        sol = solution[side]
        target = _to_world(rig, sol["targets"][frames])
        wrist = _to_world(rig, sol["wrist"][frames])
        reachable = np.linalg.norm(target - wrist, axis=1) < 1e-9
        assert reachable.mean() > 0.8, "%s: most targets should be reachable" % side
        np.testing.assert_allclose(got[:, j][reachable], target[reachable], atol=MM_TOL)
        np.testing.assert_allclose(got[:, j], wrist, atol=MM_TOL)  # clamped ones too, where the IK put them
        moved_somewhere = max(moved_somewhere, float(np.ptp(got[:, j], axis=0).max()))
    assert moved_somewhere > 0.05  # the hands really move (metres)

    # Each arm bone was keyed in its own rotation mode.
    paths = {fc.data_path for fc in action_fcurves(action)}
    for role in ("left_upper_arm", "left_forearm", "left_hand", "right_upper_arm", "right_forearm", "right_hand"):
        pb = rig.pose.bones[arms["map"][role]]
        prop = "rotation_quaternion" if pb.rotation_mode == "QUATERNION" else "rotation_euler"
        assert pb.path_from_id(prop) in paths
    if kind == "mixamo":
        assert {rig.pose.bones[arms["map"]["left_forearm"]].rotation_mode,
                rig.pose.bones[arms["map"]["left_upper_arm"]].rotation_mode} == {"YZX", "XYZ"}


def _users_action_with_a_nod(rig):
    """The user's own Action: a head nod (spine.006, keyed at 1 and 20) and an
    arm key (forearm.L at 5)."""
    head = rig.pose.bones["spine.006"]
    head.rotation_quaternion = (1.0, 0.0, 0.0, 0.0)
    head.keyframe_insert("rotation_quaternion", frame=1)
    head.rotation_quaternion = (0.9, 0.43589, 0.0, 0.0)
    head.keyframe_insert("rotation_quaternion", frame=20)
    bone = rig.pose.bones["forearm.L"]
    bone.rotation_quaternion = (0.8, 0.6, 0.0, 0.0)
    bone.keyframe_insert("rotation_quaternion", frame=5)
    users = rig.animation_data.action
    users.name = "MyOwnAction"
    head.rotation_quaternion = bone.rotation_quaternion = (1.0, 0.0, 0.0, 0.0)
    return users


def _keys(action):
    return [tuple(k.co) for fc in action_fcurves(action) for k in fc.keyframe_points]


def _head_turn(rig, frames):
    """World matrices of the head bone at the frames (the nod)."""
    scene = bpy.context.scene
    out = []
    for f in frames:
        scene.frame_set(int(f))
        out.append(np.array(rig.matrix_world @ rig.pose.bones["spine.006"].matrix))
    return out


def test_generated_arms_layer_over_the_users_animation_and_undo_restores_it(make_rigs, repo_dir, model_json):
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    users = _users_action_with_a_nod(rig)
    users_keys = _keys(users)
    nod_before = _head_turn(rig, (1, 20))
    settings.variations = 3
    settings.add_markers = True
    assert settings.layering == "LAYER"  # the default
    names_before = {a.name for a in bpy.data.actions}
    markers_before = len(scene.timeline_markers)

    bpy.ops.ed.undo_push(message="before generate")
    # The UI pushes an undo step after an operator with UNDO; from Python that
    # is the third positional argument of the call.
    assert bpy.ops.midimotion.generate("EXEC_DEFAULT", True) == {"FINISHED"}
    new = sorted({a.name for a in bpy.data.actions} - names_before)
    assert len(new) == 3
    assert all(settings.song in n for n in new)
    assert sorted("seed %d" % s in " ".join(new) for s in (3, 4, 5)) == [True] * 3
    anim = rig.animation_data
    assert anim.action.name in new and "seed 3" in anim.action.name
    # The user's Action plays on an unmuted NLA track under ours, unchanged.
    user_tracks = [t for t in anim.nla_tracks if t.strips[0].action == users]
    assert len(user_tracks) == 1 and not user_tracks[0].mute
    assert not any(t.name == "[Action Stash]" for t in anim.nla_tracks)
    assert sum(1 for t in anim.nla_tracks if t.strips[0].action.name in new) == 2
    assert _keys(bpy.data.actions["MyOwnAction"]) == users_keys
    assert len(scene.timeline_markers) > markers_before
    # The generated Action holds the arm bones' channels only, so the head keeps nodding.
    arm_bones = {"upper_arm.L", "forearm.L", "hand.L", "upper_arm.R", "forearm.R", "hand.R"}
    assert {fc.data_path.split('"')[1] for fc in action_fcurves(anim.action)} == arm_bones
    nod_after = _head_turn(rig, (1, 20))
    np.testing.assert_allclose(nod_after[0], nod_before[0], atol=1e-6)
    np.testing.assert_allclose(nod_after[1], nod_before[1], atol=1e-6)
    assert np.abs(nod_after[1] - nod_after[0]).max() > 0.1  # it really nods

    # Regenerating replaces our layer: still one user track, our variations replaced.
    settings.seed = 11
    assert bpy.ops.midimotion.generate("EXEC_DEFAULT", True) == {"FINISHED"}
    anim = rig.animation_data
    assert "seed 11" in anim.action.name
    assert len(anim.nla_tracks) == 3  # the user's and two variations
    assert sum(1 for t in anim.nla_tracks if t.strips[0].action == users) == 1
    assert all("seed 1" in t.strips[0].action.name for t in anim.nla_tracks if t.strips[0].action != users)

    assert bpy.ops.ed.undo() == {"FINISHED"}
    assert bpy.ops.ed.undo() == {"FINISHED"}
    # Undo reloads the data: look everything up again.
    rig = bpy.data.objects["MetarigDancer"]
    assert {a.name for a in bpy.data.actions} == names_before
    assert rig.animation_data.action.name == "MyOwnAction"
    assert len(rig.animation_data.nla_tracks) == 0
    assert len(bpy.context.scene.timeline_markers) == markers_before
    assert _keys(bpy.data.actions["MyOwnAction"]) == users_keys


def test_replace_everything_keeps_the_users_action_on_a_muted_track_once(make_rigs, repo_dir, model_json):
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    users = _users_action_with_a_nod(rig)
    settings.layering = "REPLACE"
    for seed in (3, 4):  # regenerating stashes nothing more
        settings.seed = seed
        assert bpy.ops.midimotion.generate() == {"FINISHED"}
    anim = rig.animation_data
    assert "seed 4" in anim.action.name
    assert [(t.name, t.mute, t.strips[0].action) for t in anim.nla_tracks] == [("[Action Stash]", True, users)]
    nod = _head_turn(rig, (1, 20))
    np.testing.assert_allclose(nod[0], nod[1], atol=1e-6)  # only the arms play


def test_switching_between_layering_and_replace_mutes_and_unmutes_the_users_layer(make_rigs, repo_dir, model_json):
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    users = _users_action_with_a_nod(rig)
    assert bpy.ops.midimotion.generate() == {"FINISHED"}  # layered
    settings.layering = "REPLACE"
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    tracks = rig.animation_data.nla_tracks
    assert [(t.strips[0].action, t.mute) for t in tracks] == [(users, True)]
    nod = _head_turn(rig, (1, 20))
    np.testing.assert_allclose(nod[0], nod[1], atol=1e-6)  # replaced: the head is still
    settings.layering = "LAYER"
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    assert [(t.strips[0].action, t.mute) for t in rig.animation_data.nla_tracks] == [(users, False)]


def _with_arm_length(model_json, metres):
    """The model as if its performer's arms were ``metres`` long (examples
    read in the wrong units): retargeting then scales the motion far past
    the rig's reach."""
    import json

    data = json.loads(model_json)

    def visit(node):
        if isinstance(node, dict):
            if "arm_length" in node and "v_max" in node:
                node["arm_length"] = metres
            for value in node.values():
                visit(value)
        elif isinstance(node, list):
            for value in node:
                visit(value)

    visit(data)
    return json.dumps(data)


def test_generate_refuses_when_most_targets_are_out_of_reach(make_rigs, repo_dir, model_json):
    mm = importlib.import_module(ADDON + ".midimotion")
    models = importlib.import_module(ADDON + ".blender.models")
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    users = _users_action_with_a_nod(rig)
    models.store_model(scene, mm._core.learn.Model.from_json(_with_arm_length(model_json, 0.02), "test"), "wild")
    settings.model = "wild"
    actions_before = {a.name for a in bpy.data.actions}
    gen = _gen()
    with pytest.raises(ValueError, match=r"refusing to generate: .*\d+% of the left hand's wrist targets are out "
                                         r"of reach \(up to [\d.]+ m from the shoulder.*likely cause: the generated "
                                         r"motion is far larger"):
        gen.generate(bpy.context)
    # Nothing was written: the user's Action is still the active one, alone.
    assert {a.name for a in bpy.data.actions} == actions_before
    assert rig.animation_data.action == users and len(rig.animation_data.nla_tracks) == 0
    # Through the operator the refusal is an error report (an exception when called from Python).
    with pytest.raises(RuntimeError, match="refusing to generate"):
        bpy.ops.midimotion.generate()


def test_a_song_whose_notes_end_past_the_duration_limit_is_refused_by_name(make_rigs, repo_dir, model_json,
                                                                           tmp_path):
    from smf_bytes import smf, track

    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    # 96 ticks a beat at 120 bpm: a note held for 2^27 ticks ends after about 8 days.
    path = tmp_path / "endless.mid"
    path.write_bytes(smf(0, 96, track([(0, b"\x90\x3c\x64"), (1 << 27, b"\x80\x3c\x00")])))
    assert "FINISHED" in bpy.ops.midimotion.import_midi(filepath=str(path), add_sound=False)
    settings.song = scene.midimotion_songs[len(scene.midimotion_songs) - 1].name
    settings.track = 0
    actions_before = {a.name for a in bpy.data.actions}
    with pytest.raises(RuntimeError, match=r"song 'endless.*': track 0: its notes end at 699050.7 s, above the "
                                           r"limit of 21600 s \(6 hours\)"):
        bpy.ops.midimotion.generate()
    assert {a.name for a in bpy.data.actions} == actions_before


def test_the_panel_keeps_the_last_report_and_its_warnings(make_rigs, repo_dir, model_json):
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    gen = _gen()
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    first = settings.last_report
    assert first.startswith("Generated 1 Action")
    # A warning of the run stays in the report (with the prefix the panel
    # draws with a warning icon) until the next run replaces it.
    gen_core = importlib.import_module(ADDON + ".blender.core")
    rig.data.midimotion_bone_map.left_hand = "spine.006"  # below nothing of the arm: refused
    with pytest.raises(RuntimeError, match="must be below"):
        bpy.ops.midimotion.generate()
    assert settings.last_report == first  # a refused run leaves the last report
    rig.data.midimotion_bone_map.left_hand = "hand.L"
    rig.pose.bones["hand.L"].constraints.new("COPY_TRANSFORMS").target = rig  # keys cannot move it now
    rig.pose.bones["hand.L"].constraints[0].subtarget = "spine.006"
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    lines = settings.last_report.split("\n")
    warned = [line for line in lines if line.startswith(gen_core.WARNING_PREFIX) and "follow" in line]
    assert len(warned) == 1 and "'hand.L' does NOT follow" in warned[0] and "COPY_TRANSFORMS from spine.006" in warned[0]


def _angle_errors_deg(gen_mod, mode, full, reduced):
    """Angles (degrees) between full-rate and reduced-curve rotations per frame."""
    if mode == "QUATERNION":
        r = reduced / np.linalg.norm(reduced, axis=1, keepdims=True)
        dot = np.abs(np.sum(full / np.linalg.norm(full, axis=1, keepdims=True) * r, axis=1))
        return np.degrees(2.0 * np.arccos(np.clip(dot, -1.0, 1.0)))
    a = gen_mod.euler_to_matrix(np.ascontiguousarray(full), mode)
    b = gen_mod.euler_to_matrix(np.ascontiguousarray(reduced), mode)
    trace = np.einsum("nij,nij->n", a, b)
    return np.degrees(np.arccos(np.clip((trace - 1.0) / 2.0, -1.0, 1.0)))


@pytest.mark.parametrize("kind", ["metarig", "mixamo"])
def test_reduced_keys_stay_within_the_tolerance(make_rigs, repo_dir, model_json, kind):
    mm = importlib.import_module(ADDON + ".midimotion")
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, (kind,))
    settings.reduce_keys = True
    settings.tolerance_deg = 0.5
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    assert "kept" in settings.last_report and "largest error" in settings.last_report
    assert "does NOT follow" not in settings.last_report, settings.last_report
    assert "written Linear" not in settings.last_report  # Linear was asked for
    action = rig.animation_data.action

    gen = _gen()
    arms, solution = _native_targets(scene, settings, rig, settings.seed)
    rotations = gen.bone_rotations(arms, solution)
    n = solution["left"]["targets"].shape[0]
    frames = scene.frame_start + np.arange(n, dtype=np.float64)
    kept = total = 0
    modes = set()
    for pb, mode, values in rotations:
        prop = "rotation_quaternion" if mode == "QUATERNION" else "rotation_euler"
        path = pb.path_from_id(prop)
        curves = sorted((fc for fc in action_fcurves(action) if fc.data_path == path), key=lambda fc: fc.array_index)
        assert len(curves) == values.shape[1]
        evaluated = np.array([[fc.evaluate(f) for fc in curves] for f in frames])
        err = _angle_errors_deg(mm._core.generate, mode, values, evaluated)
        assert err.max() <= settings.tolerance_deg * 1.02 + 1e-4, "%s: %.4f deg" % (pb.name, err.max())
        kept += sum(len(fc.keyframe_points) for fc in curves)
        total += values.size
        modes.add(mode)
    assert kept < 0.5 * total  # reduction reduces
    if kind == "mixamo":
        assert {"QUATERNION", "XYZ", "YZX"} <= modes


@pytest.mark.parametrize("kind", ["metarig", "mixamo"])
def test_sparse_bezier_keys_stay_within_the_tolerance_with_far_fewer_keys(make_rigs, repo_dir, model_json, kind):
    mm = importlib.import_module(ADDON + ".midimotion")
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, (kind,))
    settings.sparse_keys = True
    settings.tolerance_deg = 0.5
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    report = settings.last_report
    assert "sparse Bezier keys" in report and "keys per curve: median" in report and "at the hand" in report
    assert "does NOT follow" not in report, report  # the check allows for the fit's stated error
    action = rig.animation_data.action

    gen = _gen()
    arms, solution = _native_targets(scene, settings, rig, settings.seed)
    rotations = gen.bone_rotations(arms, solution)
    n = solution["left"]["targets"].shape[0]
    frames = scene.frame_start + np.arange(n, dtype=np.float64)
    sparse = linear = 0
    for pb, mode, values in rotations:
        prop = "rotation_quaternion" if mode == "QUATERNION" else "rotation_euler"
        path = pb.path_from_id(prop)
        curves = sorted((fc for fc in action_fcurves(action) if fc.data_path == path), key=lambda fc: fc.array_index)
        assert len(curves) == values.shape[1]
        for fc in curves:  # Bezier, with the fitted handles kept as written
            assert {k.interpolation for k in fc.keyframe_points} == {"BEZIER"}
            assert {k.handle_left_type for k in fc.keyframe_points} == {"FREE"}
        evaluated = np.array([[fc.evaluate(f) for fc in curves] for f in frames])
        err = _angle_errors_deg(mm._core.generate, mode, values, evaluated)
        # float32 key storage in Blender adds a little to the native bound.
        assert err.max() <= settings.tolerance_deg * 1.02 + 1e-3, "%s: %.4f deg" % (pb.name, err.max())
        sparse += sum(len(fc.keyframe_points) for fc in curves)
        linear += int(mm._core.generate.reduce_keys(np.ascontiguousarray(values), mode,
                                                    tolerance_deg=settings.tolerance_deg)["total_keys"])
    print("sparse %d keys, linear reduction %d keys, every frame %d" % (sparse, linear, n * 4 * 6))
    assert 3 * sparse <= linear
    # The error at the hand the report states bounds where the evaluated rig puts the wrists.
    hand_mm = float(report.split("at the hand ")[1].split(" mm")[0])
    sample = np.linspace(0, n - 1, 40).astype(int)
    got = _world_hands(rig, [arms["map"]["left_hand"], arms["map"]["right_hand"]], scene.frame_start + sample)
    worst = max(float(np.linalg.norm(got[:, j] - _to_world(rig, solution[side]["wrist"][sample]), axis=1).max())
                for j, side in enumerate(("left", "right")))
    assert 0.0 < worst <= hand_mm / 1000.0 + 1e-4, (worst, hand_mm)


def test_reduction_asked_for_bezier_says_it_writes_linear(make_rigs, repo_dir, model_json):
    _scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    settings.reduce_keys = True
    settings.interpolation = "BEZIER"
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    assert "Warning: reduced keys are written Linear, not Bezier" in settings.last_report
    assert {k.interpolation for fc in action_fcurves(rig.animation_data.action) for k in fc.keyframe_points} == {"LINEAR"}


def test_several_tracks_each_on_its_own_armature(make_rigs, repo_dir, model_json):
    scene, settings, rigs = _scene_with(make_rigs, repo_dir, model_json, ("metarig", "mixamo"))
    for rig, track in zip(rigs, (1, 1)):
        bpy.context.view_layer.objects.active = rig
        assert bpy.ops.midimotion.performer_add() == {"FINISHED"}
        settings.performers[len(settings.performers) - 1].track = track
    settings.seed = 7
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    a, b = (r.animation_data.action for r in rigs)
    assert a is not None and b is not None and a != b
    assert all("seed 7" in x.name for x in (a, b))


def test_poll_says_why_not(make_rigs, repo_dir, model_json):
    _scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    assert bpy.ops.midimotion.generate.poll()
    bpy.context.view_layer.objects.active = None
    assert not bpy.ops.midimotion.generate.poll()
    bpy.context.view_layer.objects.active = rig
    settings.model = ""
    assert not bpy.ops.midimotion.generate.poll()


def test_bone_mapping_is_detected_and_correctable(make_rigs):
    rig = make_rigs.build("mixamo")
    bpy.context.view_layer.objects.active = rig
    assert bpy.ops.midimotion.detect_bones() == {"FINISHED"}
    bone_map = rig.data.midimotion_bone_map
    assert (bone_map.chest, bone_map.left_upper_arm, bone_map.right_hand) == (
        "mixamorig:Spine2", "mixamorig:LeftArm", "mixamorig:RightHand")
    assert bone_map.convention
    rig_mod = importlib.import_module(ADDON + ".blender.rig")
    bone_map.left_hand = "mixamorig:Head"  # not the forearm's child
    with pytest.raises(ValueError, match="must be below"):
        rig_mod.mapping(rig)
    bone_map.left_hand = "NoSuchBone"
    with pytest.raises(ValueError, match="NoSuchBone"):
        rig_mod.mapping(rig)
    bone_map.left_hand = ""  # an empty role is detected again
    assert rig_mod.mapping(rig)["left_hand"] == "mixamorig:LeftHand"
    assert bone_map.left_hand == "mixamorig:LeftHand"


def test_one_choice_of_track_the_songs_tick_when_generate_says_auto(make_rigs, repo_dir, model_json):
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    gen = _gen()
    song = scene.midimotion_songs[settings.song]
    with_notes = [t for t in song.tracks if t.note_count]
    assert with_notes
    settings.track = -1
    for t in song.tracks:  # the import ticks one; untick all
        t.use = False
    # Nothing ticked: the first track with notes, and the panel says so.
    assert gen.chosen_track(song, -1)[0] == with_notes[0].index
    assert "first track with notes" in gen.chosen_track(song, -1)[2]
    # A tick in Songs is what Generate dances to.
    ticked = with_notes[-1]
    ticked.use = True
    assert gen.chosen_track(song, -1) == (ticked.index, ticked.name, "ticked in Songs")
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    assert "track %d" % ticked.index in rig.animation_data.action.name
    # A Track set in Generate wins over the tick.
    assert gen.chosen_track(song, with_notes[0].index)[2] == "set in Generate"


class _Layout:
    """Enough of a UILayout to run a panel's draw() headless, recording labels."""

    def __init__(self, labels):
        self.labels = labels
        self.use_property_split = self.use_property_decorate = self.enabled = False

    def label(self, text="", icon="NONE"):
        self.labels.append((text, icon))

    def __getattr__(self, name):  # column, row, box, prop, operator, ...
        return lambda *args, **kwargs: self


def test_generate_panel_wraps_the_kept_report_and_marks_warnings(make_rigs, repo_dir, model_json):
    import types

    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    ui = importlib.import_module(ADDON + ".ui.generate_panel")
    core = importlib.import_module(ADDON + ".blender.core")
    long_warning = "rig: the left hand 'hand.L' does NOT follow the generated motion " * 3
    settings.last_report = "Generated 1 Action, 100 keys\n" + core.WARNING_PREFIX + long_warning
    labels = []
    panel = types.SimpleNamespace(layout=_Layout(labels))
    context = types.SimpleNamespace(scene=scene, region=types.SimpleNamespace(width=300))
    ui.MIDIMOTION_PT_generate.draw(panel, context)
    texts = [t for t, _i in labels]
    assert "Generated 1 Action, 100 keys" in texts
    first = [i for t, i in labels].index("ERROR")
    assert labels[first][0].startswith("rig: the left hand") and labels[first + 1][1] == "BLANK1"  # wrapped
    assert all(len(t) <= 300 // 7 for t, _i in labels if t)
    assert any(t.startswith("Dances to track") for t in texts)  # the track choice explained
    # The Songs panel explains the tick and fits the sidebar too.
    songs_ui = importlib.import_module(ADDON + ".ui.songs_panel")
    labels.clear()
    songs_ui.MIDIMOTION_PT_songs.draw(panel, context)
    texts = [t for t, _i in labels]
    assert any("Generate dances to" in t for t in texts) and all(len(t) <= 300 // 7 for t in texts)


def test_a_body_the_user_animates_under_the_arms_is_not_a_hand_that_does_not_follow(make_rigs, repo_dir, model_json):
    _scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    chest = rig.pose.bones["spine.003"]  # carries the shoulders, so the upper arms' parents
    chest.rotation_quaternion = (1.0, 0.0, 0.0, 0.0)
    chest.keyframe_insert("rotation_quaternion", frame=1)
    chest.rotation_quaternion = (0.966, 0.0, 0.259, 0.0)  # 30 degrees of twist
    chest.keyframe_insert("rotation_quaternion", frame=300)
    chest.rotation_quaternion = (1.0, 0.0, 0.0, 0.0)
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    assert "does NOT follow" not in settings.last_report, settings.last_report
    # Keys on a constraint-driven hand are still caught with the body moving.
    con = rig.pose.bones["hand.L"].constraints.new("COPY_TRANSFORMS")
    con.target, con.subtarget = rig, "spine.006"
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    assert "'hand.L' does NOT follow" in settings.last_report


def test_the_hands_move_in_depth_as_the_examples_do_with_the_fidelity_preset(make_rigs, repo_dir, model_json):
    """Issue 12, "flat motion": the thesis puts every peak in the frontal
    plane, so the evaluated hands barely change depth; a fidelity model keeps
    the examples' depth (learned with it), and the hands reach forward and
    back on the rig."""
    mm = importlib.import_module(ADDON + ".midimotion")
    models = importlib.import_module(ADDON + ".blender.models")
    examples = importlib.import_module(ADDON + ".midimotion.examples")
    training = importlib.import_module(ADDON + ".midimotion.training")
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    music, motion, learn = training.preset_params("fidelity", learn={"max_iterations": 15, "hidden_units": 4})
    fidelity = training.train_example_set(
        examples.ExampleSet.load(os.path.join(repo_dir, "examples", "synthetic", "examples.json")), music, motion, learn)
    assert fidelity.left.depth_sd_rad > 0.0
    models.store_model(scene, fidelity, "tiny fidelity")
    hands = ["hand.L", "hand.R"]  # the Human meta-rig's
    targets, evaluated = {}, {}
    for name in ("tiny", "tiny fidelity"):
        settings.model = name
        _arms, solution = _native_targets(scene, settings, rig, settings.seed)
        # The wrist targets' depth (the metarig faces -Y) before the IK clamps any to reach.
        targets[name] = [np.ptp(solution[side]["targets"][:, 1]) for side in ("left", "right")]
        assert bpy.ops.midimotion.generate() == {"FINISHED"}, settings.last_report
        heads = _world_hands(rig, hands, scene.frame_start + np.arange(0, 20 * FPS, 3))
        evaluated[name] = np.ptp(heads[:, :, 1], axis=0).sum()
    assert max(targets["tiny"]) < 1e-6, targets  # the frontal plane
    assert min(targets["tiny fidelity"]) > 0.02, targets
    assert evaluated["tiny fidelity"] > 1.5 * evaluated["tiny"], evaluated  # what the user sees
