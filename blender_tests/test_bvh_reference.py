"""Our BVH reader's joint world positions against Blender's own bundled BVH
importer (io_anim_bvh), for every BVH file of ../shared/data/mocap.

Blender's importer is run as its operator runs it by default: axis_forward
'-Z', axis_up 'Y', global_scale 1. Its global matrix (axis_conversion from
-Z forward / Y up to Blender's Y forward / Z up) maps a file point (x, y, z)
to (x, -z, y) and becomes the armature object's world matrix, so a pose
bone's world head is matrix_world @ head; ours is A @ p with the same A.
Bones are the BVH joints (end sites become tails, not bones), named as in the
file. BVH frame k is Blender frame 1 + k (frame_start 1).

Blender 3.4's importer opens files with mode 'rU', which Python 3.11 refuses:
the test replaces `open` inside that module for the call only.

Every frame of every file is compared (about 6 s in all here).

Tolerance: 1e-4 in the importer's units plus 8 single-precision steps of the
largest coordinate, because Blender stores and evaluates poses in float32:
for a figure in centimetres that walks 6 m (coordinates near 600) one float32
step is 6e-5, and the measured worst differences are 1.1e-4 to 1.4e-4 there,
1e-5 or less for the metre- and CMU-unit files.
"""

import builtins
import glob
import os

import bpy
import numpy as np
import pytest

EPS32 = 2.0 ** -23
A = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])


def _open_without_u(path, mode="r", *args, **kwargs):
    return builtins.open(path, mode.replace("U", ""), *args, **kwargs)


def _blender_import(path):
    import addon_utils

    addon_utils.enable("io_anim_bvh", default_set=True)
    from bpy_extras.io_utils import axis_conversion
    from io_anim_bvh import import_bvh

    import_bvh.open = _open_without_u
    try:
        import_bvh.load(bpy.context, path, target="ARMATURE", rotate_mode="NATIVE", global_scale=1.0,
                        frame_start=1, global_matrix=axis_conversion(from_forward="-Z", from_up="Y").to_4x4(),
                        use_fps_scale=False, report=lambda *a: None)
    finally:
        del import_bvh.open
    arm = [o for o in bpy.context.scene.objects if o.type == "ARMATURE"]
    assert len(arm) == 1
    return arm[0]


def _files(shared_data):
    path = os.path.join(shared_data, "mocap")
    if not os.path.isdir(path):
        pytest.skip("no mocap folder in the shared data")
    files = sorted(glob.glob(os.path.join(path, "*.bvh")))
    assert files
    return files


def test_world_positions_equal_blenders_importer(mm, shared_data):
    io = mm._core.io
    for path in _files(shared_data):
        bpy.ops.wm.read_homefile(use_empty=True)
        clip = io.read_bvh(path, 1.0)
        ours = clip.world_positions()  # (frames, joints, 3), file units
        names = clip.skeleton.names
        joints = [j for j, e in enumerate(clip.skeleton.end_sites) if not e]
        arm = _blender_import(path)
        bones = arm.pose.bones
        assert len(bones) == len(joints), path
        order = [bones.find(names[j].replace(" ", "_")) for j in joints]
        assert min(order) >= 0, (path, [names[j] for j, o in zip(joints, order) if o < 0])
        world = np.array(arm.matrix_world)
        frames = range(clip.frames)
        heads = np.empty(len(bones) * 3)
        scene = bpy.context.scene
        worst = 0.0
        for f in frames:
            scene.frame_set(int(f) + 1)
            bones.foreach_get("head", heads)
            theirs = heads.reshape(-1, 3)[order] @ world[:3, :3].T + world[:3, 3]
            mine = ours[f, joints] @ A.T
            worst = max(worst, float(np.abs(theirs - mine).max()))
        largest = float(np.abs(ours).max())
        tolerance = 1e-4 + 8 * EPS32 * largest
        assert worst <= tolerance, (os.path.basename(path), worst, tolerance)
        print("%s: %d frames compared, max difference %.2e (tolerance %.2e)"
              % (os.path.basename(path), len(frames), worst, tolerance))
