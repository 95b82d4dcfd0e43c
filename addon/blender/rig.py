"""The armature side of takes and generation: which bones are the arms, and
their rest pose as arrays.

The bone mapping (chest, and each side's upper arm, forearm and hand) is the
armature's own (``armature.midimotion_bone_map``, see ``props/bone_map.py``):
the Action -> take path (``armature_io.take_from_action``) and Generate both
read it through :func:`resolve`. Roles left empty are found by the native
``_core.io.resolve_arm_joints`` over the bone names (Rigify, Mixamo, Auto-Rig
Pro, CMU, MakeHuman...) and stored, so detection runs once and the panel shows
what was used; a role the user set is never replaced, except by
:func:`detect_and_store` (the Detect Bones operator). A linked armature's
mapping is read as its library saved it and never written.

Files saved before the mapping lived on the armature kept the Example Set's
on the scene; :func:`migrate_scene_mappings` moves it once per file: on
load (a load_post handler) and, for the file open when the add-on is
enabled, on the first timer tick after. Reading a mapping never migrates.

The rest pose is read with ``foreach_get`` into numpy arrays and handed to
the native IK as it is; nothing is computed here. Spaces: "armature space"
is Blender's bone ``matrix_local`` space (the armature object's local space,
before ``matrix_world``); lengths are in armature units. Matrices are 4 x 4,
row-major numpy (``foreach_get`` yields Blender matrices column by column,
hence the transposes).
"""

import bpy
import numpy as np

from . import compat
from .core import midimotion
from ..midimotion import MidiMotionError
from ..midimotion.roles import ARM_ROLES, ROLES  # the add-on reads them as rig.ARM_ROLES, rig.ROLES


def bone_names(obj):
    return [b.name for b in obj.data.bones]


def bone_map(obj):
    """The armature object's mapping PropertyGroup (on its Armature data)."""
    return obj.data.midimotion_bone_map


def is_editable(obj):
    """Whether the mapping can be written: not when the armature data is
    linked from a library (an overridden one is local)."""
    return obj.data.library is None


def stored(obj):
    """{role: bone name} as stored, empty strings for roles not set."""
    bm = bone_map(obj)
    return {role: getattr(bm, role) for role in ROLES}


def _in_armature(obj, message):
    return MidiMotionError("armature %r: %s; set it in a MIDI Motion Bone Mapping panel" % (obj.name, message))


def detect(obj):
    """Runs the native detection over ``obj``'s bone names and returns the
    mapping dict (roles -> bone names, plus 'convention'). Raises
    MidiMotionError (kind invalid_data, listing the names) when the arms
    cannot be found."""
    return dict(midimotion._core.io.detect_arm_joints(bone_names(obj)))


def _require_editable(obj):
    if not is_editable(obj):
        raise MidiMotionError("armature %r is linked from %s: make a library override to edit its bone mapping"
                              % (obj.name, obj.data.library.filepath))


def store_mapping(obj, found):
    """Replaces every role (and the convention) of the armature's mapping by
    ``found``; the metres per unit stay."""
    _require_editable(obj)
    bm = bone_map(obj)
    bm.convention = str(found.get("convention", ""))
    for role in ROLES:
        setattr(bm, role, found.get(role, "") or "")
    return bm


def detect_and_store(obj):
    """Auto-detection replacing the whole mapping, the user's edits included."""
    _require_editable(obj)
    return store_mapping(obj, detect(obj))


def resolve(obj, store=True):
    """The armature's bone mapping {role: bone name}: the stored roles as they
    are, empty ones detected (native ``resolve_arm_joints``) and, with
    ``store`` (and an editable armature), written back. Raises MidiMotionError naming the armature
    when a stored bone does not exist, or when roles are empty and no naming
    convention finds them."""
    given = stored(obj)
    try:
        found = dict(midimotion._core.io.resolve_arm_joints(
            bone_names(obj), {role: bone for role, bone in given.items() if bone} or None))
    except MidiMotionError as exc:
        missing = [role for role in ROLES if not given[role]]
        what = "bone mapping incomplete (%s not set)" % ", ".join(missing) if missing else "bone mapping"
        raise _in_armature(obj, "%s: %s" % (what, exc)) from exc
    if store and is_editable(obj) and not all(given.values()):
        bm = bone_map(obj)
        for role in ROLES:
            if not given[role]:
                setattr(bm, role, found[role])
        if not bm.convention:
            bm.convention = str(found.get("convention", ""))
    return {role: found[role] for role in ROLES}


