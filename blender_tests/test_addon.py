"""The add-on installs as a user of this Blender installs it, registers, and
unregisters cleanly: nothing of it stays behind when disabled, and nothing
stale (a class, handler or menu entry of the old modules) when re-enabled."""

import os
import sys

import addon_utils
import bpy
import pytest

from addon_install import extension_zip, validate_extension
from blender_version import ADDON, HAS_EXTENSIONS


def _registered_classes():
    """The add-on's classes registered now (all are named MIDIMOTION_*)."""
    return [getattr(bpy.types, name) for name in dir(bpy.types) if name.startswith("MIDIMOTION_")]


def _id_properties():
    """The add-on's properties on Blender's data types."""
    return sorted("%s.%s" % (t.__name__, p) for t in (bpy.types.Scene, bpy.types.Object, bpy.types.WindowManager)
                  for p in t.bl_rna.properties.keys() if p.startswith("midimotion"))


def _handlers():
    return [h for h in bpy.app.handlers.load_post if getattr(h, "__module__", "").startswith(ADDON + ".")]


def _import_menu_entries():
    menu = bpy.types.TOPBAR_MT_file_import
    funcs = menu._dyn_ui_initialize() if hasattr(menu, "_dyn_ui_initialize") else []
    return [f for f in funcs if getattr(f, "__module__", "").startswith(ADDON + ".")]


def test_addon_enabled_and_core_loads(mm):
    assert ADDON in bpy.context.preferences.addons
    assert mm.__version__ == "0.1.0"
    assert hasattr(bpy.types, "MIDIMOTION_PT_main")


def test_disable_leaves_nothing_and_enable_leaves_nothing_stale():
    enabled = (_registered_classes(), _id_properties(), len(_handlers()), len(_import_menu_entries()))
    assert enabled[0] and enabled[1] and enabled[2] and enabled[3] == 2

    assert bpy.ops.preferences.addon_disable(module=ADDON) == {"FINISHED"}
    assert _registered_classes() == []
    assert _id_properties() == []
    assert _handlers() == [] and _import_menu_entries() == []
    assert not addon_utils.check(ADDON)[1]

    assert bpy.ops.preferences.addon_enable(module=ADDON) == {"FINISHED"}
    assert addon_utils.check(ADDON)[1]
    classes = _registered_classes()
    assert sorted(c.__name__ for c in classes) == sorted(c.__name__ for c in enabled[0])
    for cls in classes:
        # Registered from the add-on's modules as they are now, not from an old copy.
        module = sys.modules[cls.__module__]
        assert cls in getattr(module, "CLASSES", ()), "%s is not one of %s.CLASSES" % (cls.__name__, module.__name__)
    assert _id_properties() == enabled[1]
    assert len(_handlers()) == enabled[2] and len(_import_menu_entries()) == 2
    # And the add-on still works after the round trip.
    bpy.ops.wm.read_homefile(use_empty=True)
    assert len(bpy.context.scene.midimotion_songs) == 0


def test_native_errors_are_python_exceptions(mm):
    import numpy as np

    with pytest.raises(mm.MidiMotionError) as info:
        mm._core.Take(fps=0.0, left=np.zeros((2, 3)), right=np.zeros((2, 3)))
    assert info.value.kind == "invalid_data"
    assert info.value.field == "fps"


@pytest.mark.skipif(not HAS_EXTENSIONS, reason="Blender before 4.2 has no extensions (the legacy zip is tested)")
def test_extension_zip_passes_blenders_validator(build_dir):
    status, output = validate_extension(extension_zip(build_dir))
    assert status == 0, output


@pytest.mark.skipif(not HAS_EXTENSIONS, reason="Blender before 4.2 has no extensions (the legacy zip is tested)")
def test_installed_as_an_extension_in_the_profiles_repository():
    repo = next(r for r in bpy.context.preferences.extensions.repos if r.module == ADDON.split(".")[1])
    installed = os.path.join(repo.directory, "midi_motion")
    assert os.path.isfile(os.path.join(installed, "blender_manifest.toml"))
    assert sys.modules[ADDON].__file__ == os.path.join(installed, "__init__.py")


def test_a_blender_without_a_build_for_its_python_is_told_so(build_dir, tmp_path):
    """The add-on as built, but with its compiled core built for another
    Python (as a Blender that embeds 3.13 would find it): enabling says so,
    and registers nothing, instead of an ImportError traceback."""
    import shutil

    name = "midi_motion_other_python"
    copy = tmp_path / name
    shutil.copytree(os.path.join(build_dir, "addon", "midi_motion"), str(copy),
                    ignore=shutil.ignore_patterns("_core.*.so"))
    (copy / "midimotion" / "_core.cpython-399-x86_64-linux-gnu.so").write_bytes(b"")
    before = sorted(c.__name__ for c in _registered_classes())
    sys.path.insert(0, str(tmp_path))
    try:
        with pytest.raises(RuntimeError) as info:
            bpy.ops.preferences.addon_enable(module=name)
    finally:
        sys.path.remove(str(tmp_path))
        for key in [k for k in sys.modules if k == name or k.startswith(name + ".")]:
            del sys.modules[key]
    message = str(info.value)
    assert "compiled core is built for Python 3.99 (x86_64-linux-gnu)" in message
    assert "embeds Python %d.%d" % sys.version_info[:2] in message
    assert "ImportError" not in message and "ModuleNotFoundError" not in message
    assert name not in bpy.context.preferences.addons
    assert sorted(c.__name__ for c in _registered_classes()) == before


@pytest.mark.skipif(not HAS_EXTENSIONS, reason="Blender before 4.2 has no extensions (the legacy zip is tested)")
def test_manifest_names_the_cores_platform_and_this_blender(build_dir):
    import tomllib

    staged = os.path.join(build_dir, "addon", "midi_motion")
    with open(os.path.join(staged, "blender_manifest.toml"), "rb") as f:
        manifest = tomllib.load(f)
    cores = [n for n in os.listdir(os.path.join(staged, "midimotion")) if n.startswith("_core.")]
    # One build, for this Blender's Python, and for the manifest's one platform.
    assert cores == ["_core.%s-x86_64-linux-gnu.so" % sys.implementation.cache_tag]
    assert manifest["platforms"] == ["linux-x64"]
    version = lambda s: tuple(int(x) for x in s.split("."))  # noqa: E731
    assert version(manifest["blender_version_min"]) <= bpy.app.version < version(manifest["blender_version_max"])
