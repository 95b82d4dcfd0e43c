"""MIDI Motion for Blender: import MIDI and motion capture, build example sets,
train on them, and generate arm dancing onto your own rig.

This package is a thin layer over the ``midimotion`` Python package (bundled
as the ``midimotion`` subpackage, with its compiled core): operators in
``ops/``, panels in ``ui/``, scene data in ``props/`` and the Blender-side
helpers (arrays to and from Blender data, bulk keyframing, rig mapping) in
``blender/``. It parses no file and does no maths of its own.

Registration discovers every module of those folders. A module lists its
Blender classes in ``CLASSES`` (registered in that order) and may define
``register()`` / ``unregister()`` for anything else; ``ORDER`` (default 50)
sorts modules within their folder. Folders register in the order props,
blender, ops, ui, and unregister in reverse.
"""

bl_info = {
    "name": "MIDI Motion",
    "author": "MIDI Motion developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "File > Import > MIDI / Acclaim ASF/AMC / BVH (MIDI Motion); 3D View > Sidebar > MIDI Motion",
    "description": "Learn arm motion to music by example and dance to new MIDI",
    "category": "Animation",
}

import importlib
import os
import pkgutil

_FOLDERS = ("props", "blender", "ops", "ui")
_loaded = []


def _modules():
    found = []
    for folder in _FOLDERS:
        package = importlib.import_module("." + folder, __name__)
        mods = []
        for info in pkgutil.iter_modules(package.__path__):
            mods.append(importlib.import_module("%s.%s.%s" % (__name__, folder, info.name)))
        mods.sort(key=lambda m: (getattr(m, "ORDER", 50), m.__name__))
        found.extend(mods)
    return found


def register():
    import bpy

    _loaded.clear()
    from .blender import compat

    # A Blender whose Python the bundled core was not built for: say so, in
    # place of the ImportError the first import of the core would raise.
    problem = compat.missing_core_message(os.path.join(os.path.dirname(__file__), "midimotion"))
    if problem:
        raise RuntimeError(problem)
    try:
        for module in _modules():
            for cls in getattr(module, "CLASSES", ()):
                bpy.utils.register_class(cls)
            if hasattr(module, "register"):
                module.register()
            _loaded.append(module)
    except Exception:
        unregister()
        raise


def unregister():
    import bpy

    for module in reversed(_loaded):
        if hasattr(module, "unregister"):
            module.unregister()
        for cls in reversed(getattr(module, "CLASSES", ())):
            if getattr(cls, "is_registered", False):
                bpy.utils.unregister_class(cls)
    _loaded.clear()
