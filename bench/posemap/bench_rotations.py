"""The core's rotation conversions (what the pose map reads and poses bones
with) against Blender's mathutils, per frame in Python, as the add-on did
before; run inside Blender:

    MIDIMOTION_BUILD_DIR=build blender -b --factory-startup --python bench/posemap/bench_rotations.py

20,000 frames of one bone per mode; wall milliseconds, best of 3, the same
process and the same inputs for both.
"""

import os
import sys
import time

import mathutils
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build")), "python"))
from midimotion import _core  # noqa: E402

FRAMES = 20000


def best(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * min(times)


def mathutils_to_euler(quats, mode):
    prev, out = None, []
    for q in quats:
        e = mathutils.Quaternion(q).to_euler(mode, prev) if prev is not None else mathutils.Quaternion(q).to_euler(mode)
        out.append(tuple(e))
        prev = e
    return out


def main():
    rng = np.random.default_rng(1)
    euler = rng.uniform(-3.0, 3.0, (FRAMES, 3))
    axis_angle = np.column_stack([rng.uniform(-3, 3, FRAMES), rng.normal(size=(FRAMES, 3))])
    quats = _core.rotations_to_quaternions(euler, "XYZ")
    rows = [
        ("Euler XYZ to quaternions",
         lambda: [tuple(mathutils.Euler(v, "XYZ").to_quaternion()) for v in euler],
         lambda: _core.rotations_to_quaternions(euler, "XYZ")),
        ("axis-angle to quaternions",
         lambda: [tuple(mathutils.Quaternion(v[1:], v[0])) for v in axis_angle],
         lambda: _core.rotations_to_quaternions(axis_angle, "AXIS_ANGLE")),
        ("quaternions to continuous Euler XYZ",
         lambda: mathutils_to_euler(quats, "XYZ"),
         lambda: _core.quaternions_to_rotations(quats, "XYZ")),
    ]
    print("| conversion, %d frames | mathutils (ms) | core (ms) | core is faster by |" % FRAMES)
    print("|---|---:|---:|---:|")
    for name, peer, ours in rows:
        a, b = best(peer), best(ours)
        print("| %s | %.1f | %.2f | %.0fx |" % (name, a, b, a / b))


main()
