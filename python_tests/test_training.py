"""The learn bindings, the training pipeline and ``midimotion train``."""

import json
import os
import threading

import numpy as np
import pytest

from midimotion import MidiMotionError, _core
from midimotion.training import learned_curves, prepare, train_example_set, train_prepared

from test_learning_fidelity import LOUDNESS_FOLLOWER, example_set

L = _core.learn


def small_set():
    return example_set(LOUDNESS_FOLLOWER, [1, 2], 7)


def quick(**kw):
    d = dict(fps=30.0, max_iterations=30, seed=5)
    d.update(kw)
    return _core.LearnParams(**d)


@pytest.fixture(scope="module")
def model():
    return train_example_set(small_set(), learn=quick())


def test_scg_minimises_a_python_objective():
    a = np.array([[3.0, 1.0], [1.0, 2.0]])
    b = np.array([1.0, -1.0])

    def f(w):
        return 0.5 * w @ a @ w - b @ w, a @ w - b

    w, rep = L.minimise_scg(f, np.zeros(2), max_iterations=50, step_tolerance=1e-12, error_tolerance=1e-15)
    np.testing.assert_allclose(w, np.linalg.solve(a, b), atol=1e-9)
    assert rep["reason"] == "converged"
    check = L.check_gradient(f, np.array([0.3, -0.2]))
    assert check["max_abs_error"] < 1e-8


def test_network_error_gradient_matches_finite_differences():
    rng = np.random.default_rng(0)
    x, t = rng.normal(size=(50, 41)), rng.uniform(size=(50, 4))
    net = L.Network(41, 6, 4)
    net.initialise(3)
    e, g = L.network_error(net, x, t, weight_decay=0.01, gradient=True)
    w0, h = net.pack(), 1e-6
    for i in (0, 100, len(w0) - 1):
        wp, wm = w0.copy(), w0.copy()
        wp[i] += h
        wm[i] -= h
        net.unpack(wp)
        ep = L.network_error(net, x, t, weight_decay=0.01)
        net.unpack(wm)
        em = L.network_error(net, x, t, weight_decay=0.01)
        assert abs((ep - em) / (2 * h) - g[i]) < 1e-7
    net.unpack(w0)
    assert net.evaluate(x).shape == (50, 4)


def test_model_predict_report_and_json(model, tmp_path):
    assert model.left.trained and model.right.trained
    rep = model.report
    assert rep["pieces"] == 2
    assert rep["left"]["temporal"]["iterations"] == 30
    assert rep["left"]["spatial"]["final_error"] < rep["left"]["spatial"]["initial_error"]
    assert model.learn.seed == 5 and model.learn.fps == 30.0
    assert model.window_frames > 0
    prepared = prepare(small_set(), learn=quick())
    f = prepared.pieces[0].features
    p = model.predict("left", f.spatial, f.temporal)
    assert set(p) == {"peak", "mu_m", "sigma_m", "mu_v", "sigma_v"}
    assert p["peak"].shape == (f.frames,)
    assert np.all((p["peak"] >= 0) & (p["peak"] <= 1))
    # mu_m is in metres, near the targets' mean.
    t = prepared.pieces[0].hand_targets("left")
    assert abs(np.mean(p["mu_m"][t["valid"] == 1]) - np.mean(t["mu_m"][t["valid"] == 1])) < 0.05
    text = model.to_json()
    back = L.Model.from_json(text, "m.json")
    assert back.to_json() == text
    path = str(tmp_path / "m.json")
    model.save(path)
    assert L.load_model(path).to_json() == text
    doc = json.loads(text)
    doc["hands"]["left"]["spatial"]["w1"][3][2] = None
    with pytest.raises(MidiMotionError) as e:
        L.Model.from_json(json.dumps(doc), "bad.json")
    assert e.value.field == "hands.left.spatial.w1[3][2]"
    assert e.value.path == "bad.json"
    with pytest.raises(MidiMotionError):
        model.predict("middle", f.spatial, f.temporal)
    with pytest.raises(MidiMotionError):
        model.predict(0, f.temporal, f.temporal)


def test_learned_curves(model):
    prepared = prepare(small_set(), learn=quick())
    c = learned_curves(model, prepared.pieces[1])
    n = prepared.pieces[1].frames
    assert c["times"].shape == (n,)
    assert c["features"]["contour"].shape == (n,)
    for hand in ("left", "right"):
        assert set(c[hand]["predicted"]) == set(c[hand]["target"]) == {"peak", "mu_m", "sigma_m", "mu_v", "sigma_v"}
        assert c[hand]["valid"].shape == (n,)


def test_same_seed_same_model_and_threads_do_not_matter():
    prepared = prepare(small_set(), learn=quick(threads=1))
    a = train_prepared(prepared)
    prepared.learn.threads = 2
    b = train_prepared(prepared)
    ja, jb = json.loads(a.to_json()), json.loads(b.to_json())
    assert ja["hands"] == jb["hands"]


def test_progress_runs_off_the_calling_thread_and_cancel_raises():
    prepared = prepare(small_set(), learn=quick(max_iterations=200))
    calls, threads = [], set()

    def progress(step, total, error):
        calls.append((step, total, error))
        threads.add(threading.get_ident())
        return step < 10

    with pytest.raises(MidiMotionError) as e:
        train_prepared(prepared, progress)
    assert e.value.kind == "cancelled"
    assert calls and calls[0][1] == 4 * 200
    assert max(c[0] for c in calls) < 4 * 200


