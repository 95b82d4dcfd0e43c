"""Pose maps on a rig (ops/posemap_ops.py, blender/posemap.py): the build
equals the native call on the Action's postures, k = 1 at a frame's point
poses that frame, keys go into a new Action (the user's untouched) and undo
removes them, a recorded path becomes reduced keys, and the map survives
save and reload. The modal tool is driven in a windowed Blender by
test_pose_map_modal.py."""

import importlib
import math

import bpy
import numpy as np
import pytest

from blender_version import ADDON, action_fcurves

FRAMES = 160


def _pm():
    return importlib.import_module(ADDON + ".blender.posemap")


def _mm():
    return importlib.import_module(ADDON + ".midimotion")


def dance_rig(make_rigs, name="Dance"):
    """The Mixamo sample rig (Euler upper arms and forearms, quaternion hands)
    with an Action that swings both arms, every frame keyed."""
    kf = importlib.import_module(ADDON + ".blender.keyframes")
    rig = make_rigs.build("mixamo")
    channels = kf.new_action(name, slot_name=rig.name)
    frames = np.arange(1, FRAMES + 1, dtype=np.float64)
    t = frames / 24.0
    for i, bone in enumerate(("LeftArm", "LeftForeArm", "LeftHand", "RightArm", "RightForeArm", "RightHand")):
        pb = rig.pose.bones["mixamorig:" + bone]
        a = 0.6 * np.sin(t * (1.3 + 0.2 * i)) + 0.2 * np.sin(3.1 * t + i)
        b = 0.4 * np.cos(t * (0.7 + 0.1 * i))
        if pb.rotation_mode == "QUATERNION":
            q = np.stack([np.cos(a / 2), np.sin(a / 2) * np.cos(b), np.sin(a / 2) * np.sin(b), 0 * a], axis=1)
            kf.write_bone_rotation(channels, pb, frames, q)
        else:
            kf.write_bone_rotation(channels, pb, frames, np.stack([a, b, 0.5 * a * b], axis=1))
    kf.assign_action(rig, channels)
    bpy.context.view_layer.objects.active = rig
    rig.select_set(True)
    return rig


def _build(rig, **settings):
    s = bpy.context.scene.midimotion_pose_map
    for key, value in settings.items():
        setattr(s, key, value)
    bpy.context.view_layer.objects.active = rig
    assert bpy.ops.midimotion.pose_map_build() == {"FINISHED"}
    return _pm().find_map(bpy.context)


def _rotation(pb):
    import mathutils

    if pb.rotation_mode == "QUATERNION":
        return mathutils.Quaternion(pb.rotation_quaternion).normalized()
    return pb.rotation_euler.to_quaternion()


def _angle(q1, q2):
    return q1.rotation_difference(q2).angle


@pytest.mark.parametrize("method", ["isomap", "lle"])
def test_build_equals_the_native_call_on_the_actions_postures(make_rigs, method):
    rig = dance_rig(make_rigs)
    obj = _build(rig, method=method, neighbours=8)
    assert obj is not None and obj.name == "%s Pose Map" % rig.name
    pm = _pm()
    loaded = pm.LoadedMap(obj)
    assert loaded.armature == rig and len(loaded.points) == FRAMES and loaded.actions == ["Dance"]
    assert loaded.bones == ["mixamorig:" + b for b in ("LeftArm", "LeftForeArm", "LeftHand",
                                                      "RightArm", "RightForeArm", "RightHand")]
    data = pm.read_postures(rig, [bpy.data.actions["Dance"]], loaded.bones)
    quats = _mm()._core.posemap.prepare_postures(data["quats"], data["starts"])
    expected = _mm()._core.posemap.embed_postures(quats, params=dict(method=method, neighbours=8))
    lo, hi = expected.min(axis=0), expected.max(axis=0)  # the map's units: centred, the larger side spans 1
    np.testing.assert_allclose(loaded.points, (expected - 0.5 * (lo + hi)) / (hi - lo).max(), atol=1e-9)
    assert np.isfinite(loaded.points).all()
    assert len(obj.data.polygons) == FRAMES


