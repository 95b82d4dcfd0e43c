"""One bone mapping per armature (``armature.midimotion_bone_map``): the
Action -> take path of the Example Set and Generate read and write the same
one, both panels draw it, each armature keeps its own, it is saved and
appended with the armature, files that kept the Example Set's mapping on the
scene are migrated, and auto-detection replaces a user's edits only when
Detect is pressed."""

import importlib
import math
import types

import bpy
import pytest

from test_generate_rig import _scene_with

from blender_version import ADDON, action_fcurves
ROLES = ("chest", "left_upper_arm", "left_forearm", "left_hand", "right_upper_arm", "right_forearm", "right_hand")

# The metarig's mapped bones renamed to names no convention knows, so that
# only a mapping the user set can find them.
RENAMED = {
    "spine.003": "Torso",
    "upper_arm.L": "Top.L", "forearm.L": "Mid.L", "hand.L": "End.L",
    "upper_arm.R": "Top.R", "forearm.R": "Mid.R", "hand.R": "End.R",
}
CUSTOM = dict(zip(ROLES, ("Torso", "Top.L", "Mid.L", "End.L", "Top.R", "Mid.R", "End.R")))
MIXAMO = {"chest": "mixamorig:Spine2", "left_upper_arm": "mixamorig:LeftArm", "left_hand": "mixamorig:LeftHand"}


def _rig():
    return importlib.import_module(ADDON + ".blender.rig")


def _examples():
    return importlib.import_module(ADDON + ".blender.examples")


def _stored(obj):
    bone_map = obj.data.midimotion_bone_map
    return {role: getattr(bone_map, role) for role in ROLES}


def _set(obj, mapping):
    for role, bone in mapping.items():
        setattr(obj.data.midimotion_bone_map, role, bone)


def _rename_arm_bones(rig):
    for old, new in RENAMED.items():
        rig.data.bones[old].name = new
    return rig


def _custom_rig(make_rigs):
    return _rename_arm_bones(make_rigs.build("metarig"))


def _key_arm_motion(rig, bone="Top.L", last_frame=20):
    """A small Action on the rig: one arm bone turned between two frames."""
    pb = rig.pose.bones[bone]
    pb.rotation_mode = "QUATERNION"
    for frame, angle in ((1, 0.0), (last_frame, 0.8)):
        pb.rotation_quaternion = (math.cos(angle / 2), math.sin(angle / 2), 0.0, 0.0)
        pb.keyframe_insert("rotation_quaternion", frame=frame)
    return rig.animation_data.action


def _old_style_scene_mapping(scene, armature, values, metres_per_unit=1.0):
    """What files saved before the mapping moved onto the armature hold: the
    Example Set's mapping as the ID properties of its old PropertyGroup
    (``scene.midimotion_examples.mapping``: an armature pointer, the detected
    convention, one string per role and the metres per unit)."""
    scene.midimotion_examples.fps = scene.midimotion_examples.fps  # the group's ID properties exist
    old = {"convention": "custom", "metres_per_unit": float(metres_per_unit)}
    if armature is not None:  # an unset pointer is no ID property at all
        old["armature"] = armature
    old.update(values)
    scene.midimotion_examples["mapping"] = old


def _reload(path):
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=str(path))


class _Recorder:
    """A stand-in for a panel's layout: records each prop / prop_search (the
    group's address and the property) and each operator (idname and the
    properties the panel set); every other call returns a sub-layout."""

    def __init__(self, calls):
        self.calls = calls

    def __getattr__(self, name):
        def call(*args, **kwargs):
            if name in ("prop", "prop_search"):
                self.calls.append(("prop", args[0].as_pointer(), args[1]))
            elif name == "operator":
                props = types.SimpleNamespace()
                self.calls.append(("operator", args[0], props))
                return props
            return _Recorder(self.calls)
        return call


def _drawn(panel_idname, context):
    calls = []
    getattr(bpy.types, panel_idname).draw(types.SimpleNamespace(layout=_Recorder(calls)), context)
    return calls


