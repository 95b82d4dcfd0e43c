"""Benchmark: keys an animator edits. Sparse Bezier keys (keys at the
generator's turning points and where needed, fitted handles) against the
linear key reduction, at the same tolerance, on the same generated motion.

    blender -b --factory-startup --python bench/generate/keys_bench.py -- \
        --addon-zip ZIP --model MODEL.json --song SONG.mid [--fps 30] [--tolerance 0.5] [--json OUT.json]

Run it through bench/generate/run_keys.sh (throw-away profile, model
trained on the bundled synthetic set, Claire de lune). The rig is the one
Blender's bundled Rigify generates from its Human meta-rig (its FK
controls keyed), or the Rigify-named sample rig when this Blender has no
Rigify. Both key modes run through the add-on's Generate with the same seed,
so they key the same solution; keys per curve, the largest rotation error
measured by the core on the rebuilt curves, and the error of the curves as
Blender evaluates them (F-curve evaluate at every frame) are printed.
"""

import argparse
import importlib
import json
import os
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
ADDON = "midi_motion"


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser()
    p.add_argument("--addon-zip", required=True)
    p.add_argument("--model", required=True)
    p.add_argument("--song", required=True)
    p.add_argument("--track", type=int, default=1)
    p.add_argument("--fps", type=float, default=30.0)
    p.add_argument("--tolerance", type=float, default=0.5)
    p.add_argument("--speed", default="medium")
    p.add_argument("--json")
    return p.parse_args(argv)


def build_rig():
    """The Rigify control rig, or the sample rig; returns (object, name)."""
    import addon_utils

    if addon_utils.enable("rigify", default_set=True) is not None:
        bpy.ops.object.armature_human_metarig_add()
        bpy.ops.pose.rigify_generate()
        rig = bpy.context.active_object
        for obj in list(bpy.context.scene.objects):
            if obj.name == "metarig":
                bpy.data.objects.remove(obj)
        return rig, "Rigify (Human meta-rig, generated)"
    sys.path.insert(0, os.path.join(REPO, "sample_rigs"))
    return importlib.import_module("make_rigs").build("metarig"), "sample MetarigDancer (no Rigify here)"


def setup(args):
    bpy.ops.preferences.addon_install(filepath=os.path.abspath(args.addon_zip), overwrite=True)
    bpy.ops.preferences.addon_enable(module=ADDON)
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = int(args.fps)
    scene.render.fps_base = 1.0
    scene.frame_start = 1
    rig, rig_name = build_rig()
    bpy.context.view_layer.objects.active = rig
    before = {s.name for s in scene.midimotion_songs}
    bpy.ops.midimotion.import_midi(filepath=os.path.abspath(args.song), add_sound=False)
    song = [s.name for s in scene.midimotion_songs if s.name not in before][0]
    models = importlib.import_module(ADDON + ".blender.models")
    mm = importlib.import_module(ADDON + ".midimotion")
    model = models.store_model(scene, mm._core.learn.load_model(os.path.abspath(args.model)), "bench")
    s = scene.midimotion_generate
    s.model, s.song, s.track, s.speed, s.seed, s.variations = model.name, song, args.track, args.speed, 1, 1
    s.tolerance_deg = args.tolerance
    return scene, rig, rig_name


def evaluated_error_deg(mm, action, rotations, frames):
    """Largest rotation error (degrees) of the F-curves as Blender evaluates
    them, against the every-frame solution."""
    worst = 0.0
    for pb, mode, values in rotations:
        prop = "rotation_quaternion" if mode == "QUATERNION" else "rotation_euler"
        path = pb.path_from_id(prop)
        curves = sorted((fc for fc in action.fcurves if fc.data_path == path), key=lambda fc: fc.array_index)
        got = np.array([[fc.evaluate(f) for fc in curves] for f in frames])
        if mode == "QUATERNION":
            a = values / np.linalg.norm(values, axis=1, keepdims=True)
            b = got / np.linalg.norm(got, axis=1, keepdims=True)
            err = np.degrees(2.0 * np.arccos(np.clip(np.abs(np.sum(a * b, axis=1)), 0.0, 1.0)))
        else:
            ra = mm._core.generate.euler_to_matrix(np.ascontiguousarray(values), mode)
            rb = mm._core.generate.euler_to_matrix(np.ascontiguousarray(got), mode)
            err = np.degrees(np.arccos(np.clip((np.einsum("nij,nij->n", ra, rb) - 1.0) / 2.0, -1.0, 1.0)))
        worst = max(worst, float(err.max()))
    return worst


def run_mode(scene, rig, sparse):
    gen = importlib.import_module(ADDON + ".blender.generate")
    settings = scene.midimotion_generate
    settings.sparse_keys = sparse
    settings.reduce_keys = not sparse
    if rig.animation_data:
        rig.animation_data_clear()
    result = gen.generate(bpy.context)
    info = result["actions"][0]
    action = rig.animation_data.action
    arm_paths = {pb.path_from_id(p) for pb, _m, _v in gen.bone_rotations(gen.rig_arms(rig), info["solution"])
                 for p in ("rotation_quaternion", "rotation_euler")}
    per_curve = [len(fc.keyframe_points) for fc in action.fcurves if fc.data_path in arm_paths]
    return info, action, per_curve, result["summary"]


def main():
    args = parse_args()
    scene, rig, rig_name = setup(args)
    mm = importlib.import_module(ADDON + ".midimotion")
    gen = importlib.import_module(ADDON + ".blender.generate")
    out = {"rig": rig_name, "fps": args.fps, "tolerance_deg": args.tolerance, "speed": args.speed}
    for name, sparse in (("linear_reduction", False), ("sparse_bezier", True)):
        info, action, per_curve, summary = run_mode(scene, rig, sparse)
        rotations = gen.bone_rotations(gen.rig_arms(rig), info["solution"])
        frames = scene.frame_start + np.arange(info["frames"], dtype=np.float64)
        out[name] = {"curves": len(per_curve), "keys": int(sum(per_curve)),
                     "median_keys_per_curve": float(np.median(per_curve)),
                     "min_keys_per_curve": int(min(per_curve)), "max_keys_per_curve": int(max(per_curve)),
                     "max_error_deg_core": float(info["reduce"]["max_error_deg"]),
                     "max_error_deg_blender": evaluated_error_deg(mm, action, rotations, frames),
                     "summary": summary}
        if sparse:
            out[name]["hand_error_mm"] = float(info["reduce"]["hand_mm"])
        out["frames"] = int(info["frames"])
        out["peaks"] = {k: int(len(v)) for k, v in info["peak_times_s"].items()}
    out["ratio_keys_linear_over_sparse"] = out["linear_reduction"]["keys"] / max(out["sparse_bezier"]["keys"], 1)
    text = json.dumps(out, indent=2)
    print("BENCH keys")
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text)


main()
