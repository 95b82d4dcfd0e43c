"""Measurement: does a body frame built from joint positions make two
skeletons of one CMU trial agree? (issue: the same trial read as ASF/AMC
and as its BVH conversion gave hand paths whose per-axis correlation was
0.82-0.98, the forward axis worst.)

    /usr/bin/python3 bench/mocap_import/body_frame_pair.py [BUILD_DIR] [SHARED_DATA]

Reads cmu_60_10.amc (+ cmu_60.asf) and cmu_60_10_scaled.bvh from the shared
data, and prints the per-axis correlation (x left, y up, z forward) of each
hand's path between the two:
  - "chest frame": the takes as extract_take makes them (axes fixed in the
    chest joint, take_extract.h);
  - "positions frame": axes from joint positions every frame, x from the
    right to the left shoulder, y along the spine's top segment (ASF thorax
    -> upperneck, BVH chest -> neck) made perpendicular to x, z = x cross y.
The positions frame is a prototype computed here with numpy; nothing of the
project uses it.
"""

import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def correlations(a, b):
    n = min(len(a), len(b))
    return [float(np.corrcoef(a[:n, k], b[:n, k])[0, 1]) for k in range(3)]


def positions_frame_take(clip, joints, base, neck, step):
    names = list(clip.skeleton.names)
    p = np.asarray(clip.world_positions(0, clip.frames)).reshape(clip.frames, -1, 3)
    at = lambda n: p[:, names.index(n)]
    sl, sr = at(joints["left_upper_arm"]), at(joints["right_upper_arm"])
    origin = 0.5 * (sl + sr)
    x = sl - sr
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    y = at(neck) - at(base)
    y -= np.sum(y * x, axis=1, keepdims=True) * x
    y /= np.linalg.norm(y, axis=1, keepdims=True)
    axes = np.stack([x, y, np.cross(x, y)], axis=2)
    return {side: np.einsum("fij,fi->fj", axes, at(joints[side + "_hand"]) - origin)[::step]
            for side in ("left", "right")}


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(REPO, "build")
    shared = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(REPO), "shared", "data")
    sys.path.insert(0, os.path.join(build, "python"))
    from midimotion import _core

    io = _core.io
    mocap = os.path.join(shared, "mocap")
    amc = io.read_amc(os.path.join(mocap, "cmu_60_10.amc"), os.path.join(mocap, "cmu_60.asf"))
    bvh = io.read_bvh(os.path.join(mocap, "cmu_60_10_scaled.bvh"), 0.0)
    ja = dict(io.detect_arm_joints(list(amc.skeleton.names)))
    jb = dict(io.detect_arm_joints(list(bvh.skeleton.names)))
    print("frames %d / %d at %.1f / %.1f fps" % (amc.frames, bvh.frames, amc.fps, bvh.fps))
    ta, tb = io.extract_take(amc, None, 60.0), io.extract_take(bvh, None, 60.0)
    pa = positions_frame_take(amc, ja, "thorax", "upperneck", 2)
    pb = positions_frame_take(bvh, jb, "chest", "neck", 2)
    for side in ("left", "right"):
        c = correlations(np.asarray(getattr(ta, side)), np.asarray(getattr(tb, side)))
        p = correlations(pa[side], pb[side])
        print("%-5s chest frame     x %.3f  y %.3f  z %.3f" % (side, *c))
        print("%-5s positions frame x %.3f  y %.3f  z %.3f" % (side, *p))


main()
