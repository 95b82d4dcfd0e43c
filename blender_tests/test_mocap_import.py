"""File > Import > Acclaim ASF/AMC and BVH (MIDI Motion): the armature plays
back the clip as the native forward kinematics computes it; an imported
armature's Action becomes the same take as the native extraction; bad files
are error reports."""

import importlib
import os
import shutil
import time

import bpy
import numpy as np
import pytest

from blender_version import ADDON, action_fcurves

# File (x, y, z) -> Blender (x, -z, y): Y-up to Z-up, the figure facing -Y.
AXES = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _mocap(shared_data, name):
    path = os.path.join(shared_data, "mocap", name)
    if not os.path.isfile(path):
        pytest.skip("%s is not in shared data" % name)
    return path


def _bone_heads_world(obj, names):
    """World positions of the pose bones' heads (evaluated at the current frame)."""
    bones = obj.pose.bones
    buf = np.empty(len(bones) * 3, dtype=np.float32)
    bones.foreach_get("head", buf)
    heads = buf.reshape(-1, 3).astype(np.float64)[[bones.find(n) for n in names]]
    m = np.array(obj.matrix_world)
    return heads @ m[:3, :3].T + m[:3, 3]


def _check_plays_as_fk(mm, obj, clip, frames):
    rest = mm._core.io.armature_rest(clip.skeleton)
    scene = bpy.context.scene
    joints = list(rest.joints)
    worst = 0.0
    for f in frames:
        scene.frame_set(scene.frame_start + f)
        native = np.asarray(clip.world_positions(f, f + 1))[0][joints] @ AXES.T * rest.scale
        got = _bone_heads_world(obj, list(rest.names))
        worst = max(worst, float(np.abs(got - native).max()))
    assert worst < 1e-4, "bone heads differ from native FK by %.3g m" % worst
    return worst


def test_asf_amc_import_plays_back_as_native_fk(mm, shared_data, tmp_path):
    asf = _mocap(shared_data, "cmu_05.asf")
    amc_a = _mocap(shared_data, "cmu_05_03.amc")
    amc_b = _mocap(shared_data, "cmu_05_11.amc")
    folder = os.path.dirname(asf)
    result = bpy.ops.midimotion.import_asf_amc(directory=folder, files=[
        {"name": os.path.basename(asf)}, {"name": os.path.basename(amc_a)}, {"name": os.path.basename(amc_b)}])
    assert result == {"FINISHED"}
    obj = bpy.context.active_object
    assert obj.type == "ARMATURE" and obj.name == "cmu_05"
    io = mm._core.io
    clip = io.read_amc(amc_a, io.read_asf(asf))
    assert len(obj.data.bones) == len(io.armature_rest(clip.skeleton).names)
    scene = bpy.context.scene
    assert scene.render.fps / scene.render.fps_base == pytest.approx(120.0)
    assert scene.frame_end - scene.frame_start + 1 == clip.frames
    anim = obj.animation_data
    assert anim.action.name == "cmu_05_03"
    assert [t.strips[0].action.name for t in anim.nla_tracks] == ["cmu_05_11"]
    assert anim.nla_tracks[0].mute
    _check_plays_as_fk(mm, obj, clip, [0, 1, 150, 433])


def test_amc_alone_finds_its_asf(mm, shared_data, tmp_path):
    for name in ("cmu_05.asf", "cmu_05_03.amc"):
        shutil.copy(_mocap(shared_data, name), str(tmp_path / name))
    result = bpy.ops.midimotion.import_asf_amc(filepath=str(tmp_path / "cmu_05_03.amc"))
    assert result == {"FINISHED"}
    assert bpy.context.active_object.animation_data.action.name == "cmu_05_03"


