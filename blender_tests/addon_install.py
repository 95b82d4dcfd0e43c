"""Installs the built add-on as a user would, and enables it: on Blender 4.2+
the extension zip with the extension system's Install from Disk operator
(into the profile's local repository), on 3.4 the legacy add-on zip with
Preferences > Add-ons > Install. Used by conftest.py for the headless suite
and by the drivers that a test runs in a second, windowed Blender."""

import contextlib
import importlib
import io
import os

import bpy

from blender_version import ADDON, EXTENSION_REPO, HAS_EXTENSIONS  # noqa: F401 (ADDON: for importers)


def _newest_zip(build, suffix):
    zips = sorted(f for f in os.listdir(build) if f.startswith("midi_motion-") and f.endswith(suffix))
    if not zips:
        raise RuntimeError("no midi_motion-*%s in %s: build the 'addon' target first" % (suffix, build))
    return os.path.join(build, zips[-1])


def addon_zip(build):
    """The newest ``midi_motion-<version>-addon.zip`` (legacy add-on) in the build folder."""
    return _newest_zip(build, "-addon.zip")


def extension_zip(build):
    """The newest ``midi_motion-<version>-extension.zip`` (4.2+ extension) in the build folder."""
    return _newest_zip(build, "-extension.zip")


def package_zip(build):
    """The zip a user of the running Blender installs."""
    return extension_zip(build) if HAS_EXTENSIONS else addon_zip(build)


def install_and_enable(zip_path):
    """Installs ``zip_path`` (an extension zip on 4.2+, else a legacy add-on
    zip) and enables it as ``ADDON``."""
    if zip_path.endswith("-extension.zip"):
        if not HAS_EXTENSIONS:
            raise RuntimeError("Blender %s has no extensions; install the -addon.zip" % bpy.app.version_string)
        result = bpy.ops.extensions.package_install_files(filepath=os.path.abspath(zip_path),
                                                          repo=EXTENSION_REPO, enable_on_install=True)
    else:
        result = bpy.ops.preferences.addon_install(filepath=os.path.abspath(zip_path), overwrite=True)
        if "FINISHED" in result:
            result = bpy.ops.preferences.addon_enable(module=ADDON)
    if "FINISHED" not in result:
        raise RuntimeError("installing or enabling %s failed: %s" % (os.path.basename(zip_path), result))
    if ADDON not in bpy.context.preferences.addons:
        raise RuntimeError("the add-on did not enable as %s" % ADDON)


def validate_extension(zip_path):
    """Runs ``blender --command extension validate ZIP`` of the running
    Blender (4.2+) in-process: the same handler of its bundled extension
    system (bl_pkg), which also checks the tags against Blender's own list;
    Blender as a module has no ``--command``. Returns (exit status, output)."""
    if not HAS_EXTENSIONS:
        raise RuntimeError("Blender %s has no extension validator" % bpy.app.version_string)
    cli = importlib.import_module("bl_pkg.bl_extension_cli")
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        status = cli.cli_extension_handler(["validate", zip_path])
    return status, out.getvalue()
