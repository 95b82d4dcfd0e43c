"""Bulk keyframe writes and Action handling (addon/blender/keyframes.py) on the sample rigs."""

import importlib

import bpy
import numpy as np
import pytest

from blender_version import ADDON, action_fcurves


@pytest.fixture
def kf():
    return importlib.import_module(ADDON + ".blender.keyframes")


def _unit_quaternions(n, seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 0] < 0] *= -1.0
    return q


def test_bulk_quaternion_and_euler_keys_evaluate_to_the_values(make_rigs, kf):
    rig = make_rigs.build("mixamo")
    n = 40
    frames = np.arange(1, n + 1, dtype=np.float64)
    quat = _unit_quaternions(n, 1)
    euler = np.random.default_rng(2).uniform(-1.5, 1.5, size=(n, 3))
    hand = rig.pose.bones["mixamorig:LeftHand"]
    fore = rig.pose.bones["mixamorig:LeftForeArm"]
    assert hand.rotation_mode == "QUATERNION" and fore.rotation_mode == "YZX"

    channels = kf.new_action("BulkTest")
    curves = kf.write_bone_rotation(channels, hand, frames, quat)
    curves += kf.write_bone_rotation(channels, fore, frames, euler)
    kf.assign_action(rig, channels)

    assert len(curves) == 7
    assert kf.count_keys(channels) == 7 * n
    assert {fc.data_path for fc in curves} == {hand.path_from_id("rotation_quaternion"),
                                               fore.path_from_id("rotation_euler")}
    # One group per bone, named after it.
    assert {fc.group.name for fc in curves} == {hand.name, fore.name}
    assert all(k.interpolation == "LINEAR" for fc in curves for k in fc.keyframe_points)
    scene = bpy.context.scene
    for i in (0, 7, 23, n - 1):
        scene.frame_set(int(frames[i]))
        np.testing.assert_allclose(np.array(hand.rotation_quaternion), quat[i], atol=1e-6)
        np.testing.assert_allclose(np.array(fore.rotation_euler), euler[i], atol=1e-6)
    # Linear interpolation between keys (half a frame: the mean of the neighbours).
    fc = curves[0]
    assert fc.evaluate(1.5) == pytest.approx(0.5 * (quat[0, 0] + quat[1, 0]), abs=1e-6)


def test_per_component_keys_after_reduction(make_rigs, kf):
    rig = make_rigs.build("metarig")
    bone = rig.pose.bones["upper_arm.L"]
    channels = kf.new_action("Reduced")
    per_curve = [(np.array([1.0, 10.0]), np.array([1.0, 0.5])),
                 (np.array([1.0, 4.0, 10.0]), np.array([0.0, 0.3, 0.1])),
                 (np.array([1.0]), np.array([0.2])),
                 (np.array([1.0, 10.0]), np.array([0.0, -0.4]))]
    curves = kf.write_bone_rotation(channels, bone, None, per_curve)
    assert [len(fc.keyframe_points) for fc in curves] == [2, 3, 1, 2]
    assert curves[1].evaluate(4.0) == pytest.approx(0.3, abs=1e-6)
    assert curves[0].evaluate(5.5) == pytest.approx(0.75, abs=1e-6)
    with pytest.raises(ValueError):
        kf.write_bone_rotation(channels, bone, None, per_curve[:3])
    with pytest.raises(ValueError):
        kf.write_bone_rotation(channels, bone, np.arange(3.0), np.zeros((3, 3)))  # quaternion needs 4


def test_users_action_is_stashed_not_changed(make_rigs, kf):
    rig = make_rigs.build("metarig")
    bone = rig.pose.bones["forearm.R"]
    bone.rotation_quaternion = (0.9, 0.1, 0.3, 0.0)
    bone.keyframe_insert("rotation_quaternion", frame=1)
    users_action = rig.animation_data.action
    before = [(fc.data_path, fc.array_index, tuple(k.co)) for fc in action_fcurves(users_action) for k in fc.keyframe_points]

    stashed = kf.stash_current_action(rig)
    assert stashed == users_action
    assert kf.stash_current_action(rig) == users_action  # once only
    assert [t.name for t in rig.animation_data.nla_tracks] == [kf.STASH_TRACK]
    assert rig.animation_data.nla_tracks[0].mute

    first = kf.new_action("Variation 1")
    second = kf.new_action("Variation 2")
    kf.assign_action(rig, first)
    kf.push_to_nla(rig, second, start_frame=1)
    assert rig.animation_data.action == first.action
    assert [t.name for t in rig.animation_data.nla_tracks] == [kf.STASH_TRACK, second.action.name]
    after = [(fc.data_path, fc.array_index, tuple(k.co)) for fc in action_fcurves(users_action) for k in fc.keyframe_points]
    assert after == before
    assert users_action.name in bpy.data.actions and users_action.users >= 1


def test_slotted_action_path_matches_the_running_blender(kf):
    """On 3.4 the channels are the Action itself; on 4.4+ a slot's channelbag."""
    channels = kf.new_action("Probe")
    if kf.has_slotted_actions():
        assert channels.slot is not None and channels.bag is not channels.action
    else:
        assert channels.slot is None and channels.bag is channels.action
        assert channels.action.id_root == "OBJECT"
    fc = channels.new_fcurve('pose.bones["x"].rotation_euler', 2, "x")
    assert fc.array_index == 2 and fc.group.name == "x"
    assert kf.count_keys(channels) == 0


def _pose_at(rig, bone_name, frame):
    bpy.context.scene.frame_set(frame)
    return np.array(rig.pose.bones[bone_name].rotation_quaternion)


def test_actions_animate_the_rig_when_assigned_pushed_to_the_nla_or_stashed(make_rigs, kf):
    """On 4.4+ an Action animates nothing without its slot: the pose, as
    Blender evaluates it, follows the assigned Action, an NLA strip of its
    own and the stashed Action of the user."""
    rig = make_rigs.build("metarig")
    bone = rig.pose.bones["forearm.R"]
    bone.rotation_mode = "QUATERNION"
    users_q = np.array([0.8, 0.6, 0.0, 0.0])
    bone.rotation_quaternion = users_q
    bone.keyframe_insert("rotation_quaternion", frame=1)
    q1, q2 = _unit_quaternions(2, 7)

    def held(name, q):
        channels = kf.new_action(name)
        kf.write_bone_rotation(channels, bone, [1.0, 20.0], np.array([q, q]))
        return channels

    first, second = held("Held 1", q1), held("Held 2", q2)
    stashed = kf.stash_current_action(rig)
    kf.assign_action(rig, first)
    anim = rig.animation_data
    if kf.has_slotted_actions():
        assert anim.action_slot == first.slot
        assert anim.nla_tracks[kf.STASH_TRACK].strips[0].action_slot.identifier == stashed.slots[0].identifier
    bone.rotation_quaternion = (1.0, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(_pose_at(rig, bone.name, 5), q1, atol=1e-5)

    track = kf.push_to_nla(rig, second, start_frame=1, mute=False)
    anim.action = None
    bone.rotation_quaternion = (1.0, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(_pose_at(rig, bone.name, 5), q2, atol=1e-5)

    track.mute = True
    anim.nla_tracks[kf.STASH_TRACK].mute = False
    bone.rotation_quaternion = (1.0, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(_pose_at(rig, bone.name, 5), users_q, atol=1e-5)
