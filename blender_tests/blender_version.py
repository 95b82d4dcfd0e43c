"""Which Blender the suite runs in, and the few facts the tests need about it.

The suite runs unchanged in Debian's Blender 3.4 (``blender -b ... --python
run.py``) and in Blender as a Python module (``python -m pytest`` in a
virtual environment with PyPI's ``bpy``, as tools/test.sh runs 4.5 LTS and
5.0). Kept apart from the add-on on purpose: these readers are the tests'
own view of Blender's data, not the add-on's compatibility module
(``addon/blender/compat.py``) that they check.
"""

import bpy

VERSION = tuple(bpy.app.version)
VERSION_STRING = bpy.app.version_string
# Blender as a module has no executable of its own (and no window).
IS_MODULE = not bpy.app.binary_path
# Every test id carries this, e.g. ``test_x[blender-4.5.18]``.
TEST_ID = "blender-%d.%d.%d" % VERSION

# Blender 4.2+ installs extensions into a repository; "user_default" is the
# local one of a factory profile, and its packages are ``bl_ext.<repo>.<id>``.
HAS_EXTENSIONS = VERSION >= (4, 2, 0)
EXTENSION_REPO = "user_default"
ADDON = ("bl_ext.%s.midi_motion" % EXTENSION_REPO) if HAS_EXTENSIONS else "midi_motion"


def action_fcurves(action):
    """Every F-curve of an Action: on 4.4+ (layered Actions, where 5.0 has no
    ``Action.fcurves``) those of all channelbags of all strips of all layers,
    on 3.4 ``Action.fcurves``."""
    if hasattr(action, "layers"):
        return [fc for layer in action.layers for strip in layer.strips
                for bag in strip.channelbags for fc in bag.fcurves]
    return list(action.fcurves)


def sequencer_strips(scene):
    """The top-level strips of the scene's sequencer (``strips`` on 4.4+,
    ``sequences`` before), or [] when it has no sequence editor."""
    editor = scene.sequence_editor
    if editor is None:
        return []
    return list(editor.strips if hasattr(editor, "strips") else editor.sequences)
