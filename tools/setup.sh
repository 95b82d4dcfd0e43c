#!/usr/bin/env bash
# Installs what MIDI Motion needs from Debian's packages, and nothing else.
# Quick when everything is there (one dpkg query). As root it runs apt-get;
# otherwise it prints the exact command to run and fails.
set -euo pipefail

packages=(
  cmake g++ make pkg-config git
  python3 python3-dev pybind11-dev libeigen3-dev nlohmann-json3-dev libhidapi-dev
  googletest libgtest-dev
  blender python3-numpy python3-pytest python3-mido python3-scipy
  python3-sklearn  # a test reference only (python_tests/test_posemap.py, bench/posemap)
  xvfb xauth  # a virtual X display (xvfb-run needs xauth) for blender_tests/test_train_modal.py
  fluidsynth fluid-soundfont-gm
  libsmf-dev libportsmf-dev
)
# Optional extras a caller may ask for (tools/fuzz_midi.sh asks for clang).
if [ "$#" -gt 0 ]; then packages+=("$@"); fi

# One dpkg query for the whole list; a package dpkg has never heard of is missing too.
installed=" $(dpkg-query -W -f='${Package}=${Status}\n' "${packages[@]}" 2>/dev/null |
  sed -n 's/=install ok installed$//p' | tr '\n' ' ' || true)"
missing=()
for p in "${packages[@]}"; do
  case "$installed" in
    *" $p "*) ;;
    *) missing+=("$p") ;;
  esac
done

if [ "${#missing[@]}" -eq 0 ]; then
  exit 0
fi

echo "setup: installing missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: not root; run this and try again:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q "${missing[@]}"
