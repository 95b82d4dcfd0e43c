"""Feature extraction and training benchmark (issue 4), with numpy/scipy peers.

Measures, in one run on one machine:
  1. one error+gradient evaluation of the 41-6-4 network on 130k rows, native
     (bench_train_native) and numpy, against the memory-bandwidth bound (one
     streaming read of the 130k x 41 inputs);
  2. 200 SCG iterations of one network on 130k rows (native);
  3. features + motion analysis and training of all four networks on the
     bundled SYNTHETIC example set and on a large SYNTHETIC one (3 pieces x 4
     takes x 3.5 min at 60 fps, made here with the reference performer, not
     stored);
  4. time to reach the same error on the large set's spatial network: native
     SCG (200 iterations) vs scipy.optimize.minimize CG and L-BFGS-B with an
     analytic numpy gradient, same data, same initial weights.
Times are CPU seconds of this process (all its threads), because the
machine may be shared; wall seconds are printed too.

usage: bench_train.py [--build BUILD_DIR] [--quick]
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def clock():
    return time.process_time(), time.perf_counter()


def since(t0):
    c, w = clock()
    return c - t0[0], w - t0[1]


# ---- the network in numpy (same layout and error as the native one) --------

def unpack(w, nin, nh, nout):
    k = 0
    w1 = w[k:k + nin * nh].reshape(nin, nh); k += nin * nh
    b1 = w[k:k + nh]; k += nh
    w2 = w[k:k + nh * nout].reshape(nh, nout); k += nh * nout
    b2 = w[k:k + nout]
    return w1, b1, w2, b2


def entropy(t):
    with np.errstate(divide="ignore", invalid="ignore"):
        h = -(np.where(t > 0, t * np.log(t), 0.0) + np.where(t < 1, (1 - t) * np.log1p(-t), 0.0))
    return float(h.sum()) / t.shape[0]


def numpy_objective(x, t, nh):
    nin, nout, n = x.shape[1], t.shape[1], x.shape[0]
    h_t = entropy(t)

    def f(w):
        w1, b1, w2, b2 = unpack(w, nin, nh, nout)
        z = np.tanh(x @ w1 + b1)
        a = z @ w2 + b2
        loss = np.logaddexp(0.0, a) - t * a
        y = 1.0 / (1.0 + np.exp(-a))
        d2 = (y - t) / n
        d1 = (d2 @ w2.T) * (1.0 - z * z)
        g = np.concatenate([(x.T @ d1).ravel(), d1.sum(0), (z.T @ d2).ravel(), d2.sum(0)])
        return float(loss.sum()) / n - h_t, g

    return f


# ---- example sets ------------------------------------------------------------

def bundled_manifest(tmp):
    path = os.path.join(REPO, "examples", "synthetic", "examples.json")
    if os.path.exists(path):
        return path
    out = os.path.join(tmp, "synthetic")
    subprocess.run([sys.executable, os.path.join(REPO, "examples", "make_synthetic.py"), "--out", out],
                   check=True, capture_output=True)
    return os.path.join(out, "examples.json")


def _smf(pitches, velocities):
    import struct

    ev = bytearray(b"\x00\xff\x51\x03\x07\xa1\x20\x00\xc0\x00")
    for p, v in zip(pitches, velocities):
        ev += bytes((0x00, 0x90, int(p), int(v))) + bytes((0x81, 0x70, 0x80, int(p), 0x40))
    ev += b"\x00\xff\x2f\x00"
    return b"MThd" + struct.pack(">IHHH", 6, 0, 1, 480) + b"MTrk" + struct.pack(">I", len(ev)) + bytes(ev)


def make_large_set(mm, minutes, pieces=3, takes=4, fps=60.0):
    ex = mm.examples
    rng = np.random.default_rng(2026)
    out = ex.ExampleSet(fps=fps)
    for k in range(pieces):
        n = int(minutes * 60 / 0.25)
        steps = rng.choice([-2, -1, -1, 1, 1, 2, 7, -7], size=n)
        pitch = 48 + np.abs((np.cumsum(steps) + 18) % 72 - 36)
        vel = np.where(rng.uniform(size=n) < 0.15, 112, rng.integers(35, 60, size=n))
        piece = ex.Piece("large %d" % k, _smf(pitch, vel), track=0)
        notes, program, _d = piece.load_notes()
        for s in range(takes):
            take = mm._core.motion.perform(notes, program, None, 100 * k + s, fps, -1, 1.0 + 0.2 * s)
            piece.takes.append(ex.TakeRef(take=take, offset_s=1.0 + 0.2 * s))
        out.pieces.append(piece)
    return out


def train_set(mm, example_set, iterations):
    learn = mm._core.LearnParams(fps=example_set.fps, max_iterations=iterations, threads=0)
    t0 = clock()
    prepared = mm.training.prepare(example_set, learn=learn)
    t_prep = since(t0)
    t0 = clock()
    model = mm.training.train_prepared(prepared)
    t_train = since(t0)
    frames = sum(p.frames for p in prepared.pieces)
    take_frames = sum(t.load(example_set.fps).frames for p in example_set.pieces for t in p.takes)
    return prepared, model, {"pieces": len(prepared.pieces), "piece_frames": frames, "take_frames": take_frames,
                             "rows": model.report["left"]["spatial"]["rows"],
                             "prepare_cpu_s": t_prep[0], "prepare_wall_s": t_prep[1],
                             "train_cpu_s": t_train[0], "train_wall_s": t_train[1]}


def spatial_data(prepared, hand="left"):
    """The spatial network's training set as the native trainer builds it."""
    xs, ys = [], []
    for p in prepared.pieces:
        t = p.hand_targets(hand)
        m = t["valid"] == 1
        xs.append(np.asarray(p.features.spatial)[m])
        ys.append(np.stack([t[q][m] for q in ("mu_m", "sigma_m", "mu_v", "sigma_v")], axis=1))
    x, y = np.concatenate(xs), np.concatenate(ys)
    sd = x.std(0)
    sd[~(sd > 1e-12 * np.maximum(1.0, np.abs(x.mean(0))))] = 1.0
    x = (x - x.mean(0)) / sd
    mx = np.abs(y).max(0)
    scale = np.where(mx > 0, 1.25 * mx, 1.0)
    return np.ascontiguousarray(x), np.clip(y / scale, 0.0, 1.0)


