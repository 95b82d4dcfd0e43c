#!/usr/bin/env bash
# Generation + IK + bake of a three-minute piece into Blender, against
# per-key keyframe_insert and Blender's BVH importer (see bake_bench.py).
#
#   bash bench/generate/run.sh [--json OUT.json]
#
# Uses the build in MIDIMOTION_BUILD_DIR (default ./build; run tools/build.sh
# first), trains a model on the bundled synthetic set, composes a
# three-minute piece by looping the held-out synthetic piece's notes, and runs
# the Blender side with a throw-away user profile.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export MIDIMOTION_BUILD_DIR="${MIDIMOTION_BUILD_DIR:-$repo/build}"
build="$MIDIMOTION_BUILD_DIR"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$repo/midimotion" train "$repo/examples/synthetic/examples.json" -o "$work/model.json" >/dev/null
/usr/bin/python3 "$repo/bench/generate/make_long_song.py" \
  "$repo/examples/synthetic/songs/synthetic_heldout.mid" "$work/three_minutes.mid" --seconds 180

addon_zip="$(ls "$build"/midi_motion-*-addon.zip | tail -n 1)"
BLENDER_USER_CONFIG="$work/config" BLENDER_USER_SCRIPTS="$work/scripts" BLENDER_USER_DATAFILES="$work/datafiles" \
  blender -b --factory-startup --python-exit-code 1 --python "$repo/bench/generate/bake_bench.py" -- \
    --addon-zip "$addon_zip" --model "$work/model.json" --song "$work/three_minutes.mid" "$@" \
  2>&1 | sed -n '/^BENCH /,/^}/p'