def _descends_from(bone, ancestor_name):
    parent = bone.parent
    while parent is not None:
        if parent.name == ancestor_name:
            return True
        parent = parent.parent
    return False


def mapping(obj, store=True):
    """:func:`resolve` for the arm IK, which also needs each chain upper arm
    -> forearm -> hand to descend one from the other (bones in between, such
    as Rigify's MCH helpers or twist bones, are allowed: the native IK
    places each bone through its real parent); raises MidiMotionError naming
    the bones otherwise."""
    result = resolve(obj, store=store)
    bones = obj.data.bones
    for upper, lower in ((1, 2), (2, 3), (4, 5), (5, 6)):
        child = bones[result[ROLES[lower]]]
        if not _descends_from(child, result[ROLES[upper]]):
            raise _in_armature(obj, "the %s bone %r must be below the %s bone %r in the hierarchy (its parent is %r)"
                               % (ROLES[lower], child.name, ROLES[upper], result[ROLES[upper]],
                                  child.parent.name if child.parent else None))
    return result


# Constraint types that do not move a bone's rotation or location.
_PASSIVE_CONSTRAINTS = {"COPY_SCALE", "LIMIT_SCALE", "MAINTAIN_VOLUME"}


def driving_constraints(obj, bone_name):
    """['TYPE from target'] of the enabled constraints with influence on the
    pose bone that override what keys on it do (why keys on a bone such as
    Rigify's ORG- or DEF- bones do not move it)."""
    out = []
    for c in obj.pose.bones[bone_name].constraints:
        if c.mute or c.influence <= 0.0 or c.type in _PASSIVE_CONSTRAINTS:
            continue
        target = getattr(c, "subtarget", "") or getattr(getattr(c, "target", None), "name", "")
        out.append("%s from %s" % (c.type, target) if target else c.type)
    return out


def fk_switches(obj, bone_map):
    """{side: {'bone', 'property', 'fk_value'}} for the arms whose rig has an
    IK/FK switch (native ``arm_fk_switch``: a generated Rigify rig keeps it
    on upper_arm_parent.L/.R as IK_FK) and whose pose bone holds that
    property."""
    names = bone_names(obj)
    out = {}
    for side, roles in ARM_ROLES.items():
        found = midimotion._core.io.arm_fk_switch(names, bone_map[roles[0]])
        if found is not None and found["property"] in obj.pose.bones[found["bone"]].keys():
            out[side] = dict(found)
    return out


# ---- files of older versions ----------------------------------------------------

# Where older versions kept the Example Set's mapping: the ID properties of
# ``scene.midimotion_examples.mapping`` (an ``armature`` object pointer, the
# ``convention``, one string per role and ``metres_per_unit``). Unregistered
# properties are kept as they are in the file, so they can be read raw
# (through the registered group: see compat.stored_group).
_OLD_GROUP, _OLD_MAPPING = "midimotion_examples", "mapping"


def _old_mapping_armature(scene, old, bones):
    obj = old.get("armature")
    if isinstance(obj, bpy.types.Object) and obj.type == "ARMATURE":
        return obj
    # No pointer (the mapping was made for the active object): the scene's
    # one armature that has every bone named.
    fits = [o for o in scene.objects
            if o.type == "ARMATURE" and bones and all(b in o.data.bones for b in bones)]
    return fits[0] if len(fits) == 1 else None


def migrate_scene_mapping(scene):
    """Moves the old per-scene mapping of ``scene`` onto its armature: the
    roles (and convention) when the armature's mapping has none, the metres
    per unit when the armature's are the default 1, the armature as the
    Example Set's; the old values are then dropped. When the armature
    already has a mapping of its own (made for Generate), that one is kept
    and so are the old values, unused. Returns the armature, or None when
    nothing was moved (no old mapping, no armature it fits, linked data)."""
    if scene.library is not None:  # a linked scene is read-only
        return None
    group = compat.stored_group(scene, _OLD_GROUP)
    old = group.get(_OLD_MAPPING) if group is not None else None
    if old is None:
        return None
    values = {role: str(old.get(role, "") or "") for role in ROLES}
    obj = _old_mapping_armature(scene, old, [b for b in values.values() if b])
    if obj is None:
        return None
    examples = scene.midimotion_examples
    if examples.armature is None:
        examples.armature = obj
    if not is_editable(obj):
        return None
    bm = bone_map(obj)
    moved = not any(getattr(bm, role) for role in ROLES)
    if moved:
        for role in ROLES:
            setattr(bm, role, values[role])
        bm.convention = str(old.get("convention", "") or "")
    metres = float(old.get("metres_per_unit", 1.0) or 1.0)
    if bm.metres_per_unit == 1.0 and metres != 1.0:
        bm.metres_per_unit = metres
    if moved or not any(values.values()):
        del group[_OLD_MAPPING]
    return obj


