"""Runs the Blender test suite inside Blender and exits with pytest's status.

    blender -b --factory-startup --python-exit-code 1 --python blender_tests/run.py -- [pytest args]

The add-on zip is taken from MIDIMOTION_BUILD_DIR (default: <repo>/build).
Run it through tools/test.sh, which also gives Blender a throw-away user
profile (BLENDER_USER_CONFIG / BLENDER_USER_SCRIPTS) so nothing of the
user's is touched.

With Blender as a Python module (PyPI's bpy, the environments of
tools/setup.sh) the same suite runs without this file:

    cd blender_tests && ENV/bin/python -m pytest -p no:cacheprovider -c pytest.ini --rootdir . -q .

(conftest.py then makes the throw-away profile itself unless one is given).
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    import pytest

    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if HERE not in sys.path:
        sys.path.insert(0, HERE)
    # Test paths given after "--" narrow the run; otherwise run the whole folder.
    paths = [a for a in argv if not a.startswith("-") and (a.endswith(".py") or "::" in a or os.path.isdir(a))]
    code = pytest.main(["-p", "no:cacheprovider", "--rootdir", HERE, "-c",
                        os.path.join(HERE, "pytest.ini")] + ([] if paths else [HERE]) + argv)
    # pytest's 5 means "no tests collected": that is a failure here.
    sys.stdout.flush()
    sys.exit(int(code) if int(code) != 5 else 1)


main()
