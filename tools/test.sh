#!/usr/bin/env bash
# Runs every test: builds once, then the GoogleTest suites (CTest), the
# package and command-line tests (pytest with Debian's Python), and the
# Blender tests (pytest inside headless Blender with a throw-away profile).
# Every suite runs even if an earlier one fails; the exit status is non-zero
# when any test failed.
set -uo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export MIDIMOTION_BUILD_DIR="${MIDIMOTION_BUILD_DIR:-$repo/build}"
build="$MIDIMOTION_BUILD_DIR"

bash "$repo/tools/build.sh" || { echo "test: the build failed" >&2; exit 1; }

status=0
echo "=== C++ tests (CTest) ==="
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" || status=1

echo "=== Python package and command-line tests ==="
/usr/bin/python3 -m pytest -q "$repo/python_tests" || status=1

echo "=== Blender tests ==="
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
BLENDER_USER_CONFIG="$profile/config" BLENDER_USER_SCRIPTS="$profile/scripts" \
BLENDER_USER_DATAFILES="$profile/datafiles" \
  blender -b --factory-startup --python-exit-code 1 \
  --python "$repo/blender_tests/run.py" -- -q || status=1

if [ "$status" -ne 0 ]; then
  echo "test: some tests FAILED" >&2
else
  echo "test: all suites passed"
fi
exit "$status"
