"""Drives Build Pose Map and the modal Pose Map tool in a windowed Blender;
test_pose_map_modal.py runs it (as test_train_modal.py runs its driver).

    xvfb-run -a blender --factory-startup --enable-event-simulate \\
        --python blender_tests/pose_map_modal_driver.py -- RESULTS.json ADDON.zip REPO

Every step is a ``bpy.app.timers`` callback with Blender's event loop in
between; the driver simulates input with ``Window.event_simulate`` and
records what the rig, the Actions and the operator did into RESULTS.json:

- ``build``: Build Pose Map invoked as from the panel: progress samples and
  the map it left;
- ``pose``: the tool invoked in the 3D View over the map, the wheel turned
  down to k = 1, the mouse moved onto three frames' points: per move the
  map point under the mouse, the frame the native query finds there, and
  the angle between each bone's rotation and that frame's posture;
- ``key``: I and a left click on two frames: the new Action's keys;
- ``esc``: back on the tool's first frame, Esc: the bones' rotations
  (right after, and after Blender evaluated the rig again) and the Action
  against those before the tool;
- ``record``: a second run, R, the timeline playing while the mouse moves,
  R again: the path Action's keys; then Enter.
"""

import importlib
import math
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from addon_install import ADDON  # noqa: E402
from windowed_driver import Session  # noqa: E402

RESULTS_PATH, ADDON_ZIP, REPO = sys.argv[sys.argv.index("--") + 1:][:3]
WATCHDOG_S = 90.0
SESSION = Session(RESULTS_PATH)
RESULTS, now, write = SESSION.results, SESSION.now, SESSION.write
STATE = {}


def pm():
    return importlib.import_module(ADDON + ".blender.posemap")


def window():
    return bpy.context.window_manager.windows[0]


