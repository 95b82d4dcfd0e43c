"""Installs the staged add-on zip through Blender's own operator (as a user
would) and enables it. Used by conftest.py for the headless suite and by the
drivers that a test runs in a second, windowed Blender."""

import os

import bpy

ADDON = "midi_motion"


def addon_zip(build):
    """The newest ``midi_motion-<version>-addon.zip`` in the build folder."""
    zips = sorted(f for f in os.listdir(build) if f.startswith("midi_motion-") and f.endswith("-addon.zip"))
    if not zips:
        raise RuntimeError("no add-on zip in %s: build the 'addon' target first" % build)
    return os.path.join(build, zips[-1])


def install_and_enable(zip_path):
    result = bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    if "FINISHED" not in result:
        raise RuntimeError("installing the add-on zip failed: %s" % result)
    bpy.ops.preferences.addon_enable(module=ADDON)
    if ADDON not in bpy.context.preferences.addons:
        raise RuntimeError("the add-on did not enable")