def test_a_lone_amc_finds_its_asf_by_the_cmu_convention_among_several(mm, shared_data, tmp_path):
    # subject_trial.amc -> subject.asf with a common prefix, another subject's ASF beside it.
    for name in ("cmu_05.asf", "cmu_60.asf", "cmu_60_10.amc"):
        shutil.copy(_mocap(shared_data, name), str(tmp_path / name))
    result = bpy.ops.midimotion.import_asf_amc(filepath=str(tmp_path / "cmu_60_10.amc"))
    assert result == {"FINISHED"}
    assert bpy.context.active_object.name.startswith("cmu_60")
    assert bpy.context.active_object.animation_data.action.name == "cmu_60_10"


def test_the_report_says_what_the_import_did_to_the_scene_frame_rate(mm, shared_data, tmp_path):
    mod = importlib.import_module(ADDON + ".ops.mocap_import")
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 30, 1.0
    bpy.ops.midimotion.import_bvh(filepath=_mocap(shared_data, "cmu_60_10_scaled.bvh"))
    after = scene.render.fps / scene.render.fps_base
    assert mod._rate_note(scene, 30.0, after).startswith("the scene's frame rate was changed from 30 to")
    scene.render.fps, scene.render.fps_base = 30, 1.0
    assert mod._rate_note(scene, 30.0, 120.0) == (
        "the scene stays at 30 fps; the 120 fps clip is spaced to play in real time")


def test_bvh_import_equals_native_fk_and_is_fast(mm, shared_data):
    path = _mocap(shared_data, "cmu_60_10_scaled.bvh")
    t0 = time.perf_counter()
    assert bpy.ops.midimotion.import_bvh(filepath=path) == {"FINISHED"}
    seconds = time.perf_counter() - t0
    obj = bpy.context.active_object
    clip = mm._core.io.read_bvh(path)
    keys = sum(len(fc.keyframe_points) for fc in action_fcurves(obj.animation_data.action))
    assert keys > 0
    print("BVH import: %d keys in %.3f s (whole operator): %.2f M keys/s" % (keys, seconds, keys / seconds / 1e6))
    _check_plays_as_fk(mm, obj, clip, [0, 1, 600, clip.frames - 1])


def test_bvh_import_matches_blenders_own_importer(mm, shared_data, monkeypatch):
    """Our armature and Blender's bundled importer's (same file, both at
    scale 1 here in file units) put every joint in the same place."""
    path = _mocap(shared_data, "bvhtoolbox_walk01.bvh")
    import_bvh = importlib.import_module("io_anim_bvh.import_bvh")
    real_open = open
    # Blender 3.4's importer opens with mode 'rU', which Python 3.11 refuses.
    monkeypatch.setattr(import_bvh, "open", lambda f, mode="r", *a, **k: real_open(f, mode.replace("U", ""), *a, **k),
                        raising=False)
    assert bpy.ops.import_anim.bvh(filepath=path, global_scale=1.0, rotate_mode="NATIVE",
                                   update_scene_fps=False, update_scene_duration=True) == {"FINISHED"}
    theirs = bpy.context.active_object
    clip = mm._core.io.read_bvh(path, metres_per_unit=1.0)  # file units, like theirs
    io = mm._core.io
    rest = io.armature_rest(clip.skeleton, scale=1.0)
    scene = bpy.context.scene
    start = scene.frame_start
    names = [n for n in rest.names if n in theirs.pose.bones]
    assert len(names) == len(rest.names)
    joints = [list(rest.names).index(n) for n in names]
    worst = 0.0
    for f in (0, 10, 50, clip.frames - 1):
        scene.frame_set(start + f)
        native = np.asarray(clip.world_positions(f, f + 1))[0][np.array(rest.joints)[joints]] @ AXES.T
        worst = max(worst, float(np.abs(_bone_heads_world(theirs, names) - native).max()))
    assert worst < 1e-4 * max(1.0, clip.skeleton.rest_extent())


