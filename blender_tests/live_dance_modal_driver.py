"""Drives the modal Live Dance operator in a windowed Blender; test_live_dance_modal.py runs it.

    xvfb-run -a blender --factory-startup --enable-event-simulate \\
        --python blender_tests/live_dance_modal_driver.py -- RESULTS.json ADDON.zip REPO

Headless Blender has no window-manager timer, so only a windowed Blender
runs what a click on Live Dance runs. Every step here is a
``bpy.app.timers`` callback; Blender's event loop (the operator's 60 Hz
timer, redraws, simulated input) runs in between. The driver only observes
and records (RESULTS.json); the test asserts on the record:

- ``scenarios.<name>``: ``samples`` ([t, the session's timeline now, the
  newest frame's time, the left forearm's and hand's rotations] every POLL_S
  while the operator ran), ``esc_returned`` / ``right_click_returned``
  ([value, returned...] per event), ``draws`` ([t, the left hand's rotation] each
  time the 3D View's main region was drawn during the dance), what the
  operator returned, the arm bones' rotations before and after, and the
  songs and Actions afterwards;
- ``ticks``: when a separate app timer fired (gaps show a blocked UI thread).

Scenarios: ``esc`` (the fake keyboard's default script; Esc 4 s into the
dance; notes and motion kept) and ``right_click`` (a right-click 3.5 s in;
nothing kept). Exit status: 0 when all ran (the driver quits), 1 when it
raised, 2 when the watchdog stopped a stuck run.
"""

import importlib
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from addon_install import ADDON  # noqa: E402
from windowed_driver import Session, press_in_view3d, spy_operator, window  # noqa: E402

RESULTS_PATH, ADDON_ZIP, REPO = sys.argv[sys.argv.index("--") + 1:][:3]
POLL_S = 0.02
TICK_S = 0.05
WATCHDOG_S = 90.0
ARM_BONES = ("upper_arm.L", "forearm.L", "hand.L", "upper_arm.R", "forearm.R", "hand.R")

SESSION = Session(RESULTS_PATH, ticks=[])
RESULTS, now, write = SESSION.results, SESSION.now, SESSION.write
STATE = {"scenario": None}


def record():
    return RESULTS["scenarios"][STATE["scenario"]]


def live():
    return importlib.import_module(ADDON + ".blender.live")


def rig():
    return bpy.data.objects["MetarigDancer"]


def rotations():
    return [list(rig().pose.bones[b].rotation_quaternion) for b in ARM_BONES]


def drawn():
    if STATE["scenario"] and live().session() is not None:
        record()["draws"].append([now(), list(rig().pose.bones["hand.L"].rotation_quaternion)])


def train_model(scene):
    """A tiny model on the bundled synthetic example set (the plumbing, not quality)."""
    mm = importlib.import_module(ADDON + ".midimotion")
    examples = importlib.import_module(ADDON + ".midimotion.examples")
    training = importlib.import_module(ADDON + ".midimotion.training")
    models = importlib.import_module(ADDON + ".blender.models")
    example_set = examples.ExampleSet.load(os.path.join(REPO, "examples", "synthetic", "examples.json"))
    learn = mm._core.LearnParams()
    learn.max_iterations, learn.hidden_units = 15, 4
    models.store_model(scene, training.train_example_set(example_set, learn=learn), "tiny")


def setup_scene():
    sys.path.insert(0, os.path.join(REPO, "sample_rigs"))
    import make_rigs

    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 30, 1.0
    obj = make_rigs.build("metarig")
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    train_model(scene)
    # The tiny model's left hand makes its first peak 2.5 s into the fake's script.
    scene.midimotion_live.model, scene.midimotion_live.speed = "tiny", "fast"
    p = scene.midimotion_midi_record
    p.source, p.bpm, p.render_sound = "fake", 120.0, False


def view3d():
    win = window()
    area = next(a for a in win.screen.areas if a.type == "VIEW_3D")
    return win, area, next(r for r in area.regions if r.type == "WINDOW")


def invoke_live():
    win, area, region = view3d()
    with bpy.context.temp_override(window=win, screen=win.screen, area=area, region=region):
        result = bpy.ops.midimotion.live_dance("INVOKE_DEFAULT")
    record()["t_invoke"], record()["invoke_result"] = now(), sorted(result)


def sample():
    s = live().session()
    frame = s.latest() if s is not None else None
    record()["samples"].append([now(), s.timeline_now() if s is not None else None,
                                frame["time_s"] if frame else None,
                                list(rig().pose.bones["forearm.L"].rotation_quaternion),
                                list(rig().pose.bones["hand.L"].rotation_quaternion)])


def run_until_closed(stop_event, stop_after_s, timeout_s=15.0):
    end = time.monotonic() + timeout_s
    rec = record()
    while live().session() is not None or not rec.get("modal_returned"):
        sample()
        s = live().session()
        if "t_stop" not in rec and s is not None and s.timeline_now() >= stop_after_s:
            rec["t_stop"], rec["timeline_at_stop"] = now(), s.timeline_now()
            press_in_view3d(stop_event)
        if time.monotonic() > end:
            raise TimeoutError("the dance did not end within %.0f s" % timeout_s)
        yield POLL_S
    rec["t_end"] = now()
    scene = bpy.context.scene
    rec["after"] = rotations()
    rec["songs"] = [{"name": s.name, "notes": s.note_count, "duration_s": s.duration_s}
                    for s in scene.midimotion_songs]
    anim = rig().animation_data
    rec["action"] = anim.action.name if anim is not None and anim.action is not None else None
    rec["actions"] = [a.name for a in bpy.data.actions]
    rec["status"] = scene.midimotion_live.status
    rec["session_closed"] = live().session() is None and not live().state["modal"]


def scenario(name, stop_event, stop_after_s, keep):
    STATE["scenario"] = name
    RESULTS["ran"].append(name)
    RESULTS["scenarios"][name] = {"samples": [], "draws": []}
    p = bpy.context.scene.midimotion_live
    p.keep_notes = p.keep_motion = keep
    record()["before"] = rotations()
    invoke_live()
    yield from run_until_closed(stop_event, stop_after_s)


def flow():
    setup_scene()
    yield 0.5
    yield from scenario("esc", "ESC", 4.0, keep=True)
    yield 0.3
    yield from scenario("right_click", "RIGHTMOUSE", 3.5, keep=False)
    write()
    bpy.context.preferences.view.use_save_prompt = False
    bpy.ops.wm.quit_blender()
    yield 10.0


def setup():
    operator = importlib.import_module(ADDON + ".ops.live_ops").MIDIMOTION_OT_live_dance
    spy_operator(operator, record, (("ESC", "esc_returned"), ("RIGHTMOUSE", "right_click_returned")))
    bpy.types.SpaceView3D.draw_handler_add(drawn, (), "WINDOW", "POST_PIXEL")


SESSION.start(ADDON_ZIP, flow, WATCHDOG_S, setup=setup, tick_s=TICK_S,
              where=lambda: "scenario %s" % STATE["scenario"])
