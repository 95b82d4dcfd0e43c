#!/usr/bin/python3
"""Fidelity benchmark (issue 10): end-to-end generated motion against a
family of reference performers on real MIDI pieces the model has not seen.

    MIDIMOTION_BUILD_DIR=build /usr/bin/python3 bench/fidelity/bench_fidelity.py [--quick] [--stages]

Every method of one run sees the same takes and pieces. ``--stages`` adds
the rows that locate each stage's loss (target curves instead of the
networks' predictions, with and without trimming). Prints a Markdown table;
see fidelity.py for what is scored and how it is normalised.
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build")), "python"))
sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

import fidelity as fb  # noqa: E402
from midimotion import _core  # noqa: E402
from midimotion.generation import generate  # noqa: E402
from midimotion.training import (DEFAULT_PRESET as DEFAULT_PRESET_NAME, PRESET_CODES, held_out, prepare,  # noqa: E402
                                 preset_params, select_weight_decay, train_prepared)

HANDS = fb.HANDS


def onset_times(notes, min_gap=0.22):
    on = np.sort(np.asarray(notes.onset_s))
    out = []
    for t in on:
        if not out or t - out[-1] >= min_gap:
            out.append(t)
    return np.asarray(out)


# The preset whose generator the baselines and the target-curve rows use
# (the default one), whatever the first method of the run is.
DEFAULT_PRESET = PRESET_CODES[DEFAULT_PRESET_NAME]


def curve_motion(model, hand, peak, mu_m, mu_v, seed, params=None, no_trim=False, sigma_m=None, sigma_v=None,
                 preset=None):
    """One hand's motion from given curves through the native generator, its
    "as the model" settings resolved for `preset` (None: the model's)."""
    hm = model.hand(hand)
    p = _core.GenerateParams() if params is None else params
    p = _core.generate.params_for_preset(p, int(model.learn.preset) if preset is None else preset)
    p.seed = seed
    z = np.zeros_like(peak)
    big = 1e6 if no_trim else None
    out = _core.generate.generate_hand(
        peak, mu_m, z if sigma_m is None else sigma_m, mu_v, z if sigma_v is None else sigma_v,
        curve_fps=fb.FPS, hand=HANDS.index(hand), params=p,
        # A hand whose examples never moved has no limits (0): the baselines then use
        # the generator's defaults.
        v_max=big or (hm.v_max if hm.v_max > 0 else 1.0), a_max=big or (hm.a_max if hm.a_max > 0 else 10.0),
        arm_length=hm.arm_length, centre=hm.centre, depth_mean_rad=hm.depth_mean_rad, depth_sd_rad=hm.depth_sd_rad)
    return out


def humps_at(times, frames):
    """A peak(t) of height 1 on the frames within +-0.1 s of each time's
    nearest frame (as the targets mark a peak on a frame: one peak's mass)."""
    c = np.zeros(frames)
    half = int(_core.generate.target_peak_half_width(fb.TOL_S, fb.FPS))
    for x in times:
        f = int(np.floor(x * fb.FPS + 0.5))  # halves up, as learn::onset_frames
        c[max(0, f - half):max(0, min(frames, f + half + 1))] = 1.0
    return c


def score_motion(truth, hands_positions, rng):
    """Score a generated two-hand motion end to end (peaks found by motion analysis)."""
    n = min(truth.frames, len(hands_positions["left"]))
    take = _core.Take(fb.FPS, np.ascontiguousarray(hands_positions["left"][:n]),
                      np.ascontiguousarray(hands_positions["right"][:n]))
    total = fb.Tally()
    total.add(truth.score_motion(take, rng))
    return total


# The trained methods: a preset of midimotion.training plus parameter
# overrides per stage (music, learn, generate). "thesis", "fidelity" and
# "causal" are the presets exactly as the CLI and the add-on train them;
# "live" methods are danced as Live Dance dances (the causal generator fed
# note by note, _core.generate.causal_run), the others by generate().
METHODS = {
    "thesis": {"preset": "thesis"},
    "fidelity": {"preset": "fidelity"},
    "causal": {"preset": "causal", "live": True},
}
# The steps from one to the other (--variants), to measure each change's gain.
VARIANTS = {
    "thesis + rate peaks": {"preset": "thesis", "generate": {"peak_sampling": 1}},
    "thesis + cues": {"preset": "thesis", "music": {"note_cues": 1}},
    "thesis + cues + decay 0.01": {"preset": "thesis", "music": {"note_cues": 1}, "learn": {"weight_decay": 0.01}},
    "thesis + cues + decay + rate peaks": {"preset": "thesis", "music": {"note_cues": 1},
                                           "learn": {"weight_decay": 0.01}, "generate": {"peak_sampling": 1}},
    # The peak model's steps: a network on every frame (fidelity before them), a
    # network at onset groups, trees on every frame; the preset is trees at onset groups
    # (one stage in each of these: the second stage, peak_context, needs trees at onsets,
    # and peak_targets needs onsets).
    "fidelity, peak network every frame": {"preset": "fidelity", "learn": {
        "peak_rows": 0, "peak_model": 0, "peak_targets": 0, "peak_context": 0}},
    "fidelity, peak network at onsets": {"preset": "fidelity", "learn": {"peak_model": 0, "peak_context": 0}},
    "fidelity, peak trees every frame": {"preset": "fidelity", "learn": {
        "peak_rows": 0, "peak_targets": 0, "peak_context": 0}},
    "fidelity, no metric cues": {"preset": "fidelity", "music": {"metric_cues": 0}},
    "fidelity, no pedal cues": {"preset": "fidelity", "music": {"pedal_cues": 0}},
    "fidelity, peak targets at frames": {"preset": "fidelity", "learn": {"peak_targets": 0, "peak_context": 0}},
    "fidelity, no peak context": {"preset": "fidelity", "learn": {"peak_context": 0}},
    "fidelity, decay 0.003": {"preset": "fidelity", "learn": {"weight_decay": 0.003}},
    "fidelity, decay 0.03": {"preset": "fidelity", "learn": {"weight_decay": 0.03}},
    "fidelity, 10 hidden": {"preset": "fidelity", "learn": {"hidden_units": 10}},
    "fidelity, trees depth 4": {"preset": "fidelity", "learn": {"tree_depth": 4}},
    "fidelity, trees 400 rounds": {"preset": "fidelity", "learn": {"tree_rounds": 400}},
    "fidelity, trees leaves of 5": {"preset": "fidelity", "learn": {"tree_min_leaf": 5}},
    "fidelity, trees shrinkage 0.1": {"preset": "fidelity", "learn": {"tree_shrinkage": 0.1}},
    # Fast is the default now (kept for the commands of the README's older sections).
    "fidelity, speed fast": {"preset": "fidelity", "generate": {"speed": 0}},
    "fidelity, speed medium": {"preset": "fidelity", "generate": {"speed": 1}},
    "fidelity, speed medium, amplitude windows S": {"preset": "fidelity", "motion": {"hump_windows": 0},
                                                    "generate": {"speed": 1}},
    "thesis, speed medium": {"preset": "thesis", "generate": {"speed": 1}},
    # Generation's geometry and trimming (generator.h steps 2 and 4): the thesis's.
    "fidelity, peaks on one side": {"preset": "fidelity", "generate": {"swing": 0}},
    "fidelity, quartic trimming": {"preset": "fidelity", "generate": {"trim_profile": 0}},
    "fidelity, quartic trimming, fast": {"preset": "fidelity", "generate": {"trim_profile": 0, "speed": 0}},
    "fidelity, one side, quartic trimming": {"preset": "fidelity", "generate": {"swing": 0, "trim_profile": 0}},
    "fidelity, amplitudes drawn": {"preset": "fidelity", "generate": {"amplitude_sampling": 0}},
    "fidelity, amplitudes learned at every frame": {"preset": "fidelity", "learn": {"amplitude_rows": 0}},
    "fidelity, amplitude windows S": {"preset": "fidelity", "motion": {"hump_windows": 0}},
    "causal, amplitude windows per peak": {"preset": "causal", "live": True, "motion": {"hump_windows": 1}},
    "causal, generated offline, amplitude windows per peak": {"preset": "causal", "motion": {"hump_windows": 1}},
    # Both of the last two changes undone: the onset humps' width is the only change since swing and ease.
    "fidelity, every frame, no peak threshold": {"preset": "fidelity", "learn": {"amplitude_rows": 0},
                                                 "generate": {"peak_threshold": 0.0}},
    "fidelity, peak power 1": {"preset": "fidelity", "generate": {"peak_power": 1.0}},
    "fidelity, peak power 3": {"preset": "fidelity", "generate": {"peak_power": 3.0}},
    "fidelity, no peak threshold": {"preset": "fidelity", "generate": {"peak_threshold": 0.0}},
    "fidelity, peak threshold 0.2": {"preset": "fidelity", "generate": {"peak_threshold": 0.2}},
    "fidelity, peak threshold 0.45": {"preset": "fidelity", "generate": {"peak_threshold": 0.45}},
    "fidelity, decay selected": {"preset": "fidelity", "select": True},
    "fidelity, 1000 it.": {"preset": "fidelity", "learn": {"max_iterations": 1000}},
    "fidelity, 10 hidden, 1000 it.": {"preset": "fidelity", "learn": {"max_iterations": 1000, "hidden_units": 10}},
    # The causal networks through the offline generator (whole-file peak rule): separates
    # what the causal inputs cost from what deciding each peak live costs.
    "causal, generated offline": {"preset": "causal"},
    "causal, generated offline, no peak threshold": {"preset": "causal", "generate": {"peak_threshold": 0.0}},
    "causal, peak power 1": {"preset": "causal", "live": True, "generate": {"peak_power": 1.0}},
    "causal, amplitudes learned at the peaks": {"preset": "causal", "live": True, "learn": {"amplitude_rows": 1}},
}


def params_of(method, stage, obj):
    for k, v in METHODS[method].get(stage, {}).items():
        setattr(obj, k, v)
    return obj


def train(es, method):
    music, motion, learn = preset_params(METHODS[method]["preset"])
    learn.fps, learn.seed, learn.threads = fb.FPS, 1, 0
    prepared = prepare(es, music=params_of(method, "music", music), motion=params_of(method, "motion", motion),
                       learn=params_of(method, "learn", learn))
    if METHODS[method].get("select"):
        prepared.learn.weight_decay = select_weight_decay(prepared)[0]
    return train_prepared(prepared), prepared


def run(folder, performers=None, seeds=3, stages=False, names=fb.PIECES, splits=fb.SPLITS,
        excerpt_s=fb.EXCERPT_S, methods=None, train_pieces=None, train_takes=None, family=fb.PERFORMERS,
        check=False, draws=1):
    """Every method on every performer of `family`, over `draws` draws of the performer's
    takes (draw 0 first; each its own skips and timing); returns (results, nets, performers,
    seconds): results[method][performer] is a fidelity.Tally, nets[method][performer] a
    list of network_scores per split ((training pieces, scored pieces) by index)."""
    pieces = fb.load_pieces(folder, names, excerpt_s)
    performers = list(family) if not performers else list(performers)
    trained = list(METHODS) if not methods else list(methods)
    seeds = list(range(1, seeds + 1))
    rows = trained + ["onset-sync", "random"]
    if stages:
        rows += ["%s curves, no trimming" % m for m in trained] + ["%s curves, means only" % m for m in trained]
        rows += ["target peaks, %s amplitudes" % m for m in trained]
        rows += ["%s peaks, target amplitudes" % m for m in trained]
        rows += [
            "target curves", "target curves, no trimming", "target curves, rate", "target curves, rate, no trimming"]
    results = {m: {p: fb.Tally() for p in performers} for m in rows}
    nets = {m: {p: [] for p in performers} for m in trained}
    rng = np.random.default_rng(7)
    t0 = time.perf_counter()
    for pi, pname in enumerate(performers):
        habits = family[pname]
        for draw in range(draws):
            takes = [fb.perform_takes(pc, habits, fb.TAKES, 100 * pi + i + 1 + 10000 * draw)
                     for i, pc in enumerate(pieces)]
            for train_idx, test_idx in splits:
                train_idx = train_idx[:train_pieces]
                models = _train_fold(pieces, takes, train_idx, test_idx, trained, train_takes, nets, pname, check)
                rate = sum(len(p) for i in train_idx
                           for t in fb.motion_peaks(takes[i], takes[i][0].frames) for p in t.values())
                rate /= sum(2 * fb.TAKES * pieces[i].load_notes()[2] for i in train_idx)
                for j, i in enumerate(test_idx):
                    notes, program, duration = pieces[i].load_notes()
                    fold_piece = (notes, program, duration, fb.PieceTruth(takes[i], duration), j, rate)
                    for seed in seeds:
                        _score_seed(results, pname, models, trained, fold_piece, seed, stages, rng)
        print("  %s done (%.1f s)" % (pname, time.perf_counter() - t0), file=sys.stderr, flush=True)
    return results, nets, performers, time.perf_counter() - t0


def _train_fold(pieces, takes, train_idx, test_idx, trained, train_takes, nets, pname, check=False):
    """Every method trained on the fold's training pieces: {method: (model,
    prepared training set, prepared test set)}; the networks' scores on the
    test pieces go into nets (with check, also the training's held-out
    check on the training pieces: training.held_out, as a user gets it)."""
    es = fb.example_set([pieces[i] for i in train_idx], [takes[i][:train_takes] for i in train_idx])
    test_es = fb.example_set([pieces[i] for i in test_idx], [takes[i] for i in test_idx])
    models = {}
    for m in trained:
        model, prepared = train(es, m)
        test_prep = prepare(test_es, music=model.music, motion=model.motion, learn=_core.LearnParams(fps=fb.FPS))
        scores = fb.network_scores(model, test_prep)
        if check:
            h = held_out(prepared)
            scores.update(check_f1=h["peak_f1"], check_reach=h["reach"])
        nets[m][pname].append(scores)
        models[m] = (model, prepared, test_prep)
    return models


def dance(method, model, notes, program, params, frames):
    """A method's motion over `frames` frames: {hand: frames x 3, body frame}."""
    if METHODS[method].get("live"):
        r = _core.generate.causal_run(model, notes, params, frames=frames, program=program)
        return {h: np.asarray(r[h]) for h in HANDS}
    r = generate(model, notes, program, params, duration_s=frames / fb.FPS)
    return {"left": np.asarray(r.take.left), "right": np.asarray(r.take.right)}


def _score_seed(results, pname, models, trained, fold_piece, seed, stages, rng):
    """One seed on one test piece: every method's motion, the baselines and,
    with stages, the curves of each stage, scored into results."""
    notes, program, duration, truth, j, rate = fold_piece
    frames = truth.frames
    for m in trained:
        model = models[m][0]
        params = params_of(m, "generate", _core.GenerateParams(fps=fb.FPS, seed=seed))
        pos = dance(m, model, notes, program, params, frames)
        tally = score_motion(truth, pos, rng)
        tally.limits = [fb.limit_ratios(pos[h], model.hand(h).v_max, model.hand(h).a_max) for h in HANDS]
        if seed == 1:
            tally.own_limits = [fb.limit_ratios(getattr(take, h), model.hand(h).v_max, model.hand(h).a_max)
                                for take in truth.takes for h in HANDS]
        results[m][pname].add(tally)
        if stages:
            _score_predicted_curves(results, pname, m, models[m], j, truth, seed, params, rng)
    model0, prepared0, test_prep0 = models[trained[0]]
    _score_baselines(results, pname, model0, prepared0, notes, duration, truth, seed, rate, rng)
    if stages:
        tgt = {h: test_prep0.pieces[j].hand_targets(h) for h in HANDS}
        # The targets' peak(t) is the performer's own frequency of a peak: no
        # threshold (it calibrates the networks' predictions).
        rate_params = _core.GenerateParams(fps=fb.FPS, seed=seed, peak_sampling=1, peak_threshold=0.0)
        hump_params = _core.GenerateParams(fps=fb.FPS, seed=seed, peak_sampling=0)  # the thesis's candidate rule
        for name, no_trim, gp in (("target curves", False, hump_params),
                                  ("target curves, no trimming", True, hump_params),
                                  ("target curves, rate", False, rate_params),
                                  ("target curves, rate, no trimming", True, rate_params)):
            results[name][pname].add(curves_score(model0, truth, tgt, frames, seed, gp, no_trim, rng,
                                                  preset=DEFAULT_PRESET))


def _score_predicted_curves(results, pname, m, trained_model, j, truth, seed, params, rng):
    """A method's predicted curves through the generator without trimming,
    its means alone (sigmas zero), and its peak(t) and its amplitudes each
    with the performer's own other half (the targets)."""
    model, _prepared, test_prep = trained_model
    frames = truth.frames
    feats = test_prep.pieces[j].features
    pred = {h: model.predicted_curves(h, feats) for h in HANDS}
    results["%s curves, no trimming" % m][pname].add(curves_score(model, truth, pred, frames, seed, params, True, rng))
    means = {h: dict(pred[h], sigma_m=np.zeros(frames), sigma_v=np.zeros(frames)) for h in HANDS}
    results["%s curves, means only" % m][pname].add(curves_score(model, truth, means, frames, seed, params, False, rng))
    tgt = {h: test_prep.pieces[j].hand_targets(h) for h in HANDS}
    unthresholded = _core.GenerateParams.from_dict(dict(params.to_dict(), peak_threshold=0.0))
    for name, peaks, amplitudes, gp in (("target peaks, %s amplitudes" % m, tgt, pred, unthresholded),
                                        ("%s peaks, target amplitudes" % m, pred, tgt, params)):
        mixed = {h: mixed_curves(peaks[h], amplitudes[h]) for h in HANDS}
        results[name][pname].add(curves_score(model, truth, mixed, frames, seed, gp, False, rng))


def mixed_curves(peaks, amplitudes):
    """peak(t) of one set of curves with mu_m, sigma_m, mu_v, sigma_v of another."""
    n = min(len(peaks["peak"]), len(amplitudes["mu_m"]))
    out = {"peak": np.asarray(peaks["peak"])[:n]}
    for k in ("mu_m", "sigma_m", "mu_v", "sigma_v"):
        out[k] = np.asarray(amplitudes[k])[:n]
    return out


def _score_baselines(results, pname, model0, prepared0, notes, duration, truth, seed, rate, rng):
    """Baselines: peak times given directly (every onset; random at the
    performer's rate); motion from the same generator with constant
    amplitudes at the training mean."""
    frames = truth.frames
    params = _core.GenerateParams(fps=fb.FPS, seed=seed)
    mean_m = {h: float(np.mean(prepared0.pieces[0].hand_targets(h)["mu_m"])) for h in HANDS}
    mean_v = {h: float(np.mean(prepared0.pieces[0].hand_targets(h)["mu_v"])) for h in HANDS}
    for name, times in (("onset-sync", onset_times(notes)),
                        ("random", np.sort(rng.uniform(0, duration, int(rate * duration))))):
        tally = fb.Tally()
        for h in HANDS:
            const = np.ones(frames)
            mo = curve_motion(model0, h, humps_at(times, frames), const * mean_m[h], const * mean_v[h], seed, params,
                              preset=DEFAULT_PRESET)
            tally.add(truth.score(times, np.asarray(mo["positions"]), rng, h))
        results[name][pname].add(tally)


def curves_score(model, truth, curves, frames, seed, params, no_trim, rng, preset=None):
    pos = {}
    for h in HANDS:
        c = curves[h]
        n = min(frames, len(c["peak"]))
        mo = curve_motion(model, h, *(np.asarray(c[k])[:n] for k in ("peak", "mu_m", "mu_v")), seed, params,
                          no_trim, np.asarray(c["sigma_m"])[:n], np.asarray(c["sigma_v"])[:n], preset)
        pos[h] = np.asarray(mo["positions"])
    return score_motion(truth, pos, rng)


def table(results, nets, performers):
    lines = ["| method | performer | peak F1, normalised | raw F1 (ceiling) | peaks / performer's | reach, fraction of ceiling |",
             "|---|---|---:|---:|---:|---:|"]
    for m, per in results.items():
        for p in performers:
            t = per[p]
            lines.append("| %s | %s | %.2f | %.2f (%.2f) | %.2f | %.2f |" % (
                m, p, t.normalised_f1(), t.raw_f1(), t.ceil / t.n, t.rate_ratio(), t.reach_fraction()))
        allt = fb.Tally()
        for p in performers:
            allt.add(per[p])
        lines.append("| **%s** | **all** | **%.2f** | %.2f (%.2f) | %.2f | **%.2f** |" % (
            m, allt.normalised_f1(), allt.raw_f1(), allt.ceil / allt.n, allt.rate_ratio(), allt.reach_fraction()))
    check = any("check_f1" in x for per in nets.values() for s in per.values() for x in s)
    head = "| networks on unseen pieces | performer | peak(t) AUC | peak(t) r | sqrt(mu_v) r |"
    lines += ["", head + (" held-out check: peak F1, reach |" if check else ""),
              "|---|---|---:|---:|---:|" + ("---:|" if check else "")]
    for m, per in nets.items():
        for p in performers:
            s = per[p]
            cells = [np.mean([x[k] for x in s]) for k in ("auc", "peak_r", "reach_r")]
            row = "| %s | %s | %.2f | %.2f | %.2f |" % ((m, p) + tuple(cells))
            if check:
                row += " %.2f, %.2f |" % (np.mean([x["check_f1"] for x in s]), np.mean([x["check_reach"] for x in s]))
            lines.append(row)
    return "\n".join(lines)


def limits_table(results, methods, performers):
    """The generated motion against the performer's limits (v_max, a_max of
    the training pieces): 99th percentiles per hand and take, median and largest."""
    lines = ["| motion, 99th percentile / the training limit | speed: median, largest | "
             "acceleration: median, largest |", "|---|---|---|"]

    def row(name, ratios):
        r = np.asarray(ratios, dtype=float).reshape(-1, 2)
        if not len(r):
            return
        lines.append("| %s | %.2f, %.2f | %.2f, %.2f |" % (name, np.nanmedian(r[:, 0]), np.nanmax(r[:, 0]),
                                                         np.nanmedian(r[:, 1]), np.nanmax(r[:, 1])))
    for m in methods:
        row(m, [x for p in performers for x in results[m][p].limits])
    row("the performer's own takes", [x for p in performers for x in results[methods[0]][p].own_limits])
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=3, help="generation seeds per piece (default 3)")
    ap.add_argument("--performer", action="append", help="only this performer (repeatable)")
    ap.add_argument("--stages", action="store_true", help="add the stage-loss rows")
    ap.add_argument("--method", action="append", help="only this trained method (repeatable; default all)")
    ap.add_argument("--variants", action="store_true", help="also the variants tried on the way")
    ap.add_argument("--train-pieces", type=int, help="train on only the first N pieces of each fold")
    ap.add_argument("--train-takes", type=int, help="train on only the first N takes of each piece")
    ap.add_argument("--pedal", action="store_true",
                    help="the pedalling performer on the pieces with a sustain pedal, leave one piece out")
    ap.add_argument("--held-out", action="store_true",
                    help="also the training's held-out check on each fold's training pieces, beside the networks")
    ap.add_argument("--draws", type=int, default=1,
                    help="draws of the performers' takes (skips, timing) to score over (default 1: the first)")
    ap.add_argument("--limits", action="store_true",
                    help="also the generated motion's speed and acceleration against the performer's limits")
    args = ap.parse_args()
    if args.draws < 1:
        ap.error("--draws must be 1 or more")
    if args.variants:
        METHODS.update(VARIANTS)
    folder = fb.data_dir()
    if folder is None:
        sys.exit("the shared MIDI folder (../shared/data/midi beside the checkout) is not there")
    names, splits, family = ((fb.PEDAL_PIECES, fb.PEDAL_SPLITS, fb.PEDAL_PERFORMERS) if args.pedal
                             else (fb.PIECES, fb.SPLITS, fb.PERFORMERS))
    results, nets, performers, seconds = run(folder, args.performer, args.seeds, args.stages, names=names,
                                             splits=splits, methods=args.method, train_pieces=args.train_pieces,
                                             train_takes=args.train_takes, family=family, check=args.held_out,
                                             draws=args.draws)
    print(table(results, nets, performers))
    if args.limits:
        print("\n" + limits_table(results, [m for m in (args.method or METHODS) if m in nets], performers))
    print("\n%d performers, %d pieces in %d splits, %d takes each (trained on %s pieces, %s takes), "
          "%d draw(s) of the takes, %d seeds; %.1f s" % (len(performers), len(names), len(splits), fb.TAKES,
                                                       args.train_pieces or "all", args.train_takes or "all",
                                                       args.draws, args.seeds, seconds))


if __name__ == "__main__":
    main()
