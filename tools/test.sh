#!/usr/bin/env bash
# Runs every test: builds once, then the GoogleTest suites (CTest), the
# package and command-line tests (pytest with Debian's Python), and the
# Blender tests on every Blender here (pytest inside headless Debian Blender
# 3.4, and in Blender 4.5 LTS and 5.0 as Python modules, each with a
# throw-away profile; a Blender whose environment could not be made is
# reported as skipped, with the reason).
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

# The Blender suite on every Blender here: Debian's 3.4 (the executable,
# headless) and each Blender tools/setup.sh made an environment for (the bpy
# module in plain Python). Each gets a throw-away user profile.
# shellcheck source=bpy/envs.sh
source "$repo/tools/bpy/envs.sh"
skipped=()
profile_root="$(mktemp -d)"
trap 'rm -rf "$profile_root"' EXIT
profile_env() {  # NAME: the BLENDER_USER_* variables of a fresh profile
  local p="$profile_root/$1"
  echo "BLENDER_USER_CONFIG=$p/config BLENDER_USER_SCRIPTS=$p/scripts" \
       "BLENDER_USER_DATAFILES=$p/datafiles BLENDER_USER_EXTENSIONS=$p/extensions"
}

echo "=== Blender tests: Debian's Blender $(blender --version 2>/dev/null | sed -n '1s/^Blender //p') ==="
env $(profile_env debian) \
  blender -b --factory-startup --python-exit-code 1 \
  --python "$repo/blender_tests/run.py" -- -q || status=1

for name in $(bpy_env_names); do
  echo "=== Blender tests: Blender $(bpy_env_version "$name") (bpy module) ==="
  if ! bpy_env_ready "$name"; then
    why="$(bpy_env_why_not "$name")"
    echo "SKIPPED: the Blender $name suite did not run: $why"
    skipped+=("Blender $name ($why)")
    continue
  fi
  # pytest's 5 ("no tests collected") is a failure too.
  # The time limit is a guard against a Blender that hangs (CI has a limit
  # of its own); the suite takes minutes.
  (cd "$repo/blender_tests" && env $(profile_env "$name") timeout --kill-after=30 1800 \
     "$(bpy_env_dir "$name")/bin/python" -m pytest -p no:cacheprovider -c pytest.ini --rootdir . -q .) ||
    { echo "test: the Blender $name suite FAILED (or hung: exit status 124 is the time limit)" >&2; status=1; }
done

for s in "${skipped[@]}"; do echo "test: SKIPPED, not passed: the Blender suite on $s" >&2; done
if [ "$status" -ne 0 ]; then
  echo "test: some tests FAILED" >&2
elif [ "${#skipped[@]}" -gt 0 ]; then
  echo "test: every suite that ran passed; ${#skipped[@]} Blender suite(s) SKIPPED (above)"
else
  echo "test: all suites passed"
fi
exit "$status"
