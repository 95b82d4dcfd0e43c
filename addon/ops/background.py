"""The modal side of a background job (``blender.jobs.BackgroundJob``): a
mixin for operators that start a job from ``invoke``, poll it on a timer
into their settings (``running``, ``progress``, ``status``), the progress
bar and the status bar, let Esc cancel it, and finish it on the UI thread.

An operator using it sets ``settings_name`` (the scene's PropertyGroup),
``cancelled_text``, ``failed_text`` (with one ``%s``) and
``finish_on_cancel`` (whether a job that had already succeeded when Blender
ended the operator is still finished), and defines ``_progress_text(job)``
and ``_finish_job(scene, job)`` (returns the operator's result set).
"""

import bpy


class ModalJobOperator:
    settings_name = ""
    cancelled_text = ""
    failed_text = "%s"
    finish_on_cancel = False

    _job = None
    _timer = None
    _scene_name = ""

    def _progress_text(self, job):
        raise NotImplementedError

    def _finish_job(self, scene, job):
        raise NotImplementedError

    def _start_job(self, context, job, status):
        scene = context.scene
        settings = getattr(scene, self.settings_name)
        self._job = job.start()
        self._scene_name = scene.name  # the job's scene, whichever scene is shown later
        settings.running, settings.progress, settings.status = True, 0.0, status
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.2, window=context.window)
        wm.progress_begin(0, 1000)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _scene(self, context):
        return bpy.data.scenes.get(self._scene_name) or context.scene

    def _settings(self, context):
        return getattr(self._scene(context), self.settings_name)

    def _status(self, context, text):
        if context.workspace is not None:
            context.workspace.status_text_set(text)
        for area in context.screen.areas if context.screen else ():
            area.tag_redraw()

    def _cleanup(self, context):
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        self._status(context, None)
        self._settings(context).running = False

    def modal(self, context, event):
        job, settings = self._job, self._settings(context)
        if event.type == "ESC" and event.value == "PRESS":
            if not job.cancelled:
                job.cancel()
                settings.status = "Cancelling..."
            # This Esc was the job's; Blender's own bake and render
            # operators keep theirs too. Passed on, it would also reach
            # Esc's other keys (screen.animation_cancel stops playback).
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if not job.done:
            settings.progress = job.fraction
            context.window_manager.progress_update(int(1000 * job.fraction))
            self._status(context, self._progress_text(job))
            return {"RUNNING_MODAL"}
        self._cleanup(context)
        try:
            return self._finish_job(self._scene(context), job)
        except Exception as exc:  # noqa: BLE001 -- reported like report_errors does
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}

    def cancel(self, context):
        # Blender ends the operator itself: its window closed, a file is
        # loaded, or Blender quits. A job still running stops; one that had
        # already succeeded (before the timer could tell) is finished when
        # finish_on_cancel says so.
        job = self._job
        finished = self.finish_on_cancel and job is not None and job.done and job.failure is None
        if job is not None and not finished:
            job.cancel()
            job.join(10.0)
        self._cleanup(context)
        settings = self._settings(context)
        if finished:
            try:
                self._finish_job(self._scene(context), job)
                return
            except Exception as exc:  # noqa: BLE001 -- cancel() must not raise
                settings.status = self.failed_text % exc
                return
        settings.status = self.cancelled_text


def stale_job_reset(settings_name, cancelled_text):
    """The module's ``(register, unregister)`` for a load_post handler of the
    job whose settings are ``Scene.<settings_name>``: a file saved during the
    job keeps ``running`` (a PropertyGroup saves every field), and no job
    survives the load, so the panel is freed and says ``cancelled_text``.
    Linked scenes are read-only and left alone."""

    @bpy.app.handlers.persistent
    def reset(_file):
        for scene in bpy.data.scenes:
            settings = getattr(scene, settings_name, None)
            if scene.library is None and settings is not None and settings.running:
                settings.running = False
                settings.status = cancelled_text

    def register():
        bpy.app.handlers.load_post.append(reset)

    def unregister():
        if reset in bpy.app.handlers.load_post:
            bpy.app.handlers.load_post.remove(reset)

    return register, unregister
