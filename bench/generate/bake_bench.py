"""Benchmark: Generate (generation + IK + bulk bake) of a three-minute piece
into Blender, against per-key ``keyframe_insert`` and Blender's BVH importer.

    blender -b --factory-startup --python bench/generate/bake_bench.py -- \
        --addon-zip ZIP --model MODEL.json --song SONG.mid [--track N] [--json OUT.json]

Run it through bench/generate/run.sh (throw-away user profile, model and
song prepared). Everything is measured in the same run on the same rig (the
Rigify-named sample rig), at 60 fps, both arms (6 quaternion bones: 24
F-curves of 10,800 keys for three minutes).

(a) per-key ``keyframe_insert``: the same values written one key at a time
    (set the pose bone's rotation, insert a key) on the first K frames of
    one bone's 4 curves, K in --per-key-frames (default 750, 1500, 3000).
    The cost of one insertion grows with the curve's length (the key array
    is reallocated and its handles recomputed on every insertion), so the
    full-length time is extrapolated with a power law t = c K^p through the
    two largest sizes, times the 6 bones; the measured and the extrapolated
    figures are both printed. Writing every frame of three minutes this way
    would take many minutes, which is the point.
(b) Blender's own BVH importer (io_anim_bvh) loading a BVH with the same
    frame count and the same arm joints; on Blender 3.4 its file open mode
    'rU' (removed in Python 3.11) is shimmed to 'r'.
"""

import argparse
import builtins
import importlib
import json
import math
import os
import sys
import tempfile
import time

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
ADDON = "midi_motion"


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="bake_bench.py")
    p.add_argument("--addon-zip", required=True)
    p.add_argument("--model", required=True)
    p.add_argument("--song", required=True)
    p.add_argument("--track", type=int, default=-1)
    p.add_argument("--fps", type=int, default=60)
    p.add_argument("--repeat", type=int, default=3, help="Generate runs (the best is reported)")
    p.add_argument("--per-key-frames", type=int, nargs="+", default=(750, 1500, 3000))
    p.add_argument("--json", default="")
    return p.parse_args(argv)


def install_addon(zip_path):
    bpy.ops.preferences.addon_install(filepath=os.path.abspath(zip_path), overwrite=True)
    bpy.ops.preferences.addon_enable(module=ADDON)
    if ADDON not in bpy.context.preferences.addons:
        raise SystemExit("bench: the add-on did not enable")


def setup_scene(args):
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = args.fps
    scene.render.fps_base = 1.0
    scene.frame_start = 1
    sys.path.insert(0, os.path.join(REPO, "sample_rigs"))
    make_rigs = importlib.import_module("make_rigs")
    rig = make_rigs.build("metarig")
    bpy.context.view_layer.objects.active = rig
    before = {s.name for s in scene.midimotion_songs}
    bpy.ops.midimotion.import_midi(filepath=os.path.abspath(args.song), add_sound=False)
    song = [s.name for s in scene.midimotion_songs if s.name not in before][0]
    models = importlib.import_module(ADDON + ".blender.models")
    mm = importlib.import_module(ADDON + ".midimotion")
    model = models.store_model(scene, mm._core.learn.load_model(os.path.abspath(args.model)), "bench")
    settings = scene.midimotion_generate
    settings.model = model.name
    settings.song = song
    settings.track = args.track
    settings.speed = "fast"
    settings.seed = 1
    settings.variations = 1
    return scene, rig


def remove_actions(rig):
    if rig.animation_data:
        rig.animation_data_clear()
    for action in list(bpy.data.actions):
        bpy.data.actions.remove(action)


def bench_generate(scene, rig, repeat):
    """The whole Generate operator, best of ``repeat``, and its breakdown."""
    gen = importlib.import_module(ADDON + ".blender.generate")
    best = None
    for _ in range(repeat):
        remove_actions(rig)
        t0 = time.perf_counter()
        report = gen.generate(bpy.context)
        total = time.perf_counter() - t0
        if best is None or total < best[0]:
            best = (total, report)
    total, report = best
    info = report["actions"][0]
    return {
        "generate_total_s": total,
        "frames": info["frames"],
        "keys": info["keys"],
        "curves": len(rig.animation_data.action.fcurves) if hasattr(rig.animation_data.action, "fcurves") else None,
        "stage_s": info["seconds"],
        "bulk_keys_per_s": info["keys"] / info["seconds"]["keys"],
    }, info


