"""The core's rotation conversions (``_core.rotations_to_quaternions``,
``_core.quaternions_to_rotations``, what the pose map reads and writes
bones with) against Blender's own, ``mathutils``, on every rotation mode.
mathutils computes in single precision, so the comparisons allow 1e-6."""

import importlib
import math

import mathutils
import numpy as np
import pytest

from blender_version import ADDON

EULER_ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")


def _core():
    return importlib.import_module(ADDON + ".midimotion")._core


def _same_rotation(a, b, atol=1e-6):
    """Quaternions equal up to sign."""
    a, b = np.asarray(a), np.asarray(b)
    return min(np.abs(a - b).max(), np.abs(a + b).max()) < atol


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_euler_channels_give_blenders_quaternions(order):
    rng = np.random.default_rng(7)
    # Angles well past +-pi, and gimbal lock (the middle axis at +-90 degrees).
    values = rng.uniform(-2 * math.pi, 2 * math.pi, (200, 3))
    values[:5] = [[0.3, math.pi / 2, -1.1], [0.2, -math.pi / 2, 0.4], [0, 0, 0], [math.pi, 0, 0], [0, 0, -math.pi]]
    got = _core().rotations_to_quaternions(values, order)
    want = np.array([tuple(mathutils.Euler(v, order).to_quaternion()) for v in values])
    np.testing.assert_allclose(got, want, atol=1e-6)


def test_axis_angle_and_quaternion_channels_give_blenders_quaternions():
    rng = np.random.default_rng(8)
    aa = np.column_stack([rng.uniform(-7, 7, 100), rng.normal(size=(100, 3)) * rng.uniform(0.1, 5, (100, 1))])
    aa[0] = (1.0, 0.0, 0.0, 0.0)  # a zero axis is no rotation
    got = _core().rotations_to_quaternions(aa, "AXIS_ANGLE")
    want = np.array([tuple(mathutils.Quaternion(v[1:], v[0])) if np.any(v[1:]) else (1, 0, 0, 0) for v in aa])
    np.testing.assert_allclose(got, want, atol=1e-6)
    q = rng.normal(size=(10, 4))
    np.testing.assert_array_equal(_core().rotations_to_quaternions(q, "QUATERNION"), q)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_quaternions_give_continuous_euler_angles_of_the_same_rotations(order):
    # A path that turns several times about a tilted axis: Blender's
    # compatible Euler follows it without flips, and so must ours.
    t = np.linspace(0.0, 1.0, 400)
    axis = mathutils.Vector((0.3, 0.8, -0.5)).normalized()
    quats = np.array([tuple(mathutils.Quaternion(axis, 5 * math.pi * s) @ mathutils.Quaternion((0, 0, 1), s))
                      for s in t])
    start = mathutils.Euler((0.1, 0.2, 0.3), order)
    got = _core().quaternions_to_rotations(quats, order, tuple(start))
    prev, want = start, []
    for q in quats:
        prev = mathutils.Quaternion(q).to_euler(order, prev)
        want.append(tuple(prev))
    for g, q in zip(got, quats):
        assert _same_rotation(mathutils.Euler(g, order).to_quaternion(), q)
    # No jumps: every step as small as Blender's.
    steps = np.abs(np.diff(got, axis=0)).sum(axis=1)
    blender_steps = np.abs(np.diff(np.array(want), axis=0)).sum(axis=1)
    assert steps.max() <= blender_steps.max() + 1e-5
    np.testing.assert_allclose(got, want, atol=1e-5)


def test_quaternions_give_blenders_axis_angle():
    rng = np.random.default_rng(9)
    quats = rng.normal(size=(100, 4))
    got = _core().quaternions_to_rotations(quats, "AXIS_ANGLE")
    for (angle, x, y, z), q in zip(got, quats):
        assert 0.0 <= angle <= math.pi + 1e-12
        assert _same_rotation(mathutils.Quaternion((x, y, z), angle), np.asarray(q) / np.linalg.norm(q))
    np.testing.assert_allclose(_core().quaternions_to_rotations([[1.0, 0, 0, 0]], "AXIS_ANGLE"), [[0, 0, 1, 0]])


def test_bad_modes_and_shapes_are_refused_naming_the_field():
    mm = importlib.import_module(ADDON + ".midimotion")
    with pytest.raises(mm.MidiMotionError, match="AXIS_ANGEL") as err:
        _core().rotations_to_quaternions(np.zeros((2, 3)), "AXIS_ANGEL")
    assert err.value.field == "rotation_mode"
    with pytest.raises(mm.MidiMotionError) as err:
        _core().rotations_to_quaternions(np.zeros((2, 4)), "XYZ")
    assert err.value.field == "values"
    with pytest.raises(mm.MidiMotionError, match="row 1") as err:
        _core().quaternions_to_rotations([[1.0, 0, 0, 0], [0, 0, 0, 0]], "XYZ")
    assert err.value.field == "quaternions"
