"""Runs a driver script in a second, windowed Blender for the windowed tests
(test_train_modal.py, test_midi_record_modal.py, test_pose_map_modal.py).

Headless ``blender -b`` (this suite) has no window, so modal operators'
timers, Esc and their clean-up only run in a Blender that has one: the
driver runs in Blender under Xvfb (a virtual X display) with
``--enable-event-simulate``, its own throw-away user profile and Blender's
temporary files in the test's folder, and writes what it saw to a JSON file
(see windowed_driver.py) that the tests assert on.
"""

import collections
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

# xvfb-run's default screen is 8 bits deep, too few for Blender's OpenGL. The
# window fills the screen, and a small one keeps software drawing cheap: a
# full redraw of 1280 x 720 took 0.2 s idle and 0.5 s beside a training, and
# every progress update redraws the window.
SCREEN = "-screen 0 640x480x24"

# The driver's record (its RESULTS), how the windowed Blender exited, its
# output and how long it ran.
Run = collections.namedtuple("Run", "data returncode output seconds")


def tail(text, lines=60):
    return "\n".join(text.splitlines()[-lines:])


def require_window(what, module_skips=True):
    """Skips (with the reason) where no windowed Blender can run `what`: with
    Blender as the bpy module (when `module_skips`) or without xvfb-run."""
    if module_skips and IS_MODULE:
        pytest.skip("Blender %s runs here as the bpy module, which has no window: the windowed %s "
                    "test runs in the Blender executable (Debian's 3.4)" % (VERSION_STRING, what))
    xvfb_run = shutil.which("xvfb-run")
    if xvfb_run is None:
        pytest.skip("xvfb-run is missing (Debian package xvfb, installed by tools/setup.sh): "
                    "the windowed %s test needs a virtual X display" % what)
    return xvfb_run


def run_driver(xvfb_run, tmp, build_dir, driver, args, timeout_s):
    """Runs `driver` -- RESULTS.json ADDON.zip *args in a windowed Blender in
    the folder `tmp`; fails the test when it hangs past timeout_s, writes no
    results or reports an error or its watchdog. Returns a Run."""
    results = str(tmp / "results.json")
    env = dict(os.environ, TMPDIR=str(tmp), BLENDER_USER_CONFIG=str(tmp / "config"),
               BLENDER_USER_SCRIPTS=str(tmp / "scripts"), BLENDER_USER_DATAFILES=str(tmp / "datafiles"))
    cmd = [xvfb_run, "-a", "-s", SCREEN, bpy.app.binary_path, "--factory-startup", "--enable-event-simulate",
           "--python", driver, "--", results, addon_zip(build_dir)] + list(args)
    start = time.monotonic()
    # A session of its own, so that a timeout ends xvfb-run, Xvfb and Blender together.
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, text=True,
                            start_new_session=True)
    try:
        output, _ = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        output, _ = proc.communicate()
        pytest.fail("the windowed Blender did not end within %.0f s; its output ended with:\n%s"
                    % (timeout_s, tail(output)))
    seconds = time.monotonic() - start
    if not os.path.isfile(results):
        pytest.fail("the windowed Blender (exit status %d) wrote no results; its output ended with:\n%s"
                    % (proc.returncode, tail(output)))
    with open(results) as f:
        data = json.load(f)
    if data["error"] or data["watchdog"]:
        pytest.fail("the driver stopped (exit status %d): %s\nBlender's output ended with:\n%s"
                    % (proc.returncode, data["error"] or "watchdog after a stuck step", tail(output)))
    return Run(data, proc.returncode, output, seconds)


def scenario(run, name):
    """The record of scenario `name`; fails, saying which ran, when it did not."""
    assert name in run.data["scenarios"], "scenario %r did not run; ran %s\n%s" % (
        name, run.data["ran"], tail(run.output))
    return run.data["scenarios"][name]