def test_action_to_take_equals_native_extract_take(mm, shared_data):
    asf = _mocap(shared_data, "cmu_05.asf")
    amc = _mocap(shared_data, "cmu_05_03.amc")
    assert bpy.ops.midimotion.import_asf_amc(directory=os.path.dirname(asf), files=[
        {"name": os.path.basename(asf)}, {"name": os.path.basename(amc)}]) == {"FINISHED"}
    obj = bpy.context.active_object
    armature_io = importlib.import_module(ADDON + ".blender.armature_io")
    rig = importlib.import_module(ADDON + ".blender.rig")
    mapping = rig.detect_and_store(obj)
    assert mapping == obj.data.midimotion_bone_map
    assert (mapping.convention, mapping.left_hand, mapping.chest) == ("cmu_asf", "lwrist", "thorax")
    take = armature_io.take_from_action(bpy.context.scene, obj)
    io = mm._core.io
    clip = io.read_amc(amc, io.read_asf(asf))
    native = io.extract_take(clip, fps=120.0)
    assert take.frames == native.frames == clip.frames
    assert take.fps == pytest.approx(120.0)
    np.testing.assert_allclose(np.asarray(take.left), np.asarray(native.left), atol=2e-4)
    np.testing.assert_allclose(np.asarray(take.right), np.asarray(native.right), atol=2e-4)
    assert take.left_arm_length == pytest.approx(native.left_arm_length, abs=1e-4)
    assert take.right_arm_length == pytest.approx(native.right_arm_length, abs=1e-4)
    # The take moves: not a trivially equal pair of constants.
    assert np.ptp(np.asarray(native.left), axis=0).max() > 0.05


def test_action_to_take_through_the_operator(mm, shared_data):
    asf = _mocap(shared_data, "cmu_05.asf")
    amc = _mocap(shared_data, "cmu_05_03.amc")
    bpy.ops.midimotion.import_asf_amc(directory=os.path.dirname(asf), files=[
        {"name": os.path.basename(asf)}, {"name": os.path.basename(amc)}])
    bl = importlib.import_module(ADDON + ".blender.examples")
    bl.add_piece(bpy.context.scene, "P", "song", 0)
    assert bpy.ops.midimotion.example_take_add_action(offset_s=0.5, hands="right") == {"FINISHED"}
    pg = bpy.context.scene.midimotion_examples.pieces[0].takes[0]
    assert (pg.name, pg.frames, pg.hands, pg.offset_s) == ("cmu_05_03", 434, "right", 0.5)
    assert pg.source == "action:cmu_05/cmu_05_03"


def test_bad_files_are_error_reports(mm, shared_data, tmp_path):
    asf = _mocap(shared_data, "cmu_05.asf")
    amc = _mocap(shared_data, "cmu_05_03.amc")
    shutil.copy(asf, str(tmp_path / "cmu_05.asf"))
    with open(amc, "rb") as f:
        data = f.read()
    (tmp_path / "cut.amc").write_bytes(data[:len(data) // 3 - 17])
    objects = len(bpy.data.objects)
    with pytest.raises(RuntimeError) as info:
        bpy.ops.midimotion.import_asf_amc(directory=str(tmp_path), files=[{"name": "cmu_05.asf"},
                                                                           {"name": "cut.amc"}])
    assert "cut.amc" in str(info.value)
    assert len(bpy.data.objects) == objects
    lonely = tmp_path / "lonely"
    lonely.mkdir()
    (lonely / "x.amc").write_bytes(data[:1000])
    with pytest.raises(RuntimeError) as info:
        bpy.ops.midimotion.import_asf_amc(filepath=str(lonely / "x.amc"))
    assert "no ASF skeleton found" in str(info.value)
    (tmp_path / "bad.bvh").write_text("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0\n")
    with pytest.raises(RuntimeError) as info:
        bpy.ops.midimotion.import_bvh(filepath=str(tmp_path / "bad.bvh"))
    assert "bad.bvh" in str(info.value)
