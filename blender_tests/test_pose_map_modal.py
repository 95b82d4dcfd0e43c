"""Build Pose Map and the modal Pose Map tool as a user meets them, in a
windowed Blender under Xvfb (see test_train_modal.py for why a second,
windowed Blender, and how). ``pose_map_modal_driver.py`` clicks Build Pose
Map, frames the map in the 3D View, runs the tool, turns the wheel, moves
the mouse over frames' points, keys with I and a click, presses Esc, and
records a path while the timeline plays; the tests assert on its record.

Alone: ``blender -b --factory-startup --python-exit-code 1 --python
blender_tests/run.py -- -q blender_tests/test_pose_map_modal.py``.
"""

import os

import pytest

from windowed import require_window, run_driver, scenario

HERE = os.path.dirname(os.path.abspath(__file__))
DRIVER = os.path.join(HERE, "pose_map_modal_driver.py")
TIMEOUT_S = 150.0  # the driver's own watchdog stops it at 90 s
ANGLE_TOL = 1e-5   # radians: float F-curve values against the stored postures


@pytest.fixture(scope="module")
def run(tmp_path_factory, build_dir):
    xvfb_run = require_window("Pose Map")
    return run_driver(xvfb_run, tmp_path_factory.mktemp("windowed_pose_map"), build_dir, DRIVER,
                      [os.path.dirname(HERE)], TIMEOUT_S)


def test_build_runs_in_the_background_with_progress_and_leaves_the_map(run):
    rec = scenario(run, "build")
    assert rec["invoke_returned"] == ["RUNNING_MODAL"]
    assert rec["samples"][0][1] is True, "the build did not run modally"
    assert rec["samples"][-1][1] is False, "the build did not finish within 30 s"
    assert rec["map"] and "Pose Map" in rec["map"]
    assert "160 frames" in rec["status"]


def test_the_mouse_poses_the_rig_from_the_nearest_frame_at_k1(run):
    rec = scenario(run, "pose")
    assert rec["invoke_returned"] == ["RUNNING_MODAL"]
    assert len(rec["moves"]) == 3
    for move in rec["moves"]:
        # The mouse lands within a pixel of the frame's point; with k = 1
        # (the wheel turned down three times from 4) the rig takes exactly
        # the posture of the frame nearest the point under the mouse.
        assert move["target_distance"] < 0.01, move
        assert move["max_angle"] < ANGLE_TOL, move


def test_i_and_a_click_key_into_a_new_action_and_leave_the_dance_alone(run):
    rec = scenario(run, "key")
    assert rec["tagged"] and rec["action"] != "Dance"
    assert rec["key_frames"] == [20.0, 50.0]
    assert rec["curves"] > 0
    assert rec["dance_keys"] > 0


def test_esc_restores_the_rig_and_its_action(run):
    rec = scenario(run, "esc")
    assert rec["max_angle_to_before"] < ANGLE_TOL
    assert rec["max_angle_after_update"] < ANGLE_TOL
    assert rec["action_after"] == "Dance"
    key_action = scenario(run, "key")["action"]
    assert key_action in rec["nla_actions"], "the keyed Action was dropped"


def test_record_path_keys_the_frames_played_and_stops_playback(run):
    rec = scenario(run, "record")
    assert rec["playing_after"] is False
    assert len(rec["new_actions"]) == 1
    start, end = rec["key_frame_span"]
    assert start == 1.0 and end >= start + 2, rec  # frames played in about 1.6 s of software drawing
    assert rec["keys"] >= 2 * rec["curves"]
    assert rec["action_after"] == rec["new_actions"][0]
