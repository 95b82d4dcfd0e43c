#!/usr/bin/env bash
# Keys an animator edits: sparse Bezier keys against the linear key
# reduction at the same tolerance (see keys_bench.py).
#
#   bash bench/generate/run_keys.sh [--fps 30] [--tolerance 0.5] [--json OUT.json]
#
# Uses the build in MIDIMOTION_BUILD_DIR (default ./build), trains a model on
# the bundled synthetic set, and generates Claire de lune from the shared
# data beside the checkout (MIDIMOTION_SHARED_DATA, default ../shared/data)
# in headless Blender with a throw-away user profile.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export MIDIMOTION_BUILD_DIR="${MIDIMOTION_BUILD_DIR:-$repo/build}"
build="$MIDIMOTION_BUILD_DIR"
shared="${MIDIMOTION_SHARED_DATA:-$(dirname "$repo")/shared/data}"
song="$shared/midi/tonejs_debussy_claire_de_lune.mid"
if [ ! -f "$song" ]; then
  echo "run_keys: $song not found (set MIDIMOTION_SHARED_DATA to the shared data folder)" >&2
  exit 2
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$repo/midimotion" train "$repo/examples/synthetic/examples.json" -o "$work/model.json" >/dev/null
addon_zip="$(ls "$build"/midi_motion-*-addon.zip | tail -n 1)"
BLENDER_USER_CONFIG="$work/config" BLENDER_USER_SCRIPTS="$work/scripts" BLENDER_USER_DATAFILES="$work/datafiles" \
  blender -b --factory-startup --python-exit-code 1 --python "$repo/bench/generate/keys_bench.py" -- \
    --addon-zip "$addon_zip" --model "$work/model.json" \
    --song "$song" "$@" \
  2>&1 | sed -n '/^BENCH /,/^}/p'
