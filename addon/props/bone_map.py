"""The bone mapping of an armature: ``armature.midimotion_bone_map``.

Which bones of an armature are the chest and each side's upper arm, forearm
and hand (the roles the native ``detect_arm_joints`` names). One mapping
serves both paths that need an armature's arms: its Action read as a take
(Example Set) and generation onto it (Generate); both panels draw it with
``ui/bone_map.py``, and ``blender/rig.py`` reads, detects and stores it.

It lives on the Armature data block rather than the Object or the Scene:
bone names belong to the data, so objects sharing one armature share its
mapping, and the mapping travels with the armature when it is appended or
linked into another file. A linked armature's mapping is the library's (read
as it was saved there); every field is library-overridable, so an armature
with a library override can have its own.

Files saved before this kept the Example Set's mapping on the scene
(``scene.midimotion_examples.mapping``); ``blender/rig.py`` moves it here.
"""

import bpy
from bpy.props import FloatProperty, PointerProperty, StringProperty

from ..midimotion.roles import ROLES
from . import properties_on

ORDER = 10

# Label and description per role; the fields and the panel follow ROLES's order.
_ROLE_TEXT = {
    "chest": ("Chest", "The body-frame bone (chest, thorax or spine top): positions are relative to it"),
    "left_upper_arm": ("Left Upper Arm", "Bone whose head is at the left shoulder"),
    "left_forearm": ("Left Forearm", "Bone whose head is at the left elbow"),
    "left_hand": ("Left Hand", "Bone whose head is at the left wrist"),
    "right_upper_arm": ("Right Upper Arm", "Bone whose head is at the right shoulder"),
    "right_forearm": ("Right Forearm", "Bone whose head is at the right elbow"),
    "right_hand": ("Right Hand", "Bone whose head is at the right wrist"),
}
# (key, label, description) per role, in ROLES's order.
BONE_ROLES = tuple((role,) + _ROLE_TEXT[role] for role in ROLES)

_OVERRIDABLE = {"LIBRARY_OVERRIDABLE"}


def _fields():
    fields = {"convention": StringProperty(
        name="Convention", override=_OVERRIDABLE,
        description="Naming convention found by auto-detection")}
    for key, label, description in BONE_ROLES:
        fields[key] = StringProperty(name=label, description=description, override=_OVERRIDABLE)
    fields["metres_per_unit"] = FloatProperty(
        name="Metres per Unit", default=1.0, min=1e-6, soft_max=100.0, precision=4, override=_OVERRIDABLE,
        description="Length in metres of one unit of the armature's world space, for takes read from its "
                    "Action (1 for armatures imported by MIDI Motion; e.g. 0.0254 for a clip in inches "
                    "imported at scale 1)")
    return fields


class MIDIMOTION_PG_bone_map(bpy.types.PropertyGroup):
    """Which bones of the armature are the chest and the arms: filled by
    auto-detection the first time it is read, corrected by the user, and
    detected again only by the Detect Bones operator."""

    __annotations__ = _fields()


CLASSES = (MIDIMOTION_PG_bone_map,)


register, unregister = properties_on(
    bpy.types.Armature, midimotion_bone_map=PointerProperty(type=MIDIMOTION_PG_bone_map, override=_OVERRIDABLE))
