#!/usr/bin/env bash
# Configures and builds everything (native libraries, Python module, add-on
# zips, tests) into ./build, after installing what is missing.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${MIDIMOTION_BUILD_DIR:-$repo/build}"
bash "$repo/tools/setup.sh"
# Configure checks that every Blender the tests run embeds the Python the
# module is built for: Debian's and those of tools/setup.sh's environments.
# shellcheck source=bpy/envs.sh
source "$repo/tools/bpy/envs.sh"
bpy_pythons=""
for name in $(bpy_env_names); do
  if bpy_env_ready "$name"; then bpy_pythons="$bpy_pythons${bpy_pythons:+;}$(bpy_env_dir "$name")/bin/python"; fi
done
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMIDIMOTION_PYTHON=/usr/bin/python3 \
  -DMIDIMOTION_BPY_PYTHONS="$bpy_pythons" >"$build.configure.log" 2>&1 || {
  cat "$build.configure.log" >&2
  exit 1
}
grep -A12 "^-- MIDI Motion" "$build.configure.log" || true
rm -f "$build.configure.log"
cmake --build "$build" -j "$(nproc)"