def test_a_mapping_set_for_takes_is_used_by_generate(make_rigs, repo_dir, model_json):
    scene, settings, (rig,) = _scene_with(make_rigs, repo_dir, model_json, ("metarig",))
    _rename_arm_bones(rig)
    _key_arm_motion(rig, last_frame=20)
    bpy.ops.midimotion.example_piece_add()
    # Nothing is detected on these names: the take path fails until mapped.
    with pytest.raises(RuntimeError, match="cannot tell"):
        bpy.ops.midimotion.example_take_add_action()

    # The Example Set's Bone Mapping panel: its armature chosen, the roles set
    # by hand, with another object active.
    scene.midimotion_examples.armature = rig
    bpy.context.view_layer.objects.active = bpy.data.objects[rig.name + "Body"]
    _set(rig, CUSTOM)
    assert bpy.ops.midimotion.example_take_add_action() == {"FINISHED"}
    take = scene.midimotion_examples.pieces[0].takes[0]
    assert take.frames == 20 and take.source.startswith("action:" + rig.name)

    # Generate on the same armature needs no mapping of its own.
    bpy.context.view_layer.objects.active = rig
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    action = rig.animation_data.action
    keyed = {fc.data_path.split('"')[1] for fc in action_fcurves(action) if fc.data_path.startswith("pose.bones")}
    assert keyed == {CUSTOM[r] for r in ROLES[1:]}
    assert _stored(rig) == CUSTOM


def test_both_panels_draw_the_armatures_one_mapping(make_rigs):
    rig = make_rigs.build("mixamo")
    bpy.context.view_layer.objects.active = rig
    pointer = rig.data.midimotion_bone_map.as_pointer()
    drawn = {}
    for panel in ("MIDIMOTION_PT_example_bones", "MIDIMOTION_PT_generate_bones"):
        calls = _drawn(panel, bpy.context)
        drawn[panel] = [c[2] for c in calls if c[0] == "prop" and c[1] == pointer]
        detect = [c[2] for c in calls if c[0] == "operator" and c[1] == "midimotion.detect_bones"]
        assert [d.armature for d in detect] == [rig.name], panel
    assert drawn["MIDIMOTION_PT_example_bones"][:len(ROLES)] == list(ROLES)
    assert drawn["MIDIMOTION_PT_generate_bones"] == list(ROLES)
    # Metres per unit scales takes read from an Action only: Generate leaves it out.
    assert drawn["MIDIMOTION_PT_example_bones"][len(ROLES):] == ["metres_per_unit"]


def test_each_armature_keeps_its_own_mapping(make_rigs):
    metarig = make_rigs.build("metarig")
    mixamo = make_rigs.build("mixamo")
    for obj in (metarig, mixamo):
        assert bpy.ops.midimotion.detect_bones(armature=obj.name) == {"FINISHED"}
    assert metarig.data.midimotion_bone_map.convention == "rigify"
    assert {r: _stored(mixamo)[r] for r in MIXAMO} == MIXAMO
    before = _stored(mixamo)
    metarig.data.midimotion_bone_map.chest = "spine.002"
    assert _stored(mixamo) == before
    assert _rig().mapping(metarig)["chest"] == "spine.002"
    assert _rig().mapping(mixamo) == before
    # Objects sharing one armature data block share its mapping (the bones
    # they name are the data's).
    twin = bpy.data.objects.new("Twin", metarig.data)
    assert _rig().mapping(twin) == _rig().mapping(metarig)


def test_the_mapping_is_saved_appended_linked_and_overridden_with_the_armature(make_rigs, tmp_path):
    rig = _custom_rig(make_rigs)
    _set(rig, CUSTOM)
    rig.data.midimotion_bone_map.metres_per_unit = 0.01
    path = tmp_path / "rig.blend"
    _reload(path)
    rig = bpy.data.objects["MetarigDancer"]
    assert _stored(rig) == CUSTOM
    assert rig.data.midimotion_bone_map.metres_per_unit == pytest.approx(0.01)

    for link in (False, True):
        bpy.ops.wm.read_homefile(use_empty=True)
        with bpy.data.libraries.load(str(path), link=link) as (data_from, data_to):
            data_to.objects = ["MetarigDancer"]
        obj = data_to.objects[0]
        bpy.context.scene.collection.objects.link(obj)
        assert (obj.data.library is not None) == link
        assert _stored(obj) == CUSTOM
        assert _rig().mapping(obj) == CUSTOM
    # A linked armature's mapping is the library's: Detect refuses, nothing changes.
    with pytest.raises(RuntimeError, match="linked"):
        bpy.ops.midimotion.detect_bones(armature=obj.name)
    assert _stored(obj) == CUSTOM
    # With a library override of the armature data it is the file's own.
    obj = obj.override_create(remap_local_usages=True)
    obj.data.override_create(remap_local_usages=True)
    assert obj.data.library is None and obj.data.override_library is not None
    obj.data.midimotion_bone_map.chest = "spine.002"
    _reload(tmp_path / "override.blend")
    obj = next(o for o in bpy.data.objects if o.library is None)
    assert obj.data.override_library is not None
    assert _stored(obj) == dict(CUSTOM, chest="spine.002")


