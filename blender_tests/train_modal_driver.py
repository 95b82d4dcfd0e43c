"""Drives the modal Train operator in a windowed Blender; test_train_modal.py runs it.

    xvfb-run -a blender --factory-startup --enable-event-simulate \\
        --python blender_tests/train_modal_driver.py -- RESULTS.json ADDON.zip EXAMPLES.json

Headless Blender (-b) has no window, hence no window-manager timer and no
modal handler: only a windowed Blender runs what a click on Train runs.
Every step here is a ``bpy.app.timers`` callback, and Blender's event loop
runs between steps as usual (the operator's timer, redraws, simulated
input). The driver only observes and records; the test asserts on the
record (RESULTS.json):

- ``scenarios.<name>``: ``samples`` ([t, running, progress, status] every
  POLL_S while it ran), what the operator's ``modal``/``cancel`` returned and
  left behind, and the scene afterwards;
- ``ticks``: when a separate app timer fired (every TICK_S; gaps show a
  blocked UI thread), ``draws``: when the 3D View's main region was drawn,
  ``status_bar``: every ``WorkSpace.status_text_set`` call, [t, text].

Times are seconds since the driver started. The scenarios, in one session:
``cancel`` (a simulated Esc while training), ``complete`` (training to the
end), ``close_window`` (closing the window it runs in cancels the operator),
``reload`` (so does a file load) and ``quit`` (and quitting Blender; recorded
from inside the operator's cancel).
Exit status: 0 when all ran (the last one quits), 1 when the driver raised,
2 when the watchdog stopped a stuck run.
"""

import importlib
import json
import os
import sys
import time
import traceback

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from addon_install import ADDON  # noqa: E402
from blender_version import action_fcurves  # noqa: E402
from windowed_driver import Session  # noqa: E402

RESULTS_PATH, ADDON_ZIP, MANIFEST = sys.argv[sys.argv.index("--") + 1:][:3]
POLL_S = 0.1        # how often a scenario samples the training settings
TICK_S = 0.05       # rate of the separate app timer
WATCHDOG_S = 90.0   # a run stuck longer than this is stopped (exit 2)
LONG = 100000       # iterations that no scenario waits for (the maximum)
TRAIN_S = 4.0       # how long the Esc scenario trains before it presses Esc
COMPLETE_S = 3.0    # how long the complete scenario should train, at the rate the Esc one measured

SESSION = Session(RESULTS_PATH, ticks=[], draws=[], status_bar=[])
RESULTS, now, write = SESSION.results, SESSION.now, SESSION.write
STATE = {"scenario": None, "job": None, "steps_per_s": 0.0}


def record():
    return RESULTS["scenarios"][STATE["scenario"]]


# ---- observers -----------------------------------------------------------------

def drawn():
    RESULTS["draws"].append(now())


def spy_status_bar():
    original = bpy.types.WorkSpace.status_text_set

    def status_text_set(self, text):
        RESULTS["status_bar"].append([now(), text])
        return original(self, text)

    bpy.types.WorkSpace.status_text_set = status_text_set


def _job_state(job):
    return {"done": job.done, "step": job.step, "total": job.total,
            "failure": getattr(job.failure, "kind", None if job.failure is None else str(job.failure))}


