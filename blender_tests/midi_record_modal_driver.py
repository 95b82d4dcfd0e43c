"""Drives the modal Record MIDI operator in a windowed Blender; test_midi_record_modal.py runs it.

    xvfb-run -a blender --factory-startup --enable-event-simulate \\
        --python blender_tests/midi_record_modal_driver.py -- RESULTS.json ADDON.zip REPO

Headless Blender has no window-manager timer and no real playback, so only
a windowed Blender runs what a click on Record MIDI runs. Every step here is
a ``bpy.app.timers`` callback; Blender's event loop (the operator's timer,
playback, redraws, simulated input) runs in between. The driver only
observes and records (RESULTS.json); the test asserts on the record:

- ``scenarios.<name>``: ``samples`` ([t, playing, frame, phase,
  timeline_s] every POLL_S while the operator ran), what the operator
  returned, and the songs and pieces afterwards;
- ``scenarios.<name>.frames``: [t, frame, timeline_s] each time Blender
  set a frame during the take (a frame_change_pre handler);
- ``ticks``: when a separate app timer fired (gaps show a blocked UI thread).

Scenarios: ``complete`` (the fake keyboard's default script against a
2 s Action, to its end frame), ``esc`` (Esc 0.8 s into the take) and
``stop`` (playback stopped, as Space does, 0.8 s into the take). Exit
status: 0 when all ran (the driver quits), 1 when it raised, 2 when the
watchdog stopped a stuck run.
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
WATCHDOG_S = 60.0
FRAMES = 61     # the Action spans frames 1..61 at 30 fps: 2 s
COUNT_IN_S = 0.3

SESSION = Session(RESULTS_PATH, ticks=[])
RESULTS, now, write = SESSION.results, SESSION.now, SESSION.write
STATE = {"scenario": None}


def record():
    return RESULTS["scenarios"][STATE["scenario"]]


def ops():
    return importlib.import_module(ADDON + ".ops.midi_record_ops")


def recording():
    return importlib.import_module(ADDON + ".blender.midi_record")


def frame_changed(scene, *args):
    """When Blender sets a frame during a take: [t, frame, the recorder's timeline time then]."""
    s = recording().session()
    if STATE["scenario"] and s is not None and s.phase == "recording":
        record()["frames"].append([now(), scene.frame_current, s.timeline_now()])


def setup_scene():
    sys.path.insert(0, os.path.join(REPO, "sample_rigs"))
    import make_rigs

    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 30, 1.0
    rig = make_rigs.build("metarig")
    bone = rig.pose.bones["upper_arm.L"]
    bone.rotation_mode = "XYZ"
    for frame, angle in ((1, 0.0), (FRAMES // 2, 0.8), (FRAMES, 0.0)):
        bone.rotation_euler = (angle, 0.0, 0.0)
        bone.keyframe_insert("rotation_euler", frame=frame)
    bpy.context.view_layer.objects.active = rig
    p = scene.midimotion_midi_record
    p.source, p.action, p.count_in_s, p.bpm, p.render_sound = "fake", rig.animation_data.action, COUNT_IN_S, \
        120.0, False


def invoke_record():
    win = window()
    area = next(a for a in win.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    with bpy.context.temp_override(window=win, screen=win.screen, area=area, region=region):
        result = bpy.ops.midimotion.midi_record("INVOKE_DEFAULT")
    record()["t_invoke"], record()["invoke_result"] = now(), sorted(result)


def sample():
    s = recording().session()
    screen = window().screen
    timeline = s.timeline_now() if s is not None else None
    record()["samples"].append([now(), bool(screen.is_animation_playing), bpy.context.scene.frame_current,
                                s.phase if s is not None else None, timeline])


def stop_playback():
    """What Space does during playback."""
    win = window()
    area = next(a for a in win.screen.areas if a.type == "VIEW_3D")
    with bpy.context.temp_override(window=win, screen=win.screen, area=area):
        bpy.ops.screen.animation_cancel(restore_frame=False)


def run_until_closed(esc_after_s=None, stop_after_s=None, timeout_s=15.0):
    end = time.monotonic() + timeout_s
    rec = record()
    while recording().session() is not None or not rec.get("modal_returned"):
        sample()
        s = recording().session()
        if (esc_after_s is not None and "t_esc" not in rec and s is not None and s.phase == "recording"
                and s.timeline_now() >= esc_after_s):
            rec["t_esc"], rec["timeline_at_esc"] = now(), s.timeline_now()
            press_in_view3d("ESC")
        if (stop_after_s is not None and "t_stop" not in rec and s is not None and s.phase == "recording"
                and s.timeline_now() >= stop_after_s):
            rec["t_stop"], rec["timeline_at_stop"] = now(), s.timeline_now()
            stop_playback()
        if time.monotonic() > end:
            raise TimeoutError("the take did not end within %.0f s" % timeout_s)
        yield POLL_S
    rec["t_end"] = now()
    scene = bpy.context.scene
    rec["songs"] = [{"name": s.name, "notes": s.note_count, "duration_s": s.duration_s}
                    for s in scene.midimotion_songs]
    rec["pieces"] = [{"name": p.name, "song": p.song, "takes": [[t.name, t.frames, t.offset_s] for t in p.takes]}
                     for p in scene.midimotion_examples.pieces]
    rec["status"] = scene.midimotion_midi_record.status
    rec["playing_after"] = bool(window().screen.is_animation_playing)


def scenario(name, esc_after_s=None, stop_after_s=None):
    STATE["scenario"] = name
    RESULTS["ran"].append(name)
    RESULTS["scenarios"][name] = {"samples": [], "frames": []}
    invoke_record()
    yield from run_until_closed(esc_after_s, stop_after_s)


def flow():
    setup_scene()
    yield 0.5
    yield from scenario("complete")
    yield 0.3
    yield from scenario("esc", esc_after_s=0.8)
    yield 0.3
    yield from scenario("stop", stop_after_s=0.8)
    write()
    bpy.context.preferences.view.use_save_prompt = False
    bpy.ops.wm.quit_blender()
    yield 10.0


def setup():
    spy_operator(ops().MIDIMOTION_OT_midi_record, record)
    bpy.app.handlers.frame_change_pre.append(frame_changed)


SESSION.start(ADDON_ZIP, flow, WATCHDOG_S, setup=setup, tick_s=TICK_S,
              where=lambda: "scenario %s" % STATE["scenario"])
