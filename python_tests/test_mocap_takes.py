"""CSV takes, joint detection and extraction through the Python API."""

import os

import numpy as np
import pytest

from midimotion import MidiMotionError, _core

io = _core.io


def _take(n=50, fps=60.0):
    rng = np.random.default_rng(3)
    return _core.Take(fps, rng.normal(size=(n, 3)) / 7, rng.normal(size=(n, 3)) / 9, 0.61, 0.6, "unit test")


def test_csv_round_trip_is_exact(tmp_path):
    t = _take()
    path = str(tmp_path / "t.csv")
    io.write_take_csv(path, t, {"piece": "a", "take": 2})
    back, md = io.read_take_csv(path)
    assert np.array_equal(back.left, t.left) and np.array_equal(back.right, t.right)
    assert back.fps == t.fps and back.left_arm_length == 0.61 and back.source == "unit test"
    assert md["piece"] == "a" and md["take"] == "2" and md["fps"] == "60"
    assert os.listdir(tmp_path) == ["t.csv"]
    with open(path) as f:
        text = f.read()
    assert io.TAKE_CSV_HEADER + "\n" in text


def test_csv_errors_name_file_and_line(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("# fps: 60\n" + io.TAKE_CSV_HEADER + "\n0,0,0,0,0,0,0\n0.1,0,0,0,0,0\n")
    with pytest.raises(MidiMotionError) as e:
        io.read_take_csv(str(path))
    assert e.value.line == 4 and e.value.path == str(path) and "7 columns" in e.value.message


def test_detect_failure_lists_names():
    with pytest.raises(MidiMotionError) as e:
        io.detect_arm_joints(["Bone", "Bone.001"])
    assert e.value.kind == "invalid_data" and "Bone, Bone.001" in str(e.value)


def test_take_from_world_positions_blender_axes():
    n = 40
    yaw = np.linspace(0, 2, n)
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.zeros((n, 4, 4))
    rot[:, 0, 0], rot[:, 0, 1], rot[:, 1, 0], rot[:, 1, 1] = c, -s, s, c
    rot[:, 2, 2] = rot[:, 3, 3] = 1

    def world(v):
        v = np.asarray(v, float)
        return np.einsum("fij,j->fi", rot[:, :3, :3], v) + [0, 0, 1.5]

    t = io.take_from_world_positions(30.0, world([0.2, 0, 0]), world([-0.2, 0, 0]), world([0.5, -0.2, -0.1]),
                                     world([-0.3, -0.1, -0.4]), rot, out_fps=60.0)
    # Blender: x left, z up, -y forward -> body (x, y, z) = (x, z, -y).
    assert t.frames == 79 and t.fps == 60.0
    np.testing.assert_allclose(t.left, np.tile([0.5, -0.1, 0.2], (79, 1)), atol=1e-12)
    np.testing.assert_allclose(t.right, np.tile([-0.3, -0.4, 0.1], (79, 1)), atol=1e-12)
    with pytest.raises(MidiMotionError):
        io.take_from_world_positions(30.0, np.zeros((5, 3)), np.zeros((4, 3)), np.zeros((5, 3)), np.zeros((5, 3)), rot[:5])