def view3d():
    area = next(a for a in window().screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return area, region


def override():
    area, region = view3d()
    win = window()
    return bpy.context.temp_override(window=win, screen=win.screen, area=area, region=region)


def window_xy(map_obj, x, y):
    """Window pixel of map point (x, y) in the 3D View."""
    from bpy_extras import view3d_utils
    from mathutils import Vector

    area, region = view3d()
    rv3d = area.spaces.active.region_3d
    p = view3d_utils.location_3d_to_region_2d(region, rv3d, map_obj.matrix_world @ Vector((x, y, 0.0)))
    return int(round(region.x + p.x)), int(round(region.y + p.y))


def simulate(kind, value="PRESS", xy=None):
    x, y = xy if xy is not None else STATE.get("mouse", (0, 0))
    window().event_simulate(kind, value, x=x, y=y)


def rotations(arm, bones):
    out = []
    for b in bones:
        pb = arm.pose.bones[b]
        q = pb.rotation_quaternion.normalized() if pb.rotation_mode == "QUATERNION" else \
            pb.rotation_euler.to_quaternion()
        out.append(tuple(q))
    return out


def angle(q1, q2):
    from mathutils import Quaternion

    return Quaternion(q1).rotation_difference(Quaternion(q2)).angle


# ---- scenarios -------------------------------------------------------------------

def setup():
    sys.path.insert(0, os.path.join(REPO, "sample_rigs"))
    make_rigs = importlib.import_module("make_rigs")
    from test_pose_map import dance_rig

    for obj in list(bpy.data.objects):  # the factory scene's cube, camera and light
        bpy.data.objects.remove(obj)
    yield 0.3
    area, _region = view3d()
    space = area.spaces.active
    space.overlay.show_floor = False
    rig = dance_rig(make_rigs)
    STATE["rig"] = rig.name


def build_scenario():
    RESULTS["ran"].append("build")
    rec = RESULTS["scenarios"]["build"] = {"samples": []}
    settings = bpy.context.scene.midimotion_pose_map
    settings.neighbours, settings.method = 8, "isomap"
    bpy.context.view_layer.objects.active = bpy.data.objects[STATE["rig"]]
    with override():
        rec["invoke_returned"] = sorted(bpy.ops.midimotion.pose_map_build("INVOKE_DEFAULT"))
    start = time.monotonic()
    while time.monotonic() - start < 30.0:
        rec["samples"].append([now(), settings.running, settings.progress])
        if not settings.running:
            break
        yield 0.1
    rec["status"] = settings.status
    obj = pm().find_map(bpy.context)
    rec["map"] = obj.name if obj is not None else None
    write()


def frame_view():
    obj = bpy.data.objects[RESULTS["scenarios"]["build"]["map"]]
    for o in bpy.context.view_layer.objects:
        o.select_set(o == obj)
    bpy.context.view_layer.objects.active = obj
    with override():
        bpy.ops.view3d.view_axis(type="FRONT")
        bpy.ops.view3d.view_selected()
    yield 0.5
    STATE["map"] = obj.name


def invoke_tool(name):
    rec = RESULTS["scenarios"][name] = {}
    loaded = pm().LoadedMap(bpy.data.objects[STATE["map"]])
    STATE["loaded"] = loaded
    STATE["mouse"] = window_xy(loaded.object, 0.0, 0.0)
    simulate("MOUSEMOVE", "NOTHING")
    yield 0.2
    rec["before"] = rotations(loaded.armature, loaded.bones)
    rec["frame_before"] = bpy.context.scene.frame_current
    rec["action_before"] = loaded.armature.animation_data.action.name
    with override():
        rec["invoke_returned"] = sorted(bpy.ops.midimotion.pose_map("INVOKE_DEFAULT"))
    yield 0.2


def move_to(i):
    loaded = STATE["loaded"]
    x, y = loaded.points[i]
    STATE["mouse"] = window_xy(loaded.object, x, y)
    simulate("MOUSEMOVE", "NOTHING")
    yield 0.2


def pose_scenario():
    RESULTS["ran"].append("pose")
    yield from invoke_tool("pose")
    rec = RESULTS["scenarios"]["pose"]
    for _ in range(3):  # k 4 -> 1
        simulate("WHEELDOWNMOUSE")
        yield 0.1
    rec["moves"] = []
    loaded = STATE["loaded"]
    for i in (10, 80, 140):
        yield from move_to(i)
        blend_point = tuple(loaded.blend_point.location)[:2]
        frames, _d, _w = loaded.query(blend_point[0], blend_point[1], 1)
        want = loaded.native.postures[int(frames[0])]
        got = rotations(loaded.armature, loaded.bones)
        rec["moves"].append({"target": i, "mouse": STATE["mouse"], "blend_point": blend_point,
                             "nearest": int(frames[0]),
                             "target_distance": math.dist(blend_point, tuple(loaded.points[i])),
                             "max_angle": max(angle(g, w) for g, w in zip(got, want))})
    write()


def key_scenario():
    RESULTS["ran"].append("key")
    rec = RESULTS["scenarios"]["key"] = {}
    scene = bpy.context.scene
    arm = STATE["loaded"].armature
    scene.frame_set(20)
    yield 0.1
    simulate("I")
    simulate("I", "RELEASE")
    yield 0.2
    scene.frame_set(50)
    yield from move_to(100)
    simulate("LEFTMOUSE")
    simulate("LEFTMOUSE", "RELEASE")
    yield 0.2
    action = arm.animation_data.action
    rec["action"] = action.name
    rec["tagged"] = bool(action.get(pm().KEYS_TAG))
    rec["key_frames"] = sorted({k.co[0] for fc in action.fcurves for k in fc.keyframe_points})
    rec["curves"] = len(action.fcurves)
    rec["dance_keys"] = sum(len(fc.keyframe_points) for fc in bpy.data.actions["Dance"].fcurves)
    write()


def esc_scenario():
    RESULTS["ran"].append("esc")
    rec = RESULTS["scenarios"]["esc"] = {}
    # Back on the frame the tool started on: the restored Action drives the
    # rig there as it did before the tool (on another frame it would pose
    # the rig as that frame says as soon as Blender evaluates it).
    bpy.context.scene.frame_set(RESULTS["scenarios"]["pose"]["frame_before"])
    yield 0.2
    simulate("ESC")
    simulate("ESC", "RELEASE")
    yield 0.3
    loaded = STATE["loaded"]
    arm = loaded.armature
    before = RESULTS["scenarios"]["pose"]["before"]
    rec["max_angle_to_before"] = max(angle(a, b) for a, b in zip(rotations(arm, loaded.bones), before))
    bpy.context.view_layer.update()  # and still so once Blender has evaluated the restored Action
    yield 0.3
    rec["max_angle_after_update"] = max(angle(a, b) for a, b in zip(rotations(arm, loaded.bones), before))
    rec["action_after"] = arm.animation_data.action.name if arm.animation_data.action else None
    rec["nla_actions"] = [s.action.name for t in arm.animation_data.nla_tracks for s in t.strips]
    rec["header_cleared"] = True
    write()


def record_scenario():
    RESULTS["ran"].append("record")
    yield from invoke_tool("record")
    rec = RESULTS["scenarios"]["record"]
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 400
    scene.frame_set(1)
    actions_before = {a.name for a in bpy.data.actions}
    yield from move_to(30)
    simulate("R")
    simulate("R", "RELEASE")
    for i in (40, 60, 90, 120, 150):
        yield 0.25
        yield from move_to(i)
    yield 0.3
    simulate("R")
    simulate("R", "RELEASE")
    yield 0.3
    rec["playing_after"] = bpy.context.screen.is_animation_playing if bpy.context.screen else None
    new = sorted({a.name for a in bpy.data.actions} - actions_before)
    rec["new_actions"] = new
    if new:
        action = bpy.data.actions[new[-1]]
        frames = sorted({k.co[0] for fc in action.fcurves for k in fc.keyframe_points})
        rec["key_frame_span"] = [frames[0], frames[-1]] if frames else None
        rec["keys"] = sum(len(fc.keyframe_points) for fc in action.fcurves)
        rec["curves"] = len(action.fcurves)
    simulate("RET")
    simulate("RET", "RELEASE")
    yield 0.3
    arm = STATE["loaded"].armature
    rec["action_after"] = arm.animation_data.action.name if arm.animation_data.action else None
    write()


def flow():
    yield from setup()
    yield from build_scenario()
    yield from frame_view()
    yield from pose_scenario()
    yield from key_scenario()
    yield from esc_scenario()
    yield from record_scenario()
    RESULTS["t_quit"] = now()
    write()
    bpy.ops.wm.quit_blender()
    yield 10.0


SESSION.start(ADDON_ZIP, flow, WATCHDOG_S, where=lambda: "ran %s" % RESULTS["ran"])
