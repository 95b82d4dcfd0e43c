#!/usr/bin/env bash
# Configures and builds everything (native libraries, Python module, add-on
# zips, tests) into ./build, after installing what is missing.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${MIDIMOTION_BUILD_DIR:-$repo/build}"
bash "$repo/tools/setup.sh"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMIDIMOTION_PYTHON=/usr/bin/python3 >"$build.configure.log" 2>&1 || {
  cat "$build.configure.log" >&2
  exit 1
}
grep -A12 "^-- MIDI Motion" "$build.configure.log" || true
rm -f "$build.configure.log"
cmake --build "$build" -j "$(nproc)"
