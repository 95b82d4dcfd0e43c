"""Fixtures for the tests that run inside headless Blender.

The session installs the staged add-on zip through Blender's own operator
(as a user would), enables it, and each test starts from an empty file.
"""

import os
import sys

import bpy
import pytest

from addon_install import ADDON, addon_zip, install_and_enable

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BUILD = os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build"))


def pytest_sessionstart(session):
    if "--factory-startup" not in sys.argv:
        raise RuntimeError("run Blender with --factory-startup for the tests")
    install_and_enable(addon_zip(BUILD))


@pytest.fixture(autouse=True)
def empty_file():
    """Every test starts from an empty scene with the add-on still enabled."""
    bpy.ops.wm.read_homefile(use_empty=True)
    yield


@pytest.fixture
def mm():
    """The bundled midimotion package (with its compiled core) of the installed add-on."""
    import importlib

    return importlib.import_module(ADDON + ".midimotion")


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


@pytest.fixture(scope="session")
def build_dir():
    return BUILD


@pytest.fixture
def make_rigs(repo_dir):
    """sample_rigs/make_rigs.py: ``make_rigs.build("metarig" | "mixamo")`` builds a rig in the scene."""
    import importlib

    path = os.path.join(repo_dir, "sample_rigs")
    if path not in sys.path:
        sys.path.insert(0, path)
    return importlib.import_module("make_rigs")


@pytest.fixture(scope="module")
def model_json():
    """A tiny model trained on the bundled synthetic example set, as JSON (kept
    for the module): the learn pipeline with few iterations, for tests of the
    plumbing around a model, not of its quality."""
    import importlib

    mm = importlib.import_module(ADDON + ".midimotion")
    examples = importlib.import_module(ADDON + ".midimotion.examples")
    training = importlib.import_module(ADDON + ".midimotion.training")
    manifest = os.path.join(REPO, "examples", "synthetic", "examples.json")
    if not os.path.exists(manifest):
        pytest.fail("the bundled synthetic example set is missing: %s" % manifest)
    example_set = examples.ExampleSet.load(manifest)
    learn = mm._core.LearnParams()
    learn.max_iterations = 15
    learn.hidden_units = 4
    model = training.train_example_set(example_set, learn=learn)
    return model.to_json()