def spy_operator(cls):
    """Wraps invoke, modal and cancel (same arguments: Blender checks them) to
    record what they return and what the operator leaves behind."""
    invoke, modal, cancel = cls.invoke, cls.modal, cls.cancel

    def spied_invoke(self, context, event):
        result = invoke(self, context, event)
        STATE["job"] = getattr(self, "_job", None)
        record()["invoke_timer_added"] = getattr(self, "_timer", None) is not None
        return result

    def spied_modal(self, context, event):
        result = modal(self, context, event)
        rec = record()
        if event.type == "ESC":
            rec.setdefault("esc_returned", []).append([event.value] + sorted(result))
        if event.type == "TIMER":
            rec["timer_events"] = rec.get("timer_events", 0) + 1
        if result & {"FINISHED", "CANCELLED"}:
            rec["modal_returned"] = sorted(result)
            rec["after_modal"] = {"timer_removed": self._timer is None, "job": _job_state(self._job),
                                  "running": context.scene.midimotion_train.running}
        return result

    def spied_cancel(self, context):
        rec = record()
        rec["cancel_calls"] = rec.get("cancel_calls", 0) + 1
        try:
            cancel(self, context)
            rec["after_cancel"] = {"timer_removed": self._timer is None, "job": _job_state(self._job),
                                   "running": context.scene.midimotion_train.running}
        except Exception:
            rec["cancel_error"] = traceback.format_exc()
            raise
        finally:
            if STATE["scenario"] == "quit":
                write()  # Blender is quitting: this is the last chance

    cls.invoke, cls.modal, cls.cancel = spied_invoke, spied_modal, spied_cancel


# ---- steps ---------------------------------------------------------------------

def window():
    return bpy.context.window_manager.windows[0]


