"""Fixtures for the tests of the midimotion package and command line, run
with Debian's Python outside Blender against the built package."""

import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BUILD = os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build"))
sys.path.insert(0, os.path.join(BUILD, "python"))


@pytest.fixture
def shared_data():
    """../shared/data beside the checkout, or a skip with the reason."""
    path = os.environ.get("MIDIMOTION_SHARED_DATA") or os.path.join(os.path.dirname(REPO), "shared", "data")
    if not os.path.isdir(path):
        pytest.skip("../shared/data is not beside this checkout (set MIDIMOTION_SHARED_DATA); skipping a real-file test")
    return path


@pytest.fixture
def repo_dir():
    return REPO


@pytest.fixture
def cli():
    """Runs the repository's midimotion wrapper; returns the CompletedProcess."""

    def run(*args, check=True, input=None):
        proc = subprocess.run([os.path.join(REPO, "midimotion")] + [str(a) for a in args],
                              capture_output=True, text=True, input=input,
                              env=dict(os.environ, MIDIMOTION_BUILD_DIR=BUILD))
        if check and proc.returncode != 0:
            raise AssertionError("midimotion %s failed (%d):\n%s%s" % (
                " ".join(map(str, args)), proc.returncode, proc.stdout, proc.stderr))
        return proc

    return run