def migrate_scene_mappings():
    """:func:`migrate_scene_mapping` for every scene of the file."""
    for scene in bpy.data.scenes:
        migrate_scene_mapping(scene)


@bpy.app.handlers.persistent
def _migrate_on_load(_file):
    migrate_scene_mappings()


def migrate_after_enable():
    """The timer registered when the add-on is enabled: the file already
    open gets no load, and bpy.data may not be touched while registering,
    so its scenes are migrated on the first tick after; runs once."""
    migrate_scene_mappings()
    return None  # once


def register():
    bpy.app.handlers.load_post.append(_migrate_on_load)
    bpy.app.timers.register(migrate_after_enable, first_interval=0.0)


def unregister():
    if bpy.app.timers.is_registered(migrate_after_enable):
        bpy.app.timers.unregister(migrate_after_enable)
    if _migrate_on_load in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(_migrate_on_load)


def _matrices(collection, prop, count):
    flat = np.empty(16 * count, dtype=np.float32)
    collection.foreach_get(prop, flat)
    return flat.reshape(count, 4, 4).transpose(0, 2, 1).astype(np.float64)


def rest_pose(obj, bone_map):
    """Arrays describing the mapped bones for the native IK.

    Returns a dict:
      ``matrix_world`` (4, 4): the armature object's world matrix;
      ``rest`` (7, 4, 4): armature-space rest matrices (``Bone.matrix_local``)
        of the bones in ROLES order (chest, left upper arm, forearm, hand,
        right upper arm, forearm, hand);
      ``pose`` (7, 4, 4): their current armature-space pose matrices
        (``PoseBone.matrix``), so the chest and clavicles keep the user's pose;
      ``parent_rest`` / ``parent_pose`` (7, 4, 4): the same for each bone's
        parent (identity for a root bone);
      ``head`` / ``tail`` (7, 3), ``length`` (7,): rest heads, tails, lengths;
      ``rotation_modes``: list of 7 pose bone rotation modes;
      ``names``: list of the 7 bone names; ``parent_names``: their parents'
        names (None for a root bone).
    """
    data_bones = obj.data.bones
    pose_bones = obj.pose.bones
    n = len(data_bones)
    rest_all = _matrices(data_bones, "matrix_local", n)
    pose_all = _matrices(pose_bones, "matrix", n)
    heads = np.empty(3 * n, dtype=np.float32)
    tails = np.empty(3 * n, dtype=np.float32)
    lengths = np.empty(n, dtype=np.float32)
    data_bones.foreach_get("head_local", heads)
    data_bones.foreach_get("tail_local", tails)
    data_bones.foreach_get("length", lengths)
    index = {b.name: i for i, b in enumerate(data_bones)}
    names = [bone_map[role] for role in ROLES]
    idx = np.array([index[name] for name in names])
    parent_idx = np.array([index[data_bones[name].parent.name] if data_bones[name].parent else -1 for name in names])
    eye = np.eye(4)
    parent_rest = np.array([rest_all[p] if p >= 0 else eye for p in parent_idx])
    parent_pose = np.array([pose_all[p] if p >= 0 else eye for p in parent_idx])
    return {
        "matrix_world": np.array(obj.matrix_world, dtype=np.float64),
        "rest": rest_all[idx],
        "pose": pose_all[idx],
        "parent_rest": parent_rest,
        "parent_pose": parent_pose,
        "head": heads.reshape(n, 3)[idx].astype(np.float64),
        "tail": tails.reshape(n, 3)[idx].astype(np.float64),
        "length": lengths[idx].astype(np.float64),
        "rotation_modes": [pose_bones[name].rotation_mode for name in names],
        "names": names,
        "parent_names": [data_bones[name].parent.name if data_bones[name].parent else None for name in names],
    }
