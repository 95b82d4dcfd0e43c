# Sourced by tools/setup.sh, tools/test.sh and tools/demo.sh (with $repo set):
# where the virtual environments with Blender as a Python module (PyPI's bpy)
# live, and whether each is ready.
#
# One environment per requirements file tools/bpy/<name>.txt (name = the
# Blender line, e.g. 4.5), made from Debian's /usr/bin/python3: PyPI's bpy
# wheels are built for one CPython each (4.5 and 5.0: 3.11, as Debian 12's;
# 5.1 and later: 3.13, which Debian 12 has no package for). They live in a
# cache folder outside the checkout (MIDIMOTION_BPY_ENVS overrides it), so a
# fresh clone reuses them; pip's own cache makes remaking one quick.

BPY_ENVS_DIR="${MIDIMOTION_BPY_ENVS:-${XDG_CACHE_HOME:-$HOME/.cache}/midimotion/bpy-envs}"
BPY_REQUIREMENTS_DIR="$repo/tools/bpy"
BPY_STAMP=.midimotion-requirements

# The environments' names, oldest Blender first.
bpy_env_names() {
  local f
  for f in "$BPY_REQUIREMENTS_DIR"/*.txt; do basename "$f" .txt; done | sort -V
}

bpy_env_dir() { echo "$BPY_ENVS_DIR/$1"; }

# The pinned bpy release of an environment, e.g. 5.0.1.
bpy_env_version() { sed -n 's/^bpy==//p' "$BPY_REQUIREMENTS_DIR/$1.txt"; }

bpy_env_wanted_stamp() { sha256sum <"$BPY_REQUIREMENTS_DIR/$1.txt" | cut -d' ' -f1; }

# True when the environment was made, completely, from its current requirements.
bpy_env_ready() {
  local stamp="$BPY_ENVS_DIR/$1/$BPY_STAMP"
  [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$(bpy_env_wanted_stamp "$1")" ] && [ -x "$BPY_ENVS_DIR/$1/bin/python" ]
}

# Why an environment is not ready (what tools/setup.sh recorded).
bpy_env_why_not() {
  if [ -f "$BPY_ENVS_DIR/$1.unavailable" ]; then
    cat "$BPY_ENVS_DIR/$1.unavailable"
  else
    echo "tools/setup.sh has not made it (or not since tools/bpy/$1.txt changed)"
  fi
}
