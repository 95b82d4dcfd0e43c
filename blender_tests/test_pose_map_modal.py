"""Build Pose Map and the modal Pose Map tool as a user meets them, in a
windowed Blender under Xvfb (see test_train_modal.py for why a second,
windowed Blender, and how). ``pose_map_modal_driver.py`` clicks Build Pose
Map, frames the map in the 3D View, runs the tool, turns the wheel, moves
the mouse over frames' points, keys with I and a click, presses Esc, and
records a path while the timeline plays; the tests assert on its record.

Alone: ``blender -b --factory-startup --python-exit-code 1 --python
blender_tests/run.py -- -q blender_tests/test_pose_map_modal.py``.
"""

import json
import os
import shutil
import signal
import subprocess
import time

import bpy
import pytest

from addon_install import addon_zip
from blender_version import IS_MODULE, VERSION_STRING

HERE = os.path.dirname(os.path.abspath(__file__))
DRIVER = os.path.join(HERE, "pose_map_modal_driver.py")
SCREEN = "-screen 0 640x480x24"  # as test_train_modal.py: 24 bits, small for software drawing
TIMEOUT_S = 150.0  # the driver's own watchdog stops it at 90 s
ANGLE_TOL = 1e-5   # radians: float F-curve values against the stored postures


def _tail(text, lines=60):
    return "\n".join(text.splitlines()[-lines:])


@pytest.fixture(scope="module")
def run(tmp_path_factory, build_dir):
    if IS_MODULE:
        pytest.skip("Blender %s runs here as the bpy module, which has no window: the windowed Pose Map "
                    "test runs in the Blender executable (Debian's 3.4)" % VERSION_STRING)
    xvfb_run = shutil.which("xvfb-run")
    if xvfb_run is None:
        pytest.skip("xvfb-run is missing (Debian package xvfb, installed by tools/setup.sh): "
                    "the windowed Pose Map test needs a virtual X display")
    tmp = tmp_path_factory.mktemp("windowed_pose_map")
    results = str(tmp / "results.json")
    env = dict(os.environ, TMPDIR=str(tmp), BLENDER_USER_CONFIG=str(tmp / "config"),
               BLENDER_USER_SCRIPTS=str(tmp / "scripts"), BLENDER_USER_DATAFILES=str(tmp / "datafiles"))
    cmd = [xvfb_run, "-a", "-s", SCREEN, bpy.app.binary_path, "--factory-startup", "--enable-event-simulate",
           "--python", DRIVER, "--", results, addon_zip(build_dir), os.path.dirname(HERE)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, text=True,
                            start_new_session=True)
    try:
        output, _ = proc.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        output, _ = proc.communicate()
        pytest.fail("the windowed Blender did not end within %.0f s; its output ended with:\n%s"
                    % (TIMEOUT_S, _tail(output)))
    if not os.path.isfile(results):
        pytest.fail("the windowed Blender (exit status %d) wrote no results; its output ended with:\n%s"
                    % (proc.returncode, _tail(output)))
    with open(results) as f:
        data = json.load(f)
    if data["error"] or data["watchdog"]:
        pytest.fail("the driver stopped (exit status %d): %s\nBlender's output ended with:\n%s"
                    % (proc.returncode, data["error"] or "watchdog after a stuck step", _tail(output)))
    return data, output


def _scenario(run, name):
    data, output = run
    assert name in data["scenarios"], "scenario %r did not run; ran %s\n%s" % (name, data["ran"], _tail(output))
    return data["scenarios"][name]


def test_build_runs_in_the_background_with_progress_and_leaves_the_map(run):
    rec = _scenario(run, "build")
    assert rec["invoke_returned"] == ["RUNNING_MODAL"]
    assert rec["samples"][0][1] is True, "the build did not run modally"
    assert rec["samples"][-1][1] is False, "the build did not finish within 30 s"
    assert rec["map"] and "Pose Map" in rec["map"]
    assert "160 frames" in rec["status"]


def test_the_mouse_poses_the_rig_from_the_nearest_frame_at_k1(run):
    rec = _scenario(run, "pose")
    assert rec["invoke_returned"] == ["RUNNING_MODAL"]
    assert len(rec["moves"]) == 3
    for move in rec["moves"]:
        # The mouse lands within a pixel of the frame's point; with k = 1
        # (the wheel turned down three times from 4) the rig takes exactly
        # the posture of the frame nearest the point under the mouse.
        assert move["target_distance"] < 0.01, move
        assert move["max_angle"] < ANGLE_TOL, move


def test_i_and_a_click_key_into_a_new_action_and_leave_the_dance_alone(run):
    rec = _scenario(run, "key")
    assert rec["tagged"] and rec["action"] != "Dance"
    assert rec["key_frames"] == [20.0, 50.0]
    assert rec["curves"] > 0
    assert rec["dance_keys"] > 0


def test_esc_restores_the_rig_and_its_action(run):
    rec = _scenario(run, "esc")
    assert rec["max_angle_to_before"] < ANGLE_TOL
    assert rec["max_angle_after_update"] < ANGLE_TOL
    assert rec["action_after"] == "Dance"
    key_action = _scenario(run, "key")["action"]
    assert key_action in rec["nla_actions"], "the keyed Action was dropped"


def test_record_path_keys_the_frames_played_and_stops_playback(run):
    rec = _scenario(run, "record")
    assert rec["playing_after"] is False
    assert len(rec["new_actions"]) == 1
    start, end = rec["key_frame_span"]
    assert start == 1.0 and end >= start + 2, rec  # frames played in about 1.6 s of software drawing
    assert rec["keys"] >= 2 * rec["curves"]
    assert rec["action_after"] == rec["new_actions"][0]
