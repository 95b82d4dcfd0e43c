"""Mocap import into Blender: our importers against Blender's bundled BVH importer.

    blender -b --factory-startup --python bench/mocap_import/bench_import.py -- \
        BUILD_DIR CLIP.bvh [SKELETON.asf MOTION.amc]

Installs the add-on zip of BUILD_DIR into a throw-away profile (run with
BLENDER_USER_CONFIG / BLENDER_USER_SCRIPTS set to empty folders), then times,
each from an empty file: File > Import > BVH (MIDI Motion), Blender's bundled
BVH importer on the same file (its 'rU' open mode shimmed for Python 3.11),
File > Import > Acclaim ASF/AMC, and turning the imported Action into a take.
Prints wall seconds and keys written.
"""

import importlib
import os
import sys
import time

import bpy


def keys(obj):
    action = obj.animation_data.action
    if hasattr(action, "fcurves"):
        return sum(len(fc.keyframe_points) for fc in action.fcurves)
    return -1  # 5.x: counted through the channelbags by the importer's report


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    build, bvh = args[0], args[1]
    zips = sorted(f for f in os.listdir(build) if f.startswith("midi_motion-") and f.endswith("-addon.zip"))
    bpy.ops.preferences.addon_install(filepath=os.path.join(build, zips[-1]), overwrite=True)
    bpy.ops.preferences.addon_enable(module="midi_motion")

    bpy.ops.wm.read_homefile(use_empty=True)
    t = time.perf_counter()
    bpy.ops.midimotion.import_bvh(filepath=bvh)
    ours = time.perf_counter() - t
    print("BVH (MIDI Motion): %.3f s, %d keys" % (ours, keys(bpy.context.active_object)))

    module = importlib.import_module("io_anim_bvh.import_bvh")
    real_open = open
    module.open = lambda f, mode="r", *a, **k: real_open(f, mode.replace("U", ""), *a, **k)
    bpy.ops.wm.read_homefile(use_empty=True)
    t = time.perf_counter()
    bpy.ops.import_anim.bvh(filepath=bvh, update_scene_fps=True, update_scene_duration=True)
    theirs = time.perf_counter() - t
    print("BVH (bundled):     %.3f s, %d keys" % (theirs, keys(bpy.context.active_object)))
    print("ratio bundled / ours: %.1fx" % (theirs / ours))

    if len(args) >= 4:
        asf, amc = args[2], args[3]
        bpy.ops.wm.read_homefile(use_empty=True)
        t = time.perf_counter()
        bpy.ops.midimotion.import_asf_amc(directory=os.path.dirname(amc), files=[
            {"name": os.path.basename(asf)}, {"name": os.path.basename(amc)}])
        print("ASF/AMC (MIDI Motion): %.3f s, %d keys" % (time.perf_counter() - t, keys(bpy.context.active_object)))
        armature_io = importlib.import_module("midi_motion.blender.armature_io")
        t = time.perf_counter()
        take = armature_io.take_from_action(bpy.context.scene, bpy.context.active_object)
        dt = time.perf_counter() - t
        print("Action -> take: %d frames in %.3f s (%.0f frames/s)" % (take.frames, dt, take.frames / dt))


main()
