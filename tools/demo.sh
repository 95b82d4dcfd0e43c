#!/usr/bin/env bash
# The demo, from a fresh clone: build, train on the bundled synthetic example
# set, generate motion for the held-out piece (not in the training set), put
# it on both sample rigs in Blender with the music as a sound strip, save the
# .blend files and render short preview videos. Outputs go to out/demo/;
# the same again on the newest Blender that tools/setup.sh set up as a Python
# module (5.0, with the extension zip) go to out/demo/blender-<version>/.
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
speed=fast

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
extension_zip="$(ls "$build"/midi_motion-*-extension.zip | tail -n 1)"
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT

# The scene of one rig, in one Blender: demo_scene RIG OUTDIR LABEL COMMAND...
# (COMMAND runs tools/demo_scene.py with the arguments that follow it).
demo_scene() {
  local rig="$1" dir="$2" label="$3"
  shift 3
  echo "=== demo: $label, $rig rig ==="
  mkdir -p "$dir"
  local log="$dir/blender_${rig}.log"
  if ! env BLENDER_USER_CONFIG="$profile/$label/config" BLENDER_USER_SCRIPTS="$profile/$label/scripts" \
       BLENDER_USER_DATAFILES="$profile/$label/datafiles" BLENDER_USER_EXTENSIONS="$profile/$label/extensions" \
       "$@" --model "$out/model.json" --song "$song" --track "$track" \
         --rig "$rig" --seed "$seed" --speed "$speed" --seconds "$seconds" --out "$dir" >"$log" 2>&1; then
    tail -n 30 "$log" >&2
    echo "demo: $label failed for the $rig rig (full log: $log)" >&2
    exit 1
  fi
  grep "^demo:" "$log" || true
  test -e "$dir/${rig}_dance.blend" || { echo "demo: the $rig scene was not made in $label" >&2; exit 1; }
}

for rig in metarig mixamo; do
  demo_scene "$rig" "$out" "Blender" \
    blender -b --factory-startup --python-exit-code 1 --python "$repo/tools/demo_scene.py" -- --addon-zip "$addon_zip"
done

# The newest Blender as a Python module, if tools/setup.sh could make one.
# shellcheck source=bpy/envs.sh
source "$repo/tools/bpy/envs.sh"
newest=""
for name in $(bpy_env_names); do
  if bpy_env_ready "$name"; then newest="$name"; fi
done
newest_out=""
if [ -n "$newest" ]; then
  newest_out="$out/blender-$(bpy_env_version "$newest")"
  for rig in metarig mixamo; do
    demo_scene "$rig" "$newest_out" "Blender-$(bpy_env_version "$newest")" \
      "$(bpy_env_dir "$newest")/bin/python" "$repo/tools/demo_scene.py" -- --addon-zip "$extension_zip"
  done
else
  echo "demo: no newer Blender as a Python module is set up ($(bpy_env_why_not "$(bpy_env_names | tail -n 1)")); rendered on Debian's Blender only"
fi

echo
echo "=== demo: outputs in $out ==="
echo "  model (trained on the synthetic set): $out/model.json"
[ -e "$out/heldout_take.csv" ] && echo "  generated take (CSV, body frame):     $out/heldout_take.csv"
[ -e "$out/heldout_arms.bvh" ] && echo "  generated arms (BVH):                 $out/heldout_arms.bvh"
dirs=("$out")
if [ -n "$newest_out" ]; then dirs+=("$newest_out"); fi
for dir in "${dirs[@]}"; do
  [ "$dir" = "$out" ] && echo "  in Debian's Blender:" || echo "  in Blender $(bpy_env_version "$newest") (the bpy module):"
  for rig in metarig mixamo; do
    echo "    $rig rig scene:   $dir/${rig}_dance.blend"
    if [ -e "$dir/${rig}_dance.mp4" ]; then
      echo "    $rig rig preview: $dir/${rig}_dance.mp4"
    else
      echo "    $rig rig preview: $dir/${rig}_dance_frames/"
    fi
  done
done
