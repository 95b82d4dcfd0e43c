"""Where the Blender versions MIDI Motion supports (3.4 to 5.0) differ, in one place.

The rest of the add-on calls these and checks no version itself. Each
difference names the versions and the test of blender_tests/ that guards it
(the suite runs on Debian's 3.4 and on 4.5 LTS and 5.0, see tools/test.sh).

* Layered ("slotted") Actions, 4.4+: an Action's F-curves and groups live in
  the *channelbag* of a *slot* (one per animated data-block) on a keyframe
  strip of a layer; 5.0 removed ``Action.fcurves`` (4.4/4.5 still proxy it
  to the first slot). An Action assigned without its slot animates nothing,
  so the slot goes wherever the Action goes (``AnimData.action_slot``,
  ``NlaStrip.action_slot``). Before 4.4 the Action owns its F-curves and
  groups and ``id_root`` says what it animates.
  Guards: test_generate_keyframes.py (test_actions_animate_the_rig_when_assigned_pushed_to_the_nla_or_stashed:
  the evaluated pose follows each), test_generate_rig.py, test_train_models.py, and
  test_old_files.py (a file made in 3.4 moves the same in 4.5 / 5.0 and Generate works on it).
* F-curve groups, 4.4+: ``channelbag.fcurves.new`` takes no ``action_group``
  (``group_name`` only from 4.5), so the group is set on the new curve.
  Guard: test_generate_keyframes.py::test_slotted_action_path_matches_the_running_blender.
* Sequencer strips, 4.4+: ``SequenceEditor.strips`` (``sequences`` before;
  5.0 removed it). Guard: test_midi_import.py::test_sound_strip_when_fluidsynth_is_there.
* ID properties of registered properties, 5.0: ``id["prop"]`` and
  ``id.get("prop")`` no longer reach what ``bpy.props`` stores on an ID
  (5.0 keeps it apart from custom properties). Through the registered
  property itself the stored group, with keys no longer registered (older
  versions' data), reads the same on every version.
  Guard: test_bone_map.py::test_an_old_files_scene_mapping_is_moved_onto_the_armature_on_load.
* Blend-relative paths, 4.5+: a path property takes a "//" path only with
  the option PATH_SUPPORTS_BLEND_RELATIVE (else a warning on every
  assignment); the option does not exist before.
  Guard: test_midi_import.py::test_sound_strip_when_fluidsynth_is_there (warnings are errors there).
* The progress bar, 4.0+: ``UILayout.progress``; before, a disabled slider.
  Guard: test_compat.py::test_train_progress_is_a_bar_from_4_0_and_a_disabled_slider_before.
* Material node trees, 5.0: a new material has its node tree already and
  ``Material.use_nodes`` is deprecated (it warns, and goes in 6.0); before,
  the tree is made by setting ``use_nodes``.
  Guard: test_compat.py::test_the_pose_maps_material_is_made_without_deprecated_calls.
* The compiled core: built for one CPython ABI (the one Blender embeds; 3.4
  to 5.0 all embed 3.11, 5.1+ embeds 3.13). A Blender whose Python has no
  build gets a message saying so instead of an ImportError.
  Guard: test_addon.py::test_a_blender_without_a_build_for_its_python_is_told_so.

Nothing here imports the compiled core.
"""

import importlib.machinery
import os
import sys

import bpy

_ACTION_PROPS = bpy.types.Action.bl_rna.properties
SLOTTED_ACTIONS = "slots" in _ACTION_PROPS and "layers" in _ACTION_PROPS


# ---- Actions ---------------------------------------------------------------

def is_slotted(action):
    """True when ``action`` keeps its F-curves in per-slot channelbags (4.4+)."""
    return hasattr(action, "slots") and hasattr(action, "layers")


def action_channelbag(action, slot_name="", id_type="OBJECT"):
    """The F-curve container of ``action`` for one animated data-block of
    ``id_type``: ``(slot, channelbag)`` on 4.4+ (the Action's first slot,
    layer and keyframe strip, made when missing), ``(None, action)`` before
    (then ``action.id_root`` is set to ``id_type``)."""
    if not is_slotted(action):
        action.id_root = id_type
        return None, action
    slot = action.slots[0] if len(action.slots) else action.slots.new(id_type, slot_name or action.name)
    layer = action.layers[0] if len(action.layers) else action.layers.new("Layer")
    strip = layer.strips[0] if len(layer.strips) else layer.strips.new(type="KEYFRAME")
    return slot, strip.channelbag(slot, ensure=True)


def new_fcurve(bag, data_path, index, group=None):
    """A new F-curve in ``bag`` (an Action before 4.4, a channelbag on 4.4+),
    in the ActionGroup ``group`` of that bag when given."""
    if isinstance(bag, bpy.types.Action):
        return bag.fcurves.new(data_path, index=index, action_group=group.name if group else "")
    fcurve = bag.fcurves.new(data_path, index=index)
    if group is not None:
        fcurve.group = group
    return fcurve