def invoke_train(win):
    """Train as a click in the window's 3D View would: INVOKE_DEFAULT in that window and area."""
    area = next(a for a in win.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    with bpy.context.temp_override(window=win, screen=win.screen, area=area, region=region):
        result = bpy.ops.midimotion.train("INVOKE_DEFAULT")
    rec = record()
    rec["invoke_returned"], rec["t_invoke"] = sorted(result), now()


def begin(name, iterations, model_name, win=None):
    STATE["scenario"], STATE["job"] = name, None
    RESULTS["ran"].append(name)
    RESULTS["scenarios"][name] = {"t_begin": now(), "samples": []}
    scene = bpy.context.scene
    if not len(scene.midimotion_examples.pieces):
        assert bpy.ops.midimotion.examples_import(filepath=MANIFEST) == {"FINISHED"}
    settings = scene.midimotion_train
    settings.max_iterations, settings.model_name = iterations, model_name
    # The scenarios time trainings that run to their iteration limit: the
    # thesis method (no weight decay, so no early stop by tolerance), no
    # held-out check after it.
    settings.preset, settings.held_out_check = "thesis", False
    invoke_train(win or window())


def sample():
    s = bpy.context.scene.midimotion_train
    record()["samples"].append([now(), s.running, round(s.progress, 6), s.status])


def watch(until, timeout_s, what):
    """Samples every POLL_S until ``until()`` holds; fails after ``timeout_s``."""
    end = time.monotonic() + timeout_s
    while True:
        sample()
        if until():
            return
        if time.monotonic() > end:
            raise TimeoutError("%s: not within %.0f s" % (what, timeout_s))
        yield POLL_S


def progress_values():
    return {round(s[2], 6) for s in record()["samples"] if s[1] and s[2] > 0.0}


def scene_after():
    models = importlib.import_module(ADDON + ".blender.models")

    scene = bpy.context.scene
    s = scene.midimotion_train
    out = {"t": now(), "running": s.running, "progress": s.progress, "status": s.status,
           "models": models.model_names(scene)}
    helper = bpy.data.objects.get(models.HELPER_NAME)
    out["helper"] = None
    if helper is not None and helper.animation_data and helper.animation_data.action:
        action = helper.animation_data.action
        fcurves = action_fcurves(action)
        out["helper"] = {"fcurves": len(fcurves), "keys": sorted({len(fc.keyframe_points) for fc in fcurves})}
    return out


def cancel_scenario():
    begin("cancel", LONG, "Cancelled")
    rec = record()
    t = time.monotonic()
    yield from watch(lambda: time.monotonic() - t > TRAIN_S and len(progress_values()) >= 3, 30,
                     "progress rising through three values")
    rec["t_esc"] = now()
    STATE["steps_per_s"] = STATE["job"].step / (rec["t_esc"] - rec["t_invoke"])
    area = next(a for a in window().screen.areas if a.type == "VIEW_3D")
    x, y = area.x + area.width // 2, area.y + area.height // 2  # over the 3D View
    window().event_simulate("ESC", "PRESS", x=x, y=y)
    window().event_simulate("ESC", "RELEASE", x=x, y=y)
    yield from watch(lambda: not bpy.context.scene.midimotion_train.running, 15, "running reset after Esc")
    rec["job"] = _job_state(STATE["job"])
    rec["after"] = scene_after()


def complete_scenario():
    models = importlib.import_module(ADDON + ".blender.models")

    mm = importlib.import_module(ADDON + ".midimotion")
    # All four networks' steps count: 4 x iterations steps in all.
    iterations = max(100, min(LONG, int(STATE["steps_per_s"] * COMPLETE_S / 4)))
    begin("complete", iterations, "Modal")
    rec = record()
    rec["iterations"] = iterations
    yield from watch(lambda: not bpy.context.scene.midimotion_train.running, 60, "the training to end")
    rec["job"] = _job_state(STATE["job"])
    rec["after"] = scene_after()
    scene = bpy.context.scene
    if "Modal" in models.model_names(scene):
        direct = mm.training.train_prepared(models.prepare_scene(scene))
        stored = json.loads(scene.midimotion_models["Modal"].json)
        rec["same_as_direct"] = json.loads(direct.to_json())["hands"] == stored["hands"]
        rec["piece_frames"] = models.prepare_scene(scene).pieces[scene.midimotion_train.show_piece].frames


def close_window_scenario():
    with bpy.context.temp_override(window=window(), screen=window().screen):
        assert bpy.ops.wm.window_new() == {"FINISHED"}
    yield 0.5  # let the new window open and draw
    second = bpy.context.window_manager.windows[-1]
    begin("close_window", LONG, "Closed", second)
    rec = record()
    yield from watch(lambda: len(progress_values()) >= 1, 30, "progress to start")
    rec["t_close"] = now()
    with bpy.context.temp_override(window=second, screen=second.screen):
        assert bpy.ops.wm.window_close() == {"FINISHED"}
    rec["t_closed"], rec["windows_after"] = now(), len(bpy.context.window_manager.windows)
    rec["job"] = _job_state(STATE["job"])
    yield 0.5  # the event loop runs on in the first window
    rec["after"] = scene_after()


def reload_scenario():
    begin("reload", LONG, "Reloaded")
    rec = record()
    yield from watch(lambda: len(progress_values()) >= 1, 30, "progress to start")
    rec["t_load"] = now()
    bpy.ops.wm.read_homefile()
    rec["t_loaded"] = now()
    rec["job"] = _job_state(STATE["job"])
    yield 0.5  # the event loop runs on after the load
    rec["after"] = scene_after()


def quit_scenario():
    begin("quit", LONG, "Quit")
    rec = record()
    yield from watch(lambda: len(progress_values()) >= 1, 30, "progress to start")
    bpy.context.preferences.view.use_save_prompt = False  # no "save changes?" dialog
    rec["t_quit"] = now()
    write()
    bpy.ops.wm.quit_blender()
    yield 10.0  # quitting happens from the event loop; the watchdog catches a quit that does not


def flow():
    yield from cancel_scenario()
    yield from complete_scenario()
    yield from close_window_scenario()
    yield from reload_scenario()
    yield from quit_scenario()


def setup():
    import gpu

    RESULTS["gpu"] = gpu.platform.renderer_get()
    spy_status_bar()
    spy_operator(importlib.import_module(ADDON + ".ops.train_ops").MIDIMOTION_OT_train)
    bpy.types.SpaceView3D.draw_handler_add(drawn, (), "WINDOW", "POST_PIXEL")


# (the session's timers are persistent: they survive the file load of the reload scenario)
SESSION.start(ADDON_ZIP, flow, WATCHDOG_S, setup=setup, tick_s=TICK_S,
              where=lambda: "scenario %s" % STATE["scenario"])
