#!/usr/bin/env bash
# Installs what MIDI Motion needs from Debian's packages, then makes the
# virtual environments with Blender 4.5 LTS and 5.0 as Python modules (PyPI's
# bpy, pinned in tools/bpy/*.txt) that the Blender tests and the demo run
# beside Debian's Blender 3.4. Quick when everything is there (one dpkg
# query, one stamp per environment). As root it runs apt-get; otherwise it
# prints the exact command to run and fails. An environment that cannot be
# made (PyPI unreachable) is only warned about: the build needs none of them,
# and tools/test.sh reports that Blender's tests as skipped, with the reason.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  cmake g++ make pkg-config git
  python3 python3-dev python3-venv pybind11-dev libeigen3-dev nlohmann-json3-dev libhidapi-dev libasound2-dev
  googletest libgtest-dev
  blender python3-numpy python3-pytest python3-mido python3-scipy
  python3-sklearn  # a test reference only (python_tests/test_posemap.py, bench/posemap)
  xvfb xauth  # a virtual X display (xvfb-run needs xauth) for blender_tests/test_train_modal.py
  fluidsynth fluid-soundfont-gm
  libsmf-dev libportsmf-dev
  clang libclang-rt-14-dev  # the fuzz harnesses (tools/fuzz.sh; a smoke run of each in python_tests/test_fuzz_smoke.py)
)
# Optional extras a caller may ask for.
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

if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing missing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: not root; run this and try again:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q "${missing[@]}"
fi

# ---- Blender as a Python module, one environment per tools/bpy/<name>.txt ----
# shellcheck source=bpy/envs.sh
source "$repo/tools/bpy/envs.sh"

bpy_env_unavailable() {  # NAME REASON: records why, for tools/test.sh
  rm -rf "$(bpy_env_dir "$1")"
  echo "$2" >"$BPY_ENVS_DIR/$1.unavailable"
  echo "setup: WARNING: Blender $1 as a Python module is not set up: $2." >&2
  echo "setup:   tools/test.sh will report its Blender tests as SKIPPED; details in $BPY_ENVS_DIR/$1.log" >&2
}

make_bpy_env() {  # NAME
  local name="$1" env log pin
  env="$(bpy_env_dir "$name")"
  log="$BPY_ENVS_DIR/$name.log"
  pin="$(bpy_env_version "$name")"
  bpy_env_ready "$name" && return 0
  mkdir -p "$BPY_ENVS_DIR"
  rm -rf "$env" "$BPY_ENVS_DIR/$name.unavailable"
  echo "setup: making $env (bpy $pin from PyPI, with /usr/bin/python3)"
  if ! /usr/bin/python3 -m venv "$env" >"$log" 2>&1; then
    bpy_env_unavailable "$name" "/usr/bin/python3 -m venv failed ($(tail -n 1 "$log"))"
    return 0
  fi
  local pip=("$env/bin/python" -m pip --disable-pip-version-check --timeout 20 --retries 2)
  # Asked once per run (short, so a machine without PyPI builds without delay).
  if [ -z "$pypi" ]; then
    pypi=no
    timeout 45 "$env/bin/python" -m pip --disable-pip-version-check --timeout 10 --retries 1 \
      index versions bpy >>"$log" 2>&1 && pypi=yes
  fi
  if [ "$pypi" != yes ]; then
    bpy_env_unavailable "$name" "PyPI is not reachable from here (pip could not list bpy's releases)"
    return 0
  fi
  if ! "${pip[@]}" install -q --no-input -r "$BPY_REQUIREMENTS_DIR/$name.txt" >>"$log" 2>&1; then
    bpy_env_unavailable "$name" "pip install -r tools/bpy/$name.txt failed ($(tail -n 1 "$log"))"
    return 0
  fi
  local got
  if ! got="$("$env/bin/python" -c 'import bpy; print(bpy.app.version_string)' 2>>"$log" | tail -n 1)"; then
    bpy_env_unavailable "$name" "bpy $pin was installed but does not import ($(tail -n 1 "$log"))"
    return 0
  fi
  bpy_env_wanted_stamp "$name" >"$env/$BPY_STAMP"
  echo "setup: Blender $got ready in $env"
}

pypi=""
for name in $(bpy_env_names); do
  make_bpy_env "$name"
done
