#!/usr/bin/python3
"""Pose map embedding and query times against scikit-learn on the same frames.

    MIDIMOTION_BUILD_DIR=build /usr/bin/python3 bench/posemap/bench_posemap.py [--full]

Frames: postures of 6 arm bones. "cmu" is every frame of the shared CMU
clips (cmu_05_02, 05_03, 05_11, 60_10; skipped when ../shared/data is
absent), "synthetic" a smooth made-up dance of N frames (sums of sines per
rotation vector, 60 fps). scikit-learn runs on the flattened sign-consistent
quaternions (4 x 6 = 24 features, Euclidean), and so does our
``embed_points``: the same algorithm on the same input. ``embed_postures``
is the map the add-on builds (angle-sum distance, Isomap with 500
landmarks). Times are wall seconds, best of 3 below 3,000 frames, one run
above; both sides use every core (scikit-learn: n_jobs=-1).

Query: one 2-D point per call from Python, k = 8: our ``PoseMap.query`` and
``PoseMap.blend`` against scikit-learn's ``NearestNeighbors`` (kd-tree) and
scipy's ``cKDTree`` on the same map points, mean over 2,000 random points.
"""

import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build")), "python"))
from midimotion import _core  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402
from sklearn.manifold import Isomap, LocallyLinearEmbedding  # noqa: E402
from sklearn.neighbors import NearestNeighbors  # noqa: E402

pm = _core.posemap
BONES = ["lhumerus", "lradius", "lwrist", "rhumerus", "rradius", "rwrist"]
K = 10


def synthetic(n):
    t = np.arange(n) / 60.0
    q = np.zeros((n, 6, 4))
    for b in range(6):
        rv = np.stack([0.8 * np.sin(t * (0.5 + 0.3 * b + 0.1 * a) + a) + 0.3 * np.sin(t * (1.7 + 0.2 * a))
                       for a in range(3)], axis=1)
        ang = np.linalg.norm(rv, axis=1)
        q[:, b, 0] = np.cos(ang / 2)
        q[:, b, 1:] = rv / ang[:, None] * np.sin(ang / 2)[:, None]
    return pm.prepare_postures(q)


def cmu():
    base = os.environ.get("MIDIMOTION_SHARED_DATA") or os.path.join(os.path.dirname(REPO), "shared", "data")
    mocap = os.path.join(base, "mocap")
    if not os.path.isdir(mocap):
        return None
    quats, starts = [], []
    for asf, amc in (("cmu_05", "cmu_05_02"), ("cmu_05", "cmu_05_03"), ("cmu_05", "cmu_05_11"), ("cmu_60", "cmu_60_10")):
        clip = _core.io.read_amc(os.path.join(mocap, amc + ".amc"), _core.io.read_asf(os.path.join(mocap, asf + ".asf")))
        names = list(_core.io.armature_rest(clip.skeleton).names)
        starts.append(sum(len(q) for q in quats))
        quats.append(_core.io.pose_tracks(clip)["quaternions"][:, [names.index(b) for b in BONES]])
    return pm.prepare_postures(np.ascontiguousarray(np.concatenate(quats)), starts)


def timed(fn, reps):
    best, out = 1e9, None
    for _ in range(reps):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def emit(row):
    name, n, what, ours, ref = row
    print("| %d | %s | %s | %.3f | %s | %s |" % (n, name, what, ours, "-" if ref is None else "%.3f" % ref,
                                               "-" if ref is None else "%.1fx" % (ref / ours)), flush=True)


def embedding_rows(name, q, with_sklearn_isomap):
    n = len(q)
    x = np.ascontiguousarray(q.reshape(n, -1))
    reps = 3 if n < 3000 else 1
    rows = []
    ours, _ = timed(lambda: pm.embed_points(x, params=dict(method="lle", neighbours=K)), reps)
    ref, _ = timed(lambda: LocallyLinearEmbedding(n_neighbors=K, n_components=2, eigen_solver="arpack",
                                                  n_jobs=-1).fit_transform(x), reps)
    rows.append((name, n, "LLE (same input)", ours, ref))
    emit(rows[-1])
    if with_sklearn_isomap:
        ours, _ = timed(lambda: pm.embed_points(x, params=dict(method="isomap", neighbours=K, landmarks=0)), reps)
        ref, _ = timed(lambda: Isomap(n_neighbors=K, n_components=2, n_jobs=-1).fit_transform(x), reps)
        rows.append((name, n, "Isomap exact (same input)", ours, ref))
        emit(rows[-1])
        ours, _ = timed(lambda: pm.embed_points(x, params=dict(method="isomap", neighbours=K, landmarks=500)), reps)
        rows.append((name, n, "Isomap, ours with 500 landmarks", ours, ref))
        emit(rows[-1])
    ours, _ = timed(lambda: pm.embed_postures(q, params=dict(method="isomap", neighbours=K)), reps)
    rows.append((name, n, "add-on map: embed_postures, Isomap", ours, None))
    emit(rows[-1])
    ours, _ = timed(lambda: pm.embed_postures(q, params=dict(method="lle", neighbours=K)), reps)
    rows.append((name, n, "add-on map: embed_postures, LLE", ours, None))
    emit(rows[-1])
    return rows


def query_rows(q):
    points = pm.embed_postures(q, params=dict(neighbours=K))
    pose_map = pm.PoseMap(points, q)
    rng = np.random.default_rng(2)
    lo, hi = points.min(axis=0), points.max(axis=0)
    queries = rng.uniform(lo, hi, size=(2000, 2))
    nn = NearestNeighbors(n_neighbors=8, algorithm="kd_tree").fit(points)
    tree = cKDTree(points)

    def each(fn):
        t = time.perf_counter()
        for x, y in queries:
            fn(x, y)
        return (time.perf_counter() - t) / len(queries)

    ours_q = min(each(lambda x, y: pose_map.query(x, y, 8)) for _ in range(3))
    ours_b = min(each(lambda x, y: pose_map.blend(x, y, 8)) for _ in range(3))
    sk = min(each(lambda x, y: nn.kneighbors([[x, y]])) for _ in range(3))
    ck = min(each(lambda x, y: tree.query((x, y), 8)) for _ in range(3))
    return len(q), ours_q, ours_b, sk, ck


def main():
    full = "--full" in sys.argv
    print("| frames | set | algorithm | ours (s) | scikit-learn (s) | ours is faster by |")
    print("|---:|---|---|---:|---:|---:|", flush=True)
    real = cmu()
    if real is not None:
        embedding_rows("cmu", real, True)
    embedding_rows("synthetic", synthetic(2000), True)
    big = synthetic(20000)
    # scikit-learn's Isomap at 20,000 frames needs a 3.2 GB geodesic matrix: --full only.
    embedding_rows("synthetic", big, full)
    n, q, b, sk, ck = query_rows(big)
    print()
    print("| frames | PoseMap.query (us) | PoseMap.blend (us) | sklearn kneighbors (us) | cKDTree.query (us) |")
    print("|---:|---:|---:|---:|---:|")
    print("| %d | %.1f | %.1f | %.1f | %.1f |" % (n, q * 1e6, b * 1e6, sk * 1e6, ck * 1e6))
    print()
    print("ratios: query vs sklearn %.1fx, vs cKDTree %.1fx; blend vs sklearn kneighbors %.1fx"
          % (sk / q, ck / q, sk / b))


if __name__ == "__main__":
    main()
