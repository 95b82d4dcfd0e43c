"""Detect Bones: an armature's bone mapping found again from its bone names.

The one operator behind the Detect button of both Bone Mapping panels
(Example Set and Generate): the mapping is the armature's own
(``armature.midimotion_bone_map``), so detecting it in one panel shows in the
other. Reading a mapping fills only its empty roles (``blender/rig.py``);
this replaces every role, the user's edits included, which is why it is a
button and never automatic.
"""

import bpy
from bpy.props import StringProperty

from ..blender.core import report_errors
from .poll import poll_message


class MIDIMOTION_OT_detect_bones(bpy.types.Operator):
    """Find the chest, arm and hand bones of the armature from their names (Rigify, Mixamo, Auto-Rig Pro, CMU, MakeHuman...); replaces its whole bone mapping, your edits included"""

    bl_idname = "midimotion.detect_bones"
    bl_label = "Detect Bones"
    bl_options = {"REGISTER", "UNDO"}

    armature: StringProperty(name="Armature", options={"SKIP_SAVE"},
                             description="Name of the armature object; empty for the active object")

    @classmethod
    def poll(cls, context):
        if context.scene is None or not any(o.type == "ARMATURE" for o in context.scene.objects):
            return poll_message(cls, "The scene has no armature")
        return True

    def _target(self, context):
        obj = bpy.data.objects.get(self.armature) if self.armature else context.active_object
        if obj is None or obj.type != "ARMATURE":
            raise ValueError("no armature %s" % (("named %r" % self.armature) if self.armature else "is active"))
        return obj

    @report_errors
    def execute(self, context):
        from ..blender import rig

        obj = self._target(context)
        bone_map = rig.detect_and_store(obj)
        self.report({"INFO"}, "%s: bones found (%s convention)" % (obj.name, bone_map.convention or "unknown"))
        return {"FINISHED"}


CLASSES = (MIDIMOTION_OT_detect_bones,)