def bench_per_key(rig, info, sizes):
    """keyframe_insert, one key at a time (set the rotation, insert), on the
    first K frames of one arm bone's curves (4 quaternion curves), for each K
    in ``sizes``. The cost per key grows with the curve's length, so the time
    of the full length is extrapolated with the power law t = c K^p fitted
    through the two largest sizes, times the number of bones."""
    gen = importlib.import_module(ADDON + ".blender.generate")
    arms = gen.rig_arms(rig)
    rotations = gen.bone_rotations(arms, info["solution"])
    pb, mode, values = rotations[0]
    prop = "rotation_quaternion" if mode == "QUATERNION" else "rotation_euler"
    scene = bpy.context.scene
    results = []
    for k in sizes:
        remove_actions(rig)
        t0 = time.perf_counter()
        for f in range(k):
            setattr(pb, prop, values[f])
            pb.keyframe_insert(prop, frame=scene.frame_start + f, group=pb.name)
        results.append((k, k * values.shape[1], time.perf_counter() - t0))
    (k1, _n1, t1), (k2, _n2, t2) = results[-2:]
    power = math.log(t2 / t1) / math.log(k2 / k1)
    full = info["frames"]
    t_full = t2 * (full / k2) ** power * len(rotations)
    return {
        "per_key_measured": [{"frames": k, "keys": n, "seconds": t, "keys_per_s": n / t} for k, n, t in results],
        "per_key_growth_power": power,
        "per_key_extrapolated_s": t_full,
        "per_key_extrapolated_keys_per_s": info["keys"] / t_full if t_full > 0 else float("nan"),
    }


def write_bvh(path, frames, fps, rig):
    """A BVH of the rig's spine and arm joints with `frames` frames (+1: the
    importer skips the first), rotations only on the arm joints."""
    names = ["spine", "spine.001", "spine.002", "spine.003", "shoulder.L", "upper_arm.L", "forearm.L", "hand.L",
             "shoulder.R", "upper_arm.R", "forearm.R", "hand.R"]
    bones = rig.data.bones
    lines = ["HIERARCHY"]
    channels = []

    def joint(name, depth, parent_head):
        head = bones[name].head_local
        off = (head - parent_head) * 100.0 if parent_head is not None else head * 100.0
        ind = "  " * depth
        kind = "ROOT" if parent_head is None else "JOINT"
        lines.append("%s%s %s" % (ind, kind, name))
        lines.append("%s{" % ind)
        lines.append("%s  OFFSET %.4f %.4f %.4f" % (ind, off.x, off.y, off.z))
        if parent_head is None:
            lines.append("%s  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation" % ind)
            channels.extend([name] * 6)
        else:
            lines.append("%s  CHANNELS 3 Zrotation Xrotation Yrotation" % ind)
            channels.extend([name] * 3)
        kids = [c.name for c in bones[name].children if c.name in names]
        for c in kids:
            joint(c, depth + 1, head)
        if not kids:
            tail = (bones[name].tail_local - head) * 100.0
            lines.append("%s  End Site" % ind)
            lines.append("%s  {" % ind)
            lines.append("%s    OFFSET %.4f %.4f %.4f" % (ind, tail.x, tail.y, tail.z))
            lines.append("%s  }" % ind)
        lines.append("%s}" % ind)

    joint("spine", 0, None)
    n = frames + 1
    t = np.arange(n)[:, None] / fps
    values = 20.0 * np.sin(2 * np.pi * 0.5 * t + np.arange(len(channels))[None, :])
    values[:, :3] = 0.0
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\nMOTION\nFrames: %d\nFrame Time: %.8f\n" % (n, 1.0 / fps))
        np.savetxt(f, values, fmt="%.4f")
    return len(channels)


def bench_bvh(rig, frames, fps):
    import io_anim_bvh.import_bvh as import_bvh

    # Blender 3.4's importer opens with 'rU', which Python 3.11 rejects.
    import_bvh.open = lambda p, mode="r", *a, **k: builtins.open(p, mode.replace("U", ""), *a, **k)
    path = os.path.join(tempfile.mkdtemp(), "bench.bvh")
    write_bvh(path, frames, fps, rig)
    before = set(bpy.data.actions)
    t0 = time.perf_counter()
    bpy.ops.import_anim.bvh(filepath=path, target="ARMATURE", rotate_mode="NATIVE", frame_start=1,
                            use_fps_scale=False, update_scene_fps=False, update_scene_duration=False)
    seconds = time.perf_counter() - t0
    new = [a for a in bpy.data.actions if a not in before]
    keys = sum(len(fc.keyframe_points) for a in new for fc in a.fcurves)
    return {"bvh_seconds": seconds, "bvh_keys": keys, "bvh_keys_per_s": keys / seconds}


def main():
    args = parse_args()
    install_addon(args.addon_zip)
    scene, rig = setup_scene(args)
    gen, info = bench_generate(scene, rig, args.repeat)
    per_key = bench_per_key(rig, info, args.per_key_frames)
    bvh = bench_bvh(rig, gen["frames"], args.fps)
    result = dict(gen, **per_key, **bvh)
    result["blender"] = bpy.app.version_string
    result["ratio_bulk_vs_per_key"] = result["bulk_keys_per_s"] / result["per_key_extrapolated_keys_per_s"]
    result["ratio_bulk_vs_bvh"] = result["bulk_keys_per_s"] / result["bvh_keys_per_s"]
    print("BENCH " + json.dumps(result, indent=1, sort_keys=True))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
