#!/usr/bin/env bash
# The demo, from a fresh clone: build, train on the bundled synthetic example
# set, generate motion for the held-out piece (not in the training set), put
# it on both sample rigs in Blender with the music as a sound strip, save the
# .blend files and render short preview videos. Outputs go to out/demo/.
#
#   bash tools/demo.sh            # everything
#   DEMO_SECONDS=8 bash tools/demo.sh   # a shorter preview
#   DEMO_SKIP_BUILD=1 bash tools/demo.sh  # reuse the build in MIDIMOTION_BUILD_DIR
#
# Blender runs headless with a throw-away user profile (the add-on is
# installed from the built zip there), so nothing of yours is touched.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export MIDIMOTION_BUILD_DIR="${MIDIMOTION_BUILD_DIR:-$repo/build}"
build="$MIDIMOTION_BUILD_DIR"
out="$repo/out/demo"
seconds="${DEMO_SECONDS:-10}"
synthetic="$repo/examples/synthetic"
song="$synthetic/songs/synthetic_heldout.mid"
track=1
seed=3
speed=medium

echo "=== demo: build ==="
if [ "${DEMO_SKIP_BUILD:-0}" = 1 ]; then echo "(DEMO_SKIP_BUILD=1: using the build in $build)"; else bash "$repo/tools/build.sh"; fi
mkdir -p "$out"

echo "=== demo: train on $synthetic/examples.json ==="
"$repo/midimotion" train "$synthetic/examples.json" -o "$out/model.json"

echo "=== demo: generate for the held-out piece $(basename "$song") ==="
# The command-line generation (a CSV take and a BVH of the solved arms, for
# other tools); the Blender step below generates onto the rigs itself.
"$repo/midimotion" generate "$out/model.json" "$song" --track "$track" --speed "$speed" --seed "$seed" \
  --fps 60 -o "$out/heldout_take.csv" --bvh "$out/heldout_arms.bvh" \
  || echo "demo: warning: 'midimotion generate' failed; continuing with the Blender step" >&2

addon_zip="$(ls "$build"/midi_motion-*-addon.zip | tail -n 1)"
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
for rig in metarig mixamo; do
  echo "=== demo: Blender, $rig rig ==="
  log="$out/blender_${rig}.log"
  if ! BLENDER_USER_CONFIG="$profile/config" BLENDER_USER_SCRIPTS="$profile/scripts" \
       BLENDER_USER_DATAFILES="$profile/datafiles" \
       blender -b --factory-startup --python-exit-code 1 --python "$repo/tools/demo_scene.py" -- \
         --addon-zip "$addon_zip" --model "$out/model.json" --song "$song" --track "$track" \
         --rig "$rig" --seed "$seed" --speed "$speed" --seconds "$seconds" --out "$out" >"$log" 2>&1; then
    tail -n 30 "$log" >&2
    echo "demo: Blender failed for the $rig rig (full log: $log)" >&2
    exit 1
  fi
  grep "^demo:" "$log" || true
  test -e "$out/${rig}_dance.blend" || { echo "demo: the $rig scene was not made" >&2; exit 1; }
done

echo
echo "=== demo: outputs in $out ==="
echo "  model (trained on the synthetic set): $out/model.json"
[ -e "$out/heldout_take.csv" ] && echo "  generated take (CSV, body frame):     $out/heldout_take.csv"
[ -e "$out/heldout_arms.bvh" ] && echo "  generated arms (BVH):                 $out/heldout_arms.bvh"
for rig in metarig mixamo; do
  echo "  $rig rig scene:   $out/${rig}_dance.blend"
  if [ -e "$out/${rig}_dance.mp4" ]; then
    echo "  $rig rig preview: $out/${rig}_dance.mp4"
  else
    echo "  $rig rig preview: $out/${rig}_dance_frames/"
  fi
done