def set_action_slot(holder, slot):
    """Assigns ``slot`` where its Action is assigned (an AnimData or an
    NlaStrip) on 4.4+; nothing before, where ``slot`` is None."""
    if slot is not None and hasattr(holder, "action_slot"):
        holder.action_slot = slot


def action_slot(holder):
    """The slot an AnimData or NlaStrip animates its Action with (None before 4.4)."""
    return getattr(holder, "action_slot", None)


def all_fcurves(action):
    """Every F-curve of ``action``: its own before 4.4, those of every slot's
    channelbag on every keyframe strip on 4.4+. Guard:
    test_pose_map.py (a map built from Actions keyed on the running Blender)."""
    if not is_slotted(action):
        return list(action.fcurves)
    curves = []
    for layer in action.layers:
        for strip in layer.strips:
            for slot in action.slots:
                bag = strip.channelbag(slot)
                if bag is not None:
                    curves.extend(bag.fcurves)
    return curves


def object_slot(action):
    """The first slot of ``action`` that animates an Object on 4.4+ (None
    when it has none, and always before 4.4). Guard:
    test_midi_record.py::test_fake_take_becomes_a_song_and_a_piece_with_the_action_as_its_take."""
    for slot in getattr(action, "slots", ()):
        if getattr(slot, "target_id_type", "OBJECT") == "OBJECT":
            return slot
    return None


# ---- The sequencer -----------------------------------------------------------

def sequencer_strips(editor):
    """The top-level strip collection of a SequenceEditor."""
    strips = getattr(editor, "strips", None)  # 4.4+
    return strips if strips is not None else editor.sequences


# ---- Stored properties -------------------------------------------------------

def stored_group(id_data, prop_name):
    """The ID properties that the registered PointerProperty ``prop_name`` of
    ``id_data`` stores, keys that are no longer registered included, or None
    when that property is not registered."""
    return getattr(id_data, prop_name, None)


# ---- Interface ---------------------------------------------------------------

# ``options`` of a StringProperty(subtype="FILE_PATH") that may hold a
# blend-relative "//" path (the defaults, plus the 4.5+ option for it).
BLEND_RELATIVE_PATH_OPTIONS = ({"ANIMATABLE", "PATH_SUPPORTS_BLEND_RELATIVE"} if bpy.app.version >= (4, 5, 0)
                               else {"ANIMATABLE"})


def progress_bar(layout, owner, prop, factor, text):
    """A progress bar at ``factor`` (0..1); before 4.0 the slider of
    ``owner.prop``, disabled."""
    if hasattr(layout, "progress"):
        layout.progress(factor=factor, type="BAR", text=text)
        return
    row = layout.row()
    row.enabled = False
    row.prop(owner, prop, text=text, slider=True)


# ---- The compiled core ---------------------------------------------------------

# ---- Materials ----------------------------------------------------------------

def material_node_tree(material):
    """The node tree of ``material``, made where this Blender needs asking."""
    if material.node_tree is None:
        material.use_nodes = True
    return material.node_tree


def core_builds(package_dir):
    """The compiled core's file names in the bundled ``midimotion`` package."""
    try:
        names = os.listdir(package_dir)
    except OSError:
        return []
    return sorted(n for n in names if n.startswith("_core.") and n.endswith(".so"))


def missing_core_message(package_dir):
    """None when the bundled package has a compiled core this Python can
    load (by its file name's ABI tag); otherwise what to tell the user."""
    builds = core_builds(package_dir)
    suffixes = [s for s in importlib.machinery.EXTENSION_SUFFIXES if s != ".so"]
    if any(name == "_core" + s for name in builds for s in suffixes):
        return None
    # _core.cpython-311-x86_64-linux-gnu.so: CPython 3.11 on x86_64-linux-gnu
    made_for = []
    for name in builds:
        parts = name.split(".")[1].split("-")
        if len(parts) >= 2 and parts[0].startswith("cpython") and parts[1].isdigit() and len(parts[1]) >= 2:
            made_for.append("Python %s.%s (%s)" % (parts[1][0], parts[1][1:], "-".join(parts[2:]) or "any"))
        else:
            made_for.append(name)
    return ("MIDI Motion cannot load in Blender %s: its compiled core is built for %s, but this Blender "
            "embeds Python %d.%d (%s). This build supports the Blenders that embed Python 3.11 (3.4 to 5.0); "
            "install the MIDI Motion build for your Blender, or build it from source for Python %d.%d."
            % (bpy.app.version_string, " and ".join(made_for) or "no Python at all (it is missing)",
               sys.version_info[0], sys.version_info[1], sys.implementation.cache_tag,
               sys.version_info[0], sys.version_info[1]))
