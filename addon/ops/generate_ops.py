"""Operators of the Generate step: dance a song's track(s) onto armatures.

Thin: ``poll`` says why not, ``execute`` calls ``blender.generate.generate``
(which calls the native core and writes the keys in bulk) and reports.
"""

import bpy

from ..blender.core import report_errors
from .poll import poll_message


def _target_armatures(context):
    settings = context.scene.midimotion_generate
    pairs = [p for p in settings.performers if p.use and p.armature is not None]
    if pairs:
        return [p.armature for p in pairs]
    obj = context.active_object
    return [obj] if obj is not None and obj.type == "ARMATURE" else []


class MIDIMOTION_OT_generate(bpy.types.Operator):
    """Generate arm dancing for the chosen song track onto the selected armature (or each
    performer's armature), as new Actions; nothing of yours is overwritten"""

    bl_idname = "midimotion.generate"
    bl_label = "Generate Dance"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        scene = context.scene
        if scene is None or not hasattr(scene, "midimotion_generate"):
            return False
        if context.mode not in ("OBJECT", "POSE"):
            return poll_message(cls, "Switch to Object or Pose mode")
        settings = scene.midimotion_generate
        if not _target_armatures(context):
            return poll_message(cls, "Select an armature, or add performers (track + armature)")
        if not settings.model:
            return poll_message(cls, "Choose a trained model")
        if not settings.song:
            return poll_message(cls, "Choose a song (File > Import > MIDI)")
        return True

    @report_errors
    def execute(self, context):
        from ..blender import generate

        report = generate.generate(context)
        for warning in report.get("warnings", ()):
            self.report({"WARNING"}, warning)
        self.report({"INFO"}, report["summary"])
        return {"FINISHED"}


class MIDIMOTION_OT_performer_add(bpy.types.Operator):
    """Add a performer: a song track danced by an armature (the selected one)"""

    bl_idname = "midimotion.performer_add"
    bl_label = "Add Performer"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        settings = context.scene.midimotion_generate
        performer = settings.performers.add()
        obj = context.active_object
        if obj is not None and obj.type == "ARMATURE":
            performer.armature = obj
        performer.track = max(settings.track, 0) if settings.track >= 0 else 1
        settings.performer_index = len(settings.performers) - 1
        return {"FINISHED"}


class MIDIMOTION_OT_performer_remove(bpy.types.Operator):
    """Remove the active performer"""

    bl_idname = "midimotion.performer_remove"
    bl_label = "Remove Performer"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        settings = context.scene.midimotion_generate
        if not len(settings.performers):
            return poll_message(cls, "No performers to remove")
        return True

    def execute(self, context):
        settings = context.scene.midimotion_generate
        settings.performers.remove(settings.performer_index)
        settings.performer_index = min(settings.performer_index, len(settings.performers) - 1)
        return {"FINISHED"}


CLASSES = (MIDIMOTION_OT_generate, MIDIMOTION_OT_performer_add, MIDIMOTION_OT_performer_remove)