def test_an_old_files_scene_mapping_is_moved_onto_the_armature_on_load(make_rigs, tmp_path):
    scene = bpy.context.scene
    rig = _custom_rig(make_rigs)
    _old_style_scene_mapping(scene, rig, CUSTOM, metres_per_unit=0.0254)
    # A second scene whose old mapping names an armature already mapped for
    # Generate: the armature's own mapping is kept.
    other = bpy.data.scenes.new("Other")
    mixamo = make_rigs.build("mixamo")
    _rig().detect_and_store(mixamo)
    detected = _stored(mixamo)
    _old_style_scene_mapping(other, mixamo, dict(MIXAMO, left_hand="mixamorig:LeftForeArm"))
    _reload(tmp_path / "old.blend")

    scene = bpy.data.scenes["Scene"]
    rig = bpy.data.objects["MetarigDancer"]
    assert _stored(rig) == CUSTOM
    assert rig.data.midimotion_bone_map.metres_per_unit == pytest.approx(0.0254)
    assert scene.midimotion_examples.armature == rig
    assert "mapping" not in scene.midimotion_examples
    assert _stored(bpy.data.objects["MixamoDancer"]) == detected
    assert bpy.data.scenes["Other"].midimotion_examples.armature == bpy.data.objects["MixamoDancer"]


def test_an_old_scene_mapping_is_moved_when_the_addon_is_enabled(make_rigs):
    """Old data reaching a session without a load (the add-on enabled after
    opening the file): moved by the timer enabling registers (background
    mode runs no timers, so the test calls it), never by reading a mapping."""
    scene = bpy.context.scene
    rig = _custom_rig(make_rigs)
    _key_arm_motion(rig, last_frame=12)
    _old_style_scene_mapping(scene, None, CUSTOM)
    _examples().add_piece(scene, "Piece", "", 0)
    assert _stored(rig) == dict.fromkeys(ROLES, "")
    bpy.ops.preferences.addon_disable(module=ADDON)
    bpy.ops.preferences.addon_enable(module=ADDON)
    assert bpy.app.timers.is_registered(_rig().migrate_after_enable)
    _rig().migrate_after_enable()
    # No armature pointer in the old mapping: the scene's one armature with
    # all the mapped bones is the one it was made for.
    bpy.context.view_layer.objects.active = rig
    assert bpy.ops.midimotion.example_take_add_action() == {"FINISHED"}
    assert _stored(rig) == CUSTOM
    assert scene.midimotion_examples.pieces[0].takes[0].frames == 12


def test_detection_keeps_edits_until_detect_is_pressed(make_rigs):
    rig = make_rigs.build("mixamo")
    bpy.context.view_layer.objects.active = rig
    rig_mod = _rig()
    assert rig_mod.mapping(rig)["chest"] == "mixamorig:Spine2"  # first read: detected and stored
    bone_map = rig.data.midimotion_bone_map
    assert bone_map.convention == "mixamo" and bone_map.left_hand == "mixamorig:LeftHand"
    bone_map.chest = "mixamorig:Spine1"  # the user's choice
    bone_map.left_hand = ""  # an empty role is detected again, alone
    # The take path reads it (and fills the empty role)...
    _key_arm_motion(rig, bone="mixamorig:LeftArm", last_frame=10)
    armature_io = importlib.import_module(ADDON + ".blender.armature_io")
    assert armature_io.take_from_action(bpy.context.scene, rig).frames == 10
    assert (bone_map.chest, bone_map.left_hand) == ("mixamorig:Spine1", "mixamorig:LeftHand")
    # ... and so does Generate's, keeping the edit.
    assert rig_mod.mapping(rig)["chest"] == "mixamorig:Spine1"
    assert bone_map.chest == "mixamorig:Spine1" and bone_map.convention == "mixamo"

    bpy.ops.ed.undo_push(message="before detect")
    assert bpy.ops.midimotion.detect_bones("EXEC_DEFAULT", True) == {"FINISHED"}
    assert rig.data.midimotion_bone_map.chest == "mixamorig:Spine2"
    assert bpy.ops.ed.undo() == {"FINISHED"}
    # Undo reloads the data: look it up again.
    assert bpy.data.objects["MixamoDancer"].data.midimotion_bone_map.chest == "mixamorig:Spine1"


def test_the_load_handler_comes_and_goes_with_the_addon():
    def ours():
        return [h for h in bpy.app.handlers.load_post if h.__module__ == ADDON + ".blender.rig"]

    assert len(ours()) == 1
    bpy.ops.preferences.addon_disable(module=ADDON)
    assert ours() == []
    bpy.ops.preferences.addon_enable(module=ADDON)
    assert len(ours()) == 1
