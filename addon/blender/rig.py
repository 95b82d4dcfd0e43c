"""The armature side of generation: which bones are the arms, and their rest pose as arrays.

The bone mapping (chest, and each side's upper arm, forearm and hand) is
found by the native ``_core.io.detect_arm_joints`` over the armature's bone
names (Rigify, Mixamo, Auto-Rig Pro, CMU, MakeHuman...) and kept on the
Armature data (``armature.midimotion_bone_map``) where the panel corrects
it. The rest pose is read with ``foreach_get`` into numpy arrays and handed
to the native IK as it is; nothing is computed here.

Spaces: "armature space" is Blender's bone ``matrix_local`` space (the
armature object's local space, before ``matrix_world``); lengths are in
armature units. Matrices are 4 x 4, row-major numpy (``foreach_get`` yields
Blender matrices column by column, hence the transposes).
"""

import numpy as np

from .core import midimotion
from ..midimotion import MidiMotionError

# Bone roles in the order the native IK takes them.
ROLES = ("chest", "left_upper_arm", "left_forearm", "left_hand",
         "right_upper_arm", "right_forearm", "right_hand")
ARM_ROLES = {"left": ROLES[1:4], "right": ROLES[4:7]}


def bone_names(obj):
    return [b.name for b in obj.data.bones]


def detect(obj):
    """Runs the native detection over ``obj``'s bone names and returns the
    mapping dict (roles -> bone names, plus 'convention'). Raises
    MidiMotionError (kind invalid_data, listing the names) when the arms
    cannot be found."""
    return dict(midimotion._core.io.detect_arm_joints(bone_names(obj)))


def store_mapping(obj, mapping):
    bone_map = obj.data.midimotion_bone_map
    bone_map.convention = str(mapping.get("convention", ""))
    for role in ROLES:
        setattr(bone_map, role, mapping.get(role, "") or "")
    return bone_map


def detect_and_store(obj):
    return store_mapping(obj, detect(obj))


def mapping(obj, detect_missing=True):
    """The armature's bone mapping {role: bone name}: the stored one, with
    empty roles filled in by auto-detection when ``detect_missing`` (which
    also stores them). Raises MidiMotionError when a mapped bone does not
    exist or a role stays empty."""
    bone_map = obj.data.midimotion_bone_map
    result = {role: getattr(bone_map, role) for role in ROLES}
    if detect_missing and not all(result.values()):
        found = detect(obj)
        for role in ROLES:
            if not result[role]:
                result[role] = found.get(role, "") or ""
                setattr(bone_map, role, result[role])
        if not bone_map.convention:
            bone_map.convention = str(found.get("convention", ""))
    bones = obj.data.bones
    missing = [role for role in ROLES if not result[role]]
    unknown = ["%s=%r" % (role, result[role]) for role in ROLES if result[role] and result[role] not in bones]
    if missing or unknown:
        raise MidiMotionError(
            "armature %r: bone mapping incomplete (%s); set it in the MIDI Motion > Generate > Bones panel"
            % (obj.name, ", ".join(["%s not set" % m for m in missing] + ["no bone %s" % u for u in unknown])))
    # The IK solves the chain upper arm -> forearm -> hand: each must be the
    # next one's parent (twist bones in between are not supported).
    for upper, lower in ((1, 2), (2, 3), (4, 5), (5, 6)):
        child = bones[result[ROLES[lower]]]
        if child.parent is None or child.parent.name != result[ROLES[upper]]:
            raise MidiMotionError(
                "armature %r: the %s bone %r must be the child of the %s bone %r (it is a child of %r)"
                % (obj.name, ROLES[lower], child.name, ROLES[upper], result[ROLES[upper]],
                   child.parent.name if child.parent else None))
    return result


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
      ``names``: list of the 7 bone names.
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
    }
