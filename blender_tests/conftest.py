"""Fixtures for the tests that run inside headless Blender.

The same suite runs inside Debian's Blender 3.4 (``blender -b --python
run.py``) and in plain Python with Blender as the ``bpy`` module (``python
-m pytest blender_tests`` in a virtual environment; tools/test.sh runs 4.5
LTS and 5.0 so). The session installs the add-on as a user of that Blender
would (addon_install.py), enables it, and each test starts from an empty
file. Every test id names the Blender, e.g. ``test_x[blender-5.0.1]``.
"""

import atexit
import importlib.util
import os
import shutil
import sys
import tempfile

_profile = None
if "bpy" not in sys.modules:
    # Plain Python: Blender as a module reads and writes the user's profile
    # unless told otherwise, so it gets a throw-away one (unless the caller,
    # as tools/test.sh, gave one). This must happen before bpy is imported.
    _KINDS = ("CONFIG", "SCRIPTS", "DATAFILES", "EXTENSIONS")
    if not all(os.environ.get("BLENDER_USER_" + k) for k in _KINDS):
        _profile = tempfile.mkdtemp(prefix="midimotion-blender-profile-")
        atexit.register(shutil.rmtree, _profile, True)
        for _k in _KINDS:
            os.environ["BLENDER_USER_" + _k] = os.path.join(_profile, _k.lower())

import bpy  # noqa: E402
import pytest  # noqa: E402

from addon_install import ADDON, install_and_enable, package_zip  # noqa: E402
from blender_version import IS_MODULE, TEST_ID, VERSION_STRING  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BUILD = os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build"))


def _load_shared_test_module(name):
    """A module the package tests keep (python_tests/NAME.py), loaded
    by its path as ``NAME`` so the test files here import it by name."""
    spec = importlib.util.spec_from_file_location(name, os.path.join(REPO, "python_tests", name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    sys.modules[name] = module


_load_shared_test_module("smf_bytes")  # Standard MIDI File bytes built in the test


def pytest_sessionstart(session):
    if not IS_MODULE and "--factory-startup" not in sys.argv:
        raise RuntimeError("run Blender with --factory-startup for the tests")
    install_and_enable(package_zip(BUILD))


_exit_status = None


@pytest.hookimpl(trylast=True)
def pytest_sessionfinish(session, exitstatus):
    global _exit_status
    _exit_status = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    # Blender 4.5 as a module can hang for ever in its own exit handlers (a
    # static's destructor waits on a condition variable that its file-closing
    # thread still waits on). Every result is reported by now, so the process
    # leaves with pytest's status without running them.
    if IS_MODULE and _exit_status is not None:
        if _profile is not None:
            shutil.rmtree(_profile, True)
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_exit_status)


def pytest_report_header(config):
    return "Blender %s (%s), add-on module %s" % (
        VERSION_STRING, "bpy module in %s" % sys.executable if IS_MODULE else bpy.app.binary_path, ADDON)


def pytest_generate_tests(metafunc):
    # The one-value parameter of the autouse fixture below puts the Blender
    # version into every test id, so the runs on each version stay apart.
    if "blender" in metafunc.fixturenames:
        metafunc.parametrize("blender", [TEST_ID], indirect=True, ids=[TEST_ID])


@pytest.fixture(autouse=True)
def blender(request):
    """The running Blender's test id, ``blender-<major>.<minor>.<patch>``."""
    return request.param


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