def race(mm, x, t, iterations, time_cap):
    """Native SCG for `iterations`, then scipy CG and L-BFGS-B until they reach its error."""
    from scipy.optimize import minimize

    L = mm._core.learn
    net = L.Network(x.shape[1], 6, t.shape[1])
    net.initialise(1)
    w0 = net.pack()
    t0 = clock()
    _trained, rep = L.train_network(net, x, t, max_iterations=iterations, step_tolerance=0.0, error_tolerance=0.0)
    ours = since(t0)
    target = rep["final_error"]
    out = {"rows": int(x.shape[0]), "native_scg": {"iterations": rep["iterations"], "error": target,
                                                   "cpu_s": ours[0], "wall_s": ours[1]}}
    f = numpy_objective(x, t, 6)
    for method in ("CG", "L-BFGS-B"):
        state = {"t0": clock(), "reached": None, "best": math.inf, "evals": 0}

        class Done(Exception):
            pass

        def fun(w):
            e, g = f(w)
            state["evals"] += 1
            state["best"] = min(state["best"], e)
            el = since(state["t0"])
            if e <= target and state["reached"] is None:
                state["reached"] = el
                raise Done()
            if el[0] > time_cap:
                raise Done()
            return e, g

        try:
            minimize(fun, w0.copy(), jac=True, method=method,
                     options={"maxiter": 100000, "gtol": 0.0} if method == "CG" else
                     {"maxiter": 100000, "maxfun": 1000000, "ftol": 0.0, "gtol": 0.0})
        except Done:
            pass
        r = state["reached"]
        out[method] = {"evaluations": state["evals"], "best_error": state["best"],
                       "cpu_s": r[0] if r else None, "wall_s": r[1] if r else None,
                       "ratio_cpu": (r[0] / ours[0]) if r else None,
                       "reached": r is not None, "cap_cpu_s": time_cap}
    return out


def numpy_eval(rows=130000, repeats=10):
    rng = np.random.default_rng(0)
    x = rng.standard_normal((rows, 41))
    t = rng.uniform(size=(rows, 4))
    f = numpy_objective(x, t, 6)
    w = rng.standard_normal(42 * 6 + 7 * 4) * 0.3
    best_c, best_w = math.inf, math.inf
    for _ in range(repeats):
        t0 = clock()
        f(w)
        c, wl = since(t0)
        best_c, best_w = min(best_c, c), min(best_w, wl)
    return {"rows": rows, "cpu_ms": 1e3 * best_c, "wall_ms": 1e3 * best_w}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build")))
    ap.add_argument("--quick", action="store_true", help="small sizes (a smoke test)")
    ap.add_argument("--minutes", type=float, default=3.5)
    ap.add_argument("--iterations", type=int, default=200)
    ap.add_argument("--time-cap", type=float, default=60.0, help="CPU seconds per scipy method")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args(argv)
    sys.path.insert(0, os.path.join(args.build, "python"))
    import midimotion as mm
    import midimotion.examples  # noqa: F401
    import midimotion.training  # noqa: F401

    res = {"numpy_blas": blas_name()}
    rows = 20000 if args.quick else 130000
    native = subprocess.run([os.path.join(args.build, "bench", "train", "bench_train_native"), str(rows),
                             str(args.iterations), "20"], check=True, capture_output=True, text=True)
    res["native_eval"] = json.loads(native.stdout)
    res["numpy_eval"] = numpy_eval(rows)
    with tempfile.TemporaryDirectory() as tmp:
        bundled = mm.examples.ExampleSet.load(bundled_manifest(tmp))
        _p, _m, res["bundled"] = train_set(mm, bundled, 300)
    large = make_large_set(mm, 0.5 if args.quick else args.minutes)
    prepared, _m, res["large"] = train_set(mm, large, 300)
    x, t = spatial_data(prepared)
    res["race"] = race(mm, x, t, args.iterations, args.time_cap)
    text = json.dumps(res, indent=1)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    return 0


def blas_name():
    """The BLAS library numpy has actually loaded (from this process's maps)."""
    a = np.ones((64, 64))
    a @ a
    try:
        with open("/proc/self/maps") as f:
            libs = sorted({line.split()[-1] for line in f if "blas" in line.lower()})
    except OSError:
        return "unknown"
    env = {k: os.environ[k] for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS")
           if k in os.environ}
    return {"libraries": libs, "env": env}


if __name__ == "__main__":
    sys.exit(main())