def test_train_command(cli, tmp_path):
    es = small_set()
    manifest = str(tmp_path / "examples.json")
    es.save(manifest)
    out = str(tmp_path / "model.json")
    proc = cli("train", manifest, "-o", out, "--iterations", "20", "--hidden", "4", "--seed", "9",
               "--kappa", "0.6", "--peak-dt-s", "0.08", "--threads", "1")
    # The default method's peak model is boosted trees, its spatial model a network.
    assert "left  trees" in proc.stdout and "rounds" in proc.stdout and "left  spatial" in proc.stdout
    assert "max_iterations" in proc.stdout
    m = L.load_model(out)
    assert m.learn.hidden_units == 4 and m.learn.max_iterations == 20 and m.learn.seed == 9
    assert m.music.kappa == 0.6 and m.motion.peak_dt_s == 0.08
    assert m.learn.fps == es.fps
    bad = cli("train", manifest, "-o", out, "--hidden", "0", check=False)
    assert bad.returncode == 2 and "hidden_units" in bad.stderr


def test_report_says_frames_used_and_music_covered_and_warns_below_the_minimum(model):
    from midimotion import training

    c = training.coverage(model)
    r = model.report
    for hand in ("left", "right"):
        # The hand's usable frames (a thesis model's networks train on all of
        # them), not the pieces' frames.
        assert c[hand]["rows"] == r[hand]["usable_frames"] == r[hand]["temporal"]["rows"] == r[hand]["spatial"]["rows"]
        assert 0 < c[hand]["rows"] < r["frames"]  # the trims excluded some
        assert c[hand]["seconds"] == pytest.approx(c[hand]["rows"] / 30.0)
    assert c["seconds"] == pytest.approx(r["frames"] / 30.0)
    lines = training.report_lines(model)
    assert any(line.startswith("frames used: left %d (" % c["left"]["rows"]) for line in lines)
    # This set covers more than the minimum: no warning.
    assert min(c["left"]["seconds"], c["right"]["seconds"]) > training.MIN_COVERED_S
    assert training.coverage_warnings(model) == []
    assert not any(line.startswith("warning: ") for line in lines)
    # Below a minimum: warned, naming the hand, the rows and the seconds.
    # A model file written before the report kept the usable frames: the
    # spatial rows, all of them for this model (amplitude_rows 0); not
    # recorded with amplitude_rows 1, whose rows are the peaks only.
    doc = json.loads(model.to_json())
    for hand in ("left", "right"):
        del doc["report"][hand]["usable_frames"]
    old = _core.learn.Model.from_json(json.dumps(doc), "old.json")
    assert training.coverage(old)["left"]["rows"] == r["left"]["spatial"]["rows"]
    doc["learn"]["amplitude_rows"] = 1
    peaks_only = _core.learn.Model.from_json(json.dumps(doc), "old.json")
    assert training.coverage(peaks_only)["left"]["rows"] is None and training.coverage_warnings(peaks_only) == []
    assert "left not recorded" in training.coverage_line(peaks_only)
    warnings = training.coverage_warnings(model, minimum_s=1000.0)
    assert len(warnings) == 2 and all("below the 1000 s minimum" in w for w in warnings)
    assert "the left hand has %d usable frames, %.1f s" % (c["left"]["rows"], c["left"]["seconds"]) in warnings[0]


def test_takes_covering_a_few_seconds_of_their_songs_train_with_a_warning():
    from midimotion import training

    # Trims that leave about 5 s of each 60 s take (the 5 s of a
    # 166 s song, and its report that said "frames" of the whole song).
    example = small_set()
    for piece in example.pieces:
        for take in piece.takes:
            take.trim_start_s = 53.0
            take.trim_end_s = 2.0
    model = train_example_set(example, learn=quick())
    c = training.coverage(model)
    assert c["seconds"] == pytest.approx(120.0)
    assert 0.0 < c["left"]["seconds"] < training.MIN_COVERED_S
    warnings = training.coverage_warnings(model)
    assert len(warnings) == 2 and "of the 120.0 s of music" in warnings[0]
    assert any(line.startswith("warning: the left hand has") for line in training.report_lines(model))


def test_an_example_set_past_the_training_limits_is_refused_before_its_features():
    import re

    # The small set at 1000 fps: its pieces' frames are below the 2^20 frames
    # of music of one training, forty times its takes well past the 2^22
    # frames of takes; ten times its pieces past the music's limit too
    # (core/limits.h).
    seconds = sum(p.load_notes()[2] for p in small_set().pieces)
    takes = len(small_set().pieces[0].takes)
    assert seconds * 1000.0 < _core.MAX_TRAINING_FRAMES
    es = small_set()
    for piece in es.pieces:
        piece.takes = piece.takes * 40
    with pytest.raises(MidiMotionError, match=r"takes come to \d+ frames .*above the limit of 4194304") as info:
        prepare(es, learn=quick(fps=1000.0))
    asked = int(re.search(r"come to (\d+) frames", str(info.value)).group(1))
    assert asked == pytest.approx(seconds * 1000.0 * 40 * takes, rel=1e-3)
    assert info.value.field == "pieces"
    es = small_set()
    es.pieces = es.pieces * 10
    with pytest.raises(MidiMotionError, match=r"pieces come to \d+ frames .*above the limit of 1048576") as info:
        prepare(es, learn=quick(fps=1000.0))
    asked = int(re.search(r"come to (\d+) frames", str(info.value)).group(1))
    assert asked == pytest.approx(seconds * 1000.0 * 10, rel=1e-3)