def test_k1_at_a_frames_point_poses_that_frame(make_rigs):
    rig = dance_rig(make_rigs)
    obj = _build(rig, method="isomap", neighbours=8)
    loaded = _pm().LoadedMap(obj)
    scene = bpy.context.scene
    for i in (0, 37, FRAMES - 1):
        scene.frame_set(int(loaded.frames[i]))
        want = {b: _rotation(rig.pose.bones[b]) for b in loaded.bones}  # evaluated from the Action
        rig.animation_data.action = None
        x, y = loaded.points[i]
        assert bpy.ops.midimotion.pose_map_pose(x=x, y=y, k=1) == {"FINISHED"}
        for b in loaded.bones:
            assert _angle(_rotation(rig.pose.bones[b]), want[b]) < 1e-5, b
        assert tuple(loaded.blend_point.location)[:2] == pytest.approx((x, y))
        rig.animation_data.action = bpy.data.actions["Dance"]


def test_keying_writes_a_new_action_and_undo_removes_it(make_rigs):
    rig = dance_rig(make_rigs)
    rig_name = rig.name
    _build(rig, neighbours=8)
    dance = bpy.data.actions["Dance"]
    before = [tuple(k.co) for fc in action_fcurves(dance) for k in fc.keyframe_points]
    names = {a.name for a in bpy.data.actions}
    scene = bpy.context.scene
    scene.frame_set(40)
    bpy.ops.ed.undo_push(message="before key")
    assert bpy.ops.midimotion.pose_map_pose("EXEC_DEFAULT", True, x=0.1, y=0.05, k=4, key=True) == {"FINISHED"}
    rig = bpy.data.objects[rig.name]
    new = {a.name for a in bpy.data.actions} - names
    assert len(new) == 1
    keys = rig.animation_data.action
    keys_name = keys.name
    assert keys.name in new and keys.get(_pm().KEYS_TAG)
    assert sorted({fc.group.name for fc in action_fcurves(keys)}) == sorted(_pm().LoadedMap(_pm().find_map(bpy.context)).bones)
    assert all([k.co[0] for k in fc.keyframe_points] == [40.0] for fc in action_fcurves(keys))
    assert [tuple(k.co) for fc in action_fcurves(dance) for k in fc.keyframe_points] == before
    stash = [t for t in rig.animation_data.nla_tracks if t.name == "[Action Stash]"]
    assert stash and stash[0].strips[0].action == dance
    # A second key on another frame joins the same Action.
    scene.frame_set(60)
    assert bpy.ops.midimotion.pose_map_pose("EXEC_DEFAULT", True, x=-0.1, y=0.0, k=2, key=True) == {"FINISHED"}
    assert rig.animation_data.action == keys
    assert all(len(fc.keyframe_points) == 2 for fc in action_fcurves(keys))

    assert bpy.ops.ed.undo() == {"FINISHED"}  # the second key
    keys = bpy.data.actions[keys_name]
    assert all(len(fc.keyframe_points) == 1 for fc in action_fcurves(keys))
    assert bpy.ops.ed.undo() == {"FINISHED"}  # the first key, and the new Action
    rig = bpy.data.objects[rig_name]  # undo reloads the data: look it up again
    assert {a.name for a in bpy.data.actions} == names
    assert rig.animation_data.action.name == "Dance"


def test_a_recorded_path_becomes_reduced_keys_within_the_tolerance(make_rigs):
    rig = dance_rig(make_rigs)
    loaded = _pm().LoadedMap(_build(rig, neighbours=8))
    frames = np.arange(10, 70, dtype=np.float64)
    s = np.linspace(0.0, 1.0, len(frames))
    path = [loaded.blend(-0.4 + 0.8 * u, 0.3 * math.sin(3 * u), 3) for u in s]
    action = _pm().write_path(loaded, frames, path, tolerance_deg=0.5)
    assert rig.animation_data.action == action and action.get(_pm().KEYS_TAG)
    assert bpy.data.actions["Dance"].users >= 1  # stashed, not lost
    total = sum(len(fc.keyframe_points) for fc in action_fcurves(action))
    full = len(frames) * sum(4 if rig.pose.bones[b].rotation_mode == "QUATERNION" else 3 for b in loaded.bones)
    assert total < full
    scene = bpy.context.scene
    for f, posture in zip(frames[::7], path[::7]):
        scene.frame_set(int(f))
        for b, q in zip(loaded.bones, posture):
            import mathutils

            assert math.degrees(_angle(_rotation(rig.pose.bones[b]), mathutils.Quaternion(q))) < 0.5 + 1e-3


