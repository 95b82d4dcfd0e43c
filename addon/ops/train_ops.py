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


_CANCELLED = "Training cancelled"


def _poll_message(cls, text):
    if hasattr(cls, "poll_message_set"):
        cls.poll_message_set(text)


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


class MIDIMOTION_OT_train(bpy.types.Operator):
    """Train the networks on the scene's example set (Esc cancels)"""
    bl_idname = "midimotion.train"
    bl_label = "Train"
    bl_options = {"REGISTER", "UNDO"}

    _job = None
    _timer = None
    _scene_name = ""

    @classmethod
    def poll(cls, context):
        scene = context.scene
        ex = getattr(scene, "midimotion_examples", None)
        if ex is None or not len(ex.pieces):
            _poll_message(cls, "Add pieces with takes to the example set first")
            return False
        if scene.midimotion_train.running:
            _poll_message(cls, "A training is running")
            return False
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
        self._job = models.TrainingJob(prepared, settings.held_out_check).start()
        self._scene_name = scene.name  # the training's scene, whichever scene is shown later
        settings.running, settings.progress, settings.status = True, 0.0, "Training..."
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.2, window=context.window)
        wm.progress_begin(0, 1000)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _status(self, context, text):
        if context.workspace is not None:
            context.workspace.status_text_set(text)
        for area in context.screen.areas if context.screen else ():
            area.tag_redraw()

    def _scene(self, context):
        return bpy.data.scenes.get(self._scene_name) or context.scene

    def _cleanup(self, context):
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        self._status(context, None)
        self._scene(context).midimotion_train.running = False

    def modal(self, context, event):
        job, settings = self._job, self._scene(context).midimotion_train
        if event.type == "ESC" and event.value == "PRESS":
            if not job.cancelled:
                job.cancel()
                settings.status = "Cancelling..."
            # This Esc was the training's; Blender's own bake and render
            # operators keep theirs too. Passed on, it would also reach
            # Esc's other keys (screen.animation_cancel stops playback).
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if not job.done:
            settings.progress = job.fraction
            context.window_manager.progress_update(int(1000 * job.fraction))
            self._status(context, "MIDI Motion: training %d%% (iteration %d of %d, error %.4g)  Esc to cancel"
                         % (100 * job.fraction, job.step, job.total, job.error))
            return {"RUNNING_MODAL"}
        self._cleanup(context)
        settings.progress = 1.0 if job.failure is None else settings.progress
        try:
            return _finish(self, self._scene(context), job)
        except Exception as exc:  # noqa: BLE001 -- reported like report_errors does
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}

    def cancel(self, context):
        # Blender ends the operator itself: its window closed, a file is
        # loaded, or Blender quits. A training that had already finished
        # (before the timer could tell) is stored; one still running stops.
        job = self._job
        finished = job is not None and job.done and job.failure is None
        if job is not None and not finished:
            job.cancel()
            job.join(10.0)
        self._cleanup(context)
        scene = self._scene(context)
        if finished:
            try:
                scene.midimotion_train.progress = 1.0
                _finish(self, scene, job)
                return
            except Exception as exc:  # noqa: BLE001 -- cancel() must not raise
                scene.midimotion_train.status = "Training failed: %s" % exc
                return
        scene.midimotion_train.status = _CANCELLED


class MIDIMOTION_OT_show_learned(bpy.types.Operator):
    """Show the active model's targets and predictions on the chosen piece as F-curves of a helper Empty"""
    bl_idname = "midimotion.show_learned"
    bl_label = "Show Learned Curves"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        scene = context.scene
        if not len(scene.midimotion_models):
            _poll_message(cls, "Train or load a model first")
            return False
        if not len(scene.midimotion_examples.pieces):
            _poll_message(cls, "The example set has no pieces")
            return False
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
            _poll_message(cls, "There is no model to export")
            return False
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
            _poll_message(cls, "There is no model to remove")
            return False
        return True

    def execute(self, context):
        scene = context.scene
        pg = models.active_model(scene)
        models.remove_model(scene, pg.name)
        return {"FINISHED"}


@bpy.app.handlers.persistent
def _reset_stale_training(_file):
    # A file saved during a training keeps `running` (a PropertyGroup saves
    # every field); no training survives the load, so the panel is freed.
    for scene in bpy.data.scenes:
        settings = getattr(scene, "midimotion_train", None)
        if scene.library is None and settings is not None and settings.running:
            settings.running = False
            settings.status = _CANCELLED


def register():
    bpy.app.handlers.load_post.append(_reset_stale_training)


def unregister():
    if _reset_stale_training in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(_reset_stale_training)


CLASSES = (MIDIMOTION_OT_train, MIDIMOTION_OT_show_learned, MIDIMOTION_OT_model_export,
           MIDIMOTION_OT_model_import, MIDIMOTION_OT_model_remove)
