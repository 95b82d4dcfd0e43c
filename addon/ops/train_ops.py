"""Train on the scene's example set, manage stored models, show what was learned.

``midimotion.train`` runs modally from the UI: the features are prepared at
once, the native training runs in a background thread (GIL released), a
timer polls its progress into the panel, the status bar and the header, and
Esc cancels. Called from a script (``execute``) it trains synchronously.
"""

import bpy
from bpy.props import StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from ..blender import models
from ..blender.core import WARNING_PREFIX, report_errors
from .background import ModalJobOperator, stale_job_reset
from .poll import poll_message


_CANCELLED = "Training cancelled"


def _finish(op, scene, job):
    settings = scene.midimotion_train
    if job.failure is not None:
        if getattr(job.failure, "kind", "") == "cancelled":
            settings.status = _CANCELLED
            op.report({"WARNING"}, _CANCELLED)
            return {"CANCELLED"}
        settings.status = "Training failed: %s" % job.failure
        raise job.failure
    model = job.result
    name = settings.model_name.strip() or "Model"
    models.store_model(scene, model, name, job.held_out)
    r = model.report
    from ..midimotion import training

    warnings = training.coverage_warnings(model)
    settings.status = "\n".join(["Trained '%s' in %.1f s (%s)" % (name, r["seconds"], models._summary(model))]
                                 + [WARNING_PREFIX + w for w in warnings])
    for warning in warnings:
        op.report({"WARNING"}, warning)
    pieces = job.prepared.pieces
    if pieces:
        i = min(settings.show_piece, len(pieces) - 1)
        models.show_learned_curves(scene, model, pieces[i])
    op.report({"INFO"}, settings.status.split("\n")[0])
    return {"FINISHED"}


class MIDIMOTION_OT_train(ModalJobOperator, bpy.types.Operator):
    """Train the networks on the scene's example set (Esc cancels)"""
    bl_idname = "midimotion.train"
    bl_label = "Train"
    bl_options = {"REGISTER", "UNDO"}

    settings_name = "midimotion_train"
    cancelled_text = _CANCELLED
    failed_text = "Training failed: %s"
    finish_on_cancel = True  # a finished training is stored, not lost

    @classmethod
    def poll(cls, context):
        scene = context.scene
        ex = getattr(scene, "midimotion_examples", None)
        if ex is None or not len(ex.pieces):
            return poll_message(cls, "Add pieces with takes to the example set first")
        if scene.midimotion_train.running:
            return poll_message(cls, "A training is running")
        return True

    @report_errors
    def execute(self, context):
        job = models.TrainingJob(models.prepare_scene(context.scene),
                                 context.scene.midimotion_train.held_out_check).run()
        return _finish(self, context.scene, job)

    def invoke(self, context, event):  # (not decorated: Blender counts invoke's arguments)
        scene = context.scene
        settings = scene.midimotion_train
        try:
            prepared = models.prepare_scene(scene)
        except (models.midimotion.MidiMotionError, OSError, ValueError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        return self._start_job(context, models.TrainingJob(prepared, settings.held_out_check), "Training...")

    def _progress_text(self, job):
        return "MIDI Motion: training %d%% (iteration %d of %d, error %.4g)  Esc to cancel" % (
            100 * job.fraction, job.step, job.total, job.error)

    def _finish_job(self, scene, job):
        if job.failure is None:
            scene.midimotion_train.progress = 1.0
        return _finish(self, scene, job)


class MIDIMOTION_OT_show_learned(bpy.types.Operator):
    """Show the active model's targets and predictions on the chosen piece as F-curves of a helper Empty"""
    bl_idname = "midimotion.show_learned"
    bl_label = "Show Learned Curves"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        scene = context.scene
        if not len(scene.midimotion_models):
            return poll_message(cls, "Train or load a model first")
        if not len(scene.midimotion_examples.pieces):
            return poll_message(cls, "The example set has no pieces")
        return True

    @report_errors
    def execute(self, context):
        scene = context.scene
        pg = models.active_model(scene)
        model = models.load_model(scene, pg.name)
        prepared = models.prepare_scene(scene)
        i = min(scene.midimotion_train.show_piece, len(prepared.pieces) - 1)
        obj = models.show_learned_curves(scene, model, prepared.pieces[i])
        self.report({"INFO"}, "Learned curves of '%s' on '%s' are on '%s'" % (pg.name, prepared.pieces[i].name, obj.name))
        return {"FINISHED"}


class MIDIMOTION_OT_model_export(bpy.types.Operator, ExportHelper):
    """Write the active model as a JSON file"""
    bl_idname = "midimotion.model_export"
    bl_label = "Export Model"
    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        if not len(context.scene.midimotion_models):
            return poll_message(cls, "There is no model to export")
        return True

    @report_errors
    def execute(self, context):
        scene = context.scene
        pg = models.active_model(scene)
        models.export_model(scene, pg.name, self.filepath)
        self.report({"INFO"}, "Wrote %s" % self.filepath)
        return {"FINISHED"}


class MIDIMOTION_OT_model_import(bpy.types.Operator, ImportHelper):
    """Load a model JSON file into this .blend"""
    bl_idname = "midimotion.model_import"
    bl_label = "Load Model"
    bl_options = {"REGISTER", "UNDO"}
    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={"HIDDEN"})

    @report_errors
    def execute(self, context):
        pg = models.import_model(context.scene, self.filepath)
        self.report({"INFO"}, "Loaded model '%s'" % pg.name)
        return {"FINISHED"}


class MIDIMOTION_OT_model_remove(bpy.types.Operator):
    """Remove the active model from this .blend"""
    bl_idname = "midimotion.model_remove"
    bl_label = "Remove Model"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        if not len(context.scene.midimotion_models):
            return poll_message(cls, "There is no model to remove")
        return True

    def execute(self, context):
        scene = context.scene
        pg = models.active_model(scene)
        models.remove_model(scene, pg.name)
        return {"FINISHED"}


# A file saved during a training opens with the Train panel free.
register, unregister = stale_job_reset("midimotion_train", _CANCELLED)


CLASSES = (MIDIMOTION_OT_train, MIDIMOTION_OT_show_learned, MIDIMOTION_OT_model_export,
           MIDIMOTION_OT_model_import, MIDIMOTION_OT_model_remove)