def test_the_map_survives_save_and_reload(make_rigs, tmp_path):
    rig = dance_rig(make_rigs)
    obj = _build(rig, method="lle", neighbours=8)
    before = _pm().LoadedMap(obj)
    name = obj.name
    path = str(tmp_path / "map.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    obj = bpy.data.objects[name]
    after = _pm().LoadedMap(obj)
    np.testing.assert_array_equal(after.points, before.points)
    np.testing.assert_array_equal(after.native.postures, before.native.postures)
    assert after.bones == before.bones and after.actions == before.actions
    x, y = after.points[5]
    np.testing.assert_array_equal(after.blend(x, y, 1), before.native.postures[5])


def test_build_errors_are_reports_naming_the_problem(make_rigs):
    rig = dance_rig(make_rigs)
    settings = bpy.context.scene.midimotion_pose_map
    settings.bones = "mixamorig:LeftArm, NoSuchBone"
    with pytest.raises(RuntimeError, match="NoSuchBone"):
        bpy.ops.midimotion.pose_map_build()
    settings.bones = ""
    settings.actions = "Nothing"
    with pytest.raises(RuntimeError, match="Nothing"):
        bpy.ops.midimotion.pose_map_build()
    settings.actions = ""
    settings.neighbours = 3
    # Two far-apart still poses: two components of the neighbour graph.
    kf = importlib.import_module(ADDON + ".blender.keyframes")
    ch = kf.new_action("Still", slot_name=rig.name)
    pb = rig.pose.bones["mixamorig:LeftHand"]
    f = np.arange(1, 11, dtype=np.float64)
    q = np.tile([1.0, 0.0, 0.0, 0.0], (10, 1)) + np.c_[np.zeros(10), 1e-3 * np.arange(10), np.zeros((10, 2))]
    q[5:] = np.tile([0.0, 1.0, 0.0, 0.0], (5, 1)) + np.c_[np.zeros(5), np.zeros(5), 1e-3 * np.arange(5), np.zeros(5)]
    kf.write_bone_rotation(ch, pb, f, q)
    settings.actions = "Still"
    settings.bones = "mixamorig:LeftHand"
    with pytest.raises(RuntimeError, match="2 separate components"):
        bpy.ops.midimotion.pose_map_build()
    assert rig.animation_data.action.name == "Dance"


def test_the_lists_tick_the_armatures_actions_and_arms_and_the_build_takes_the_ticks(make_rigs):
    rig = dance_rig(make_rigs)
    kf = importlib.import_module(ADDON + ".blender.keyframes")
    other = kf.new_action("Other", slot_name=rig.name).action  # in the file, not on this armature
    settings = bpy.context.scene.midimotion_pose_map
    settings.actions = settings.bones = ""
    assert bpy.ops.midimotion.pose_map_lists() == {"FINISHED"}
    actions = {c.name: c.use for c in settings.action_choices}
    assert actions["Dance"] and not actions[other.name]
    arms = ["mixamorig:" + b for b in ("LeftArm", "LeftForeArm", "LeftHand", "RightArm", "RightForeArm", "RightHand")]
    bones = {c.name: c.use for c in settings.bone_choices}
    assert set(bones) == {pb.name for pb in rig.pose.bones}
    assert sorted(n for n, use in bones.items() if use) == sorted(arms)
    # Untick a hand: the map is built of the other five; listing again keeps the tick.
    next(c for c in settings.bone_choices if c.name == "mixamorig:RightHand").use = False
    assert bpy.ops.midimotion.pose_map_lists() == {"FINISHED"}
    assert not next(c for c in settings.bone_choices if c.name == "mixamorig:RightHand").use
    obj = _build(rig, neighbours=8)
    loaded = _pm().LoadedMap(obj)
    assert loaded.bones == arms[:5] and loaded.actions == ["Dance"]
    # Nothing ticked is refused, naming the list.
    for c in settings.action_choices:
        c.use = False
    with pytest.raises(RuntimeError, match="no Actions are ticked"):
        bpy.ops.midimotion.pose_map_build()


def test_the_panel_shows_the_lists_not_text_fields():
    import types

    ui = importlib.import_module(ADDON + ".ui.posemap_panel")
    settings = bpy.context.scene.midimotion_pose_map
    settings.actions = settings.bones = ""
    calls = []

    class Layout:
        def __getattr__(self, name):
            def call(*args, **kwargs):
                calls.append((name, args, kwargs))
                return Layout()
            return call

    ui.MIDIMOTION_PT_pose_map.draw(types.SimpleNamespace(layout=Layout()), bpy.context)
    lists = [args[3] for name, args, _k in calls if name == "template_list"]
    assert lists == ["action_choices", "bone_choices"]
    assert not [args for name, args, _k in calls if name == "prop" and args[1] in ("actions", "bones")]
    assert ("operator", ("midimotion.pose_map_lists",)) in [(n, a) for n, a, _k in calls]
