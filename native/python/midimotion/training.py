"""The training pipeline (SPEC 4): from an example set to a trained model.

For every piece: read its track's notes, extract the music features at the
learning frame rate (``_core.music.extract_features``), load its takes at
their own rate; analyse the motion of all takes together
(``_core.motion.analyse``, which resamples each take once onto its piece's
frame grid: targets per frame, the window S, v_max/a_max, motion centre and
arm length per hand); then train the four networks (``_core.learn.train``,
native threads, the GIL released) on the frames the analysis marks usable.
The training input stays native from the analysis to the networks
(``_core.learn.PieceData`` and ``MotionStats``); ``prepare`` and
``learned_curves`` expose copies of its arrays, for plots of what was
learned.

Presets (``PRESETS``): ``thesis`` is the method of the thesis exactly;
``fidelity`` (the default, ``DEFAULT_PRESET``) adds the note-level cues, the
metric cues (position in the beat and bar, metric strength, from the MIDI
file's tempo map and time signatures) and
per-piece normalisation of music/features.h and weight decay, and trains
the peak model at the music's onset groups only (``LearnParams.
peak_rows`` 1: whether the performer peaks at each group, its peak(t) then
held around each onset, generate/model_generation.h) as boosted regression
trees instead of the temporal network (``peak_model`` 1, learn/trees.h), and
the spatial network at the frames of the performer's peaks only
(``amplitude_rows`` 1), on the moments of each peak's own oscillation
(``MotionParams.hump_windows`` 1, motion/analysis.h); a model trained with
it also generates differently
(generate/generator.h: candidate peaks that follow the predicted rate on
peak(t) through a threshold's ramp and sharpened (``GenerateParams.
peak_threshold``, ``peak_power``), amplitudes at the predicted means, peaks
out of the frontal plane as the examples', each hand swinging through its
centre between the two ends of its axis, and trimming by a smooth ease's
limits). Each step won on the fidelity benchmark
(bench/fidelity, where their gains are listed). ``causal`` is ``fidelity``
(with the temporal network of the thesis on every frame, since live there
is no whole file to find the onsets in, and its spatial network on every
frame, which measured the same live) with every music input taken from the
music heard up to each frame only (``MusicParams.causal``,
music/causal_features.h), so a model trained with it sees in training the
inputs it gets live (``midimotion.live``); it generates as ``fidelity``
does.
``held_out`` retrains with each piece left out (or, with one piece, each half
of it) and says how closely the motion generated for the music it did not
train on follows the performer's takes of it (``midimotion.scoring``).
"""

import math
import time

import numpy as np

from . import _core, generation, scoring
from .errors import argument_error, make_error

TARGET_NAMES = ("mu_m", "sigma_m", "mu_v", "sigma_v", "peak")
HAND_NAMES = scoring.HANDS  # ("left", "right")

# Per stage, the fields a preset sets (an option given explicitly wins).
# Measured gains: bench/fidelity/README.md.
PRESETS = {
    "thesis": {"music": {"note_cues": 0, "piece_normalise": 0, "metric_cues": 0, "pedal_cues": 0},
               "motion": {"hump_windows": 0},
               "learn": {"weight_decay": 0.0, "preset": 0, "peak_rows": 0, "peak_model": 0, "peak_targets": 0,
                         "peak_context": 0, "amplitude_rows": 0}},
    "fidelity": {"music": {"note_cues": 1, "piece_normalise": 1, "metric_cues": 1, "pedal_cues": 1},
                 "motion": {"hump_windows": 1},
                 "learn": {"weight_decay": 0.01, "preset": 1, "peak_rows": 1, "peak_model": 1, "peak_targets": 1,
                           "peak_context": 1, "amplitude_rows": 1}},
    "causal": {"music": {"note_cues": 1, "piece_normalise": 1, "metric_cues": 1, "pedal_cues": 0, "causal": 1},
               "motion": {"hump_windows": 0},
               "learn": {"weight_decay": 0.01, "preset": 2, "peak_rows": 0, "peak_model": 0, "peak_targets": 0,
                         "peak_context": 0, "amplitude_rows": 0}},
}
# LearnParams.preset as each preset records it in the model.
PRESET_CODES = {name: stages["learn"]["preset"] for name, stages in PRESETS.items()}
DEFAULT_PRESET = "fidelity"


def preset_params(name, music=None, motion=None, learn=None):
    """(music, motion, learn) parameters with the preset ``name`` applied on
    top of the given ones (None: SPEC defaults); apply explicit user choices
    after this."""
    if name not in PRESETS:
        raise _core.MidiMotionError("unknown preset %r (choose %s)" % (name, ", ".join(sorted(PRESETS))))
    music = _params(_core.MusicParams, music)
    motion = _params(_core.MotionParams, motion)
    learn = _params(_core.LearnParams, learn)
    for stage, obj in (("music", music), ("motion", motion), ("learn", learn)):
        for field, value in PRESETS[name].get(stage, {}).items():
            setattr(obj, field, value)
    return music, motion, learn


def preset_of(model):
    """The preset name a model was trained with (a model of an unknown
    code, written by a later version, reads as thesis)."""
    code = int(model.learn.preset)
    return next((name for name, c in PRESET_CODES.items() if c == code), "thesis")


def _params(cls, value):
    if value is None:
        return cls()
    if isinstance(value, dict):
        return cls.from_dict(value)
    return value


class PreparedPiece:
    """One piece ready for training: its features and per-hand targets, and
    the two as the native training input (``data``)."""

    def __init__(self, name, notes, program, duration_s, features, targets, data=None, peak_dt_s=0.1,
                 takes=None, span_s=None):
        self.name = name
        self.notes = notes
        self.program = program
        self.duration_s = duration_s
        self.features = features  # _core.music.Features
        self.targets = targets    # _core.motion.PieceTargets (left/right HandTargets)
        self._data = data
        self.peak_dt_s = peak_dt_s  # MotionParams.peak_dt_s of the targets
        self.takes = takes  # the motion analysis' input for this piece (takes, sync, trims), or None
        self.span_s = (0.0, duration_s) if span_s is None else span_s  # music seconds its frames may count in

    @property
    def data(self):
        """The ``_core.learn.PieceData`` the networks train on (made on first use)."""
        if self._data is None:
            self._data = _core.learn.PieceData(self.features, self.targets, self.peak_dt_s)
        return self._data

    @property
    def frames(self):
        return int(self.features.frames)

    def hand_targets(self, hand):
        """The training targets of hand 'left'/'right' as a dict of numpy
        arrays (mu_m, sigma_m, mu_v, sigma_v, peak, valid), or None without
        motion (copies, for plots and reports)."""
        return self.data.hand_targets(hand)


class Prepared:
    """Everything the networks are trained from (see ``prepare``)."""

    def __init__(self, pieces, analysis, music, motion, learn, seconds):
        self.pieces = pieces
        self.analysis = analysis
        self.music = music
        self.motion = motion
        self.learn = learn
        self.seconds = seconds  # feature extraction and motion analysis, wall time

    def train_inputs(self):
        """The ``pieces`` and ``stats`` arguments of ``_core.learn.train``
        (native objects: a list of ``_core.learn.PieceData`` and a
        ``_core.learn.MotionStats``)."""
        return [p.data for p in self.pieces], _core.learn.MotionStats(self.analysis)


def _check_training_frames(pieces, durations_s, fps):
    """Refuses an example set whose pieces come to more than MAX_TRAINING_FRAMES
    frames at ``fps``, or their takes to more than MAX_TRAINING_TAKE_FRAMES
    (each piece's frames times its takes; core/limits.h), before anything is
    extracted."""
    frames = [int(math.ceil(d * fps - 1e-9)) for d in durations_s]
    for what, total, limit, size in (
            ("pieces", sum(frames), _core.MAX_TRAINING_FRAMES, "4.2 GB"),
            ("takes", sum(n * len(p.takes) for n, p in zip(frames, pieces)), _core.MAX_TRAINING_TAKE_FRAMES,
             "0.5 GB")):
        if total > limit:
            raise argument_error(
                "the example set's %s come to %d frames (%.1f hours at %g fps), above the limit of %d frames of "
                "one training (about %s): train on fewer or shorter pieces or takes, or at a lower frame rate"
                % (what, total, total / fps / 3600.0, fps, limit, size), "pieces")


def prepare(example_set, music=None, motion=None, learn=None):
    """Features and motion targets of every piece of ``example_set`` (a
    ``midimotion.examples.ExampleSet``) at ``learn.fps`` frames per second."""
    music = _params(_core.MusicParams, music)
    motion = _params(_core.MotionParams, motion)
    learn = _params(_core.LearnParams, learn)
    music.validate()
    motion.validate()
    learn.validate()
    if not example_set.pieces:
        raise _core.MidiMotionError("the example set has no pieces")
    fps = float(learn.fps)
    t0 = time.perf_counter()
    songs = [piece.load_notes() for piece in example_set.pieces]
    _check_training_frames(example_set.pieces, [s[2] for s in songs], fps)
    loaded, takes = [], []
    for piece, (notes, program, duration_s) in zip(example_set.pieces, songs):
        frames = int(math.ceil(duration_s * fps - 1e-9))
        features = _core.music.extract_features(notes, program, music, fps, frames)
        loaded.append((piece, notes, program, duration_s, features))
        # Each take at its own rate: the analysis resamples it once, onto the piece's grid.
        takes.append({"takes": [t.load(None) for t in piece.takes],
                      "offset_s": [t.offset_s for t in piece.takes],
                      "trim_start_s": [t.trim_start_s for t in piece.takes],
                      "trim_end_s": [t.trim_end_s for t in piece.takes],
                      "hands": [t.hands_code for t in piece.takes],
                      "frames": frames})
    analysis = _core.motion.analyse(takes, motion, fps)
    pieces = [PreparedPiece(piece.name, notes, program, duration_s, features, analysis.pieces[i],
                            peak_dt_s=motion.peak_dt_s, takes=takes[i])
              for i, (piece, notes, program, duration_s, features) in enumerate(loaded)]
    return Prepared(pieces, analysis, music, motion, learn, time.perf_counter() - t0)


def train_prepared(prepared, progress=None):
    """Trains a model on a ``Prepared`` set; progress(step, total, error) -> bool
    is called from worker threads (False cancels: MidiMotionError kind
    'cancelled')."""
    pieces, stats = prepared.train_inputs()
    return _core.learn.train(pieces, stats, prepared.music, prepared.motion, prepared.learn, progress)


def train_example_set(example_set, music=None, motion=None, learn=None, progress=None):
    """Trains a model (``_core.learn.Model``) on ``example_set``; parameters
    may be the ``_core`` parameter objects or dicts (None: SPEC defaults)."""
    return train_prepared(prepare(example_set, music, motion, learn), progress)


def learned_curves(model, prepared_piece, hands=HAND_NAMES):
    """What was learned on one piece, as in the thesis' Figures 5.1-5.7: per
    hand the targets and the model's predictions of mu_m, sigma_m, mu_v,
    sigma_v and peak per frame, plus the music features. Returns a dict:
    ``times`` (s), ``features`` {contour, loudness, density_w1..w3,
    phrase_end_s, pitch_maxima_s, loudness_maxima_s}, and per hand
    ``{"target": {...}, "predicted": {...}, "valid": mask}`` (a hand the model
    or the examples lack is left out)."""
    f = prepared_piece.features
    spatial = np.asarray(f.spatial)
    out = {"times": np.arange(prepared_piece.frames, dtype=np.float64) / float(f.fps),
           "features": {"contour": np.asarray(f.contour), "loudness": np.asarray(f.loudness),
                        "density_w1": spatial[:, 20].copy(), "density_w2": spatial[:, 21].copy(),
                        "density_w3": spatial[:, 22].copy(),
                        "phrase_end_s": np.asarray(f.phrase_end_s),
                        "pitch_maxima_s": np.asarray(f.pitch_maxima_s),
                        "loudness_maxima_s": np.asarray(f.loudness_maxima_s)}}
    for hand in hands:
        if not model.hand(hand).trained:
            continue
        entry = {"predicted": model.predicted_curves(hand, f)}
        t = prepared_piece.hand_targets(hand)
        if t is not None:
            entry["valid"] = t.pop("valid")
            entry["target"] = t
        out[hand] = entry
    return out


# A model learns a performer's oscillations from the frames it trains on;
# with less than this much music covered by usable motion (per hand, after
# the take trims) it has seen too few of them to generalise: a take covering
# 5 s of a 166 s song trains, but learns little. Training still runs and the
# report warns [D].
MIN_COVERED_S = 30.0


def coverage(model):
    """{hand: {'rows', 'seconds'}}: each hand's usable frames (after trims
    and invalid frames; its networks train on them or, with learn.peak_rows
    / amplitude_rows 1, on the onset groups or the performer's peaks among
    them) and the seconds of music they cover at the model's fps; plus
    'frames' and 'seconds' of all the pieces. A model file written before
    the report kept the usable frames gives the spatial network's rows,
    which were all of them unless amplitude_rows was 1 (then rows and
    seconds are None: not recorded)."""
    r = model.report
    fps = float(model.learn.fps)
    out = {"frames": int(r["frames"]), "seconds": float(r["frames"]) / fps}
    for hand in HAND_NAMES:
        rows = int(r[hand].get("usable_frames", -1))
        if rows < 0 and int(model.learn.amplitude_rows) == 1:
            rows = None
        elif rows < 0:
            rows = int(r[hand]["spatial"]["rows"]) if r[hand]["spatial"]["trained"] else 0
        out[hand] = {"rows": rows, "seconds": None if rows is None else rows / fps}
    return out


def coverage_warnings(model, minimum_s=MIN_COVERED_S):
    """Warnings for hands whose usable frames cover less than ``minimum_s`` of music."""
    c = coverage(model)
    out = []
    for hand in HAND_NAMES:
        if c[hand]["seconds"] is not None and c[hand]["seconds"] < minimum_s:
            out.append("the %s hand has %d usable frames, %.1f s of the %.1f s of music (below the %.0f s "
                       "minimum): the model has seen too few oscillations to learn from; add takes that cover "
                       "more of the songs, or check the takes' sync and trims"
                       % (hand, c[hand]["rows"], c[hand]["seconds"], c["seconds"], minimum_s))
    return out


def coverage_line(model):
    """'frames used: left N (x s), right M (y s) of F frames (z s of music)'."""
    c = coverage(model)
    hands = ["%s %d (%.1f s)" % (h, c[h]["rows"], c[h]["seconds"]) if c[h]["rows"] is not None
             else "%s not recorded" % h for h in HAND_NAMES]
    return "frames used: %s of %d frames (%.1f s of music)" % (", ".join(hands), c["frames"], c["seconds"])


def report_lines(model, seconds=None):
    """A short human-readable training report (one line per network), the
    frames used and the music they cover, and warnings (lines starting
    'warning: ') when that is below MIN_COVERED_S."""
    r = model.report
    trees = int(model.learn.peak_model) == 1
    lines = []
    for hand in HAND_NAMES:
        for net in ("temporal", "spatial"):
            n = r[hand][net]
            name, steps = ("trees", "rounds") if trees and net == "temporal" else (net, "iterations")
            if not n["trained"]:
                lines.append("%-5s %-8s not trained (no usable frames)" % (hand, name))
                continue
            lines.append("%-5s %-8s %6d rows  %4d %-10s  error %.6g -> %.6g  (%s, %.2f s)"
                         % (hand, name, n["rows"], n["iterations"], steps, n["initial_error"], n["final_error"],
                            n["stop_reason"], n["seconds"]))
    total = "%d pieces, %d frames, %d threads, training %.2f s" % (r["pieces"], r["frames"], r["threads"],
                                                                   r["seconds"])
    if seconds is not None:
        total += ", total %.2f s" % seconds
    lines.append(total)
    lines.append(coverage_line(model))
    lines += ["warning: " + w for w in coverage_warnings(model)]
    return lines


# ---- held-out fidelity ---------------------------------------------------------

class _BlockPiece(PreparedPiece):
    """A prepared piece whose usable frames are limited to a mask."""

    def __init__(self, piece, mask):
        kept = np.flatnonzero(mask) / piece.features.fps
        super().__init__(piece.name, piece.notes, piece.program, piece.duration_s, piece.features, piece.targets,
                         piece.data.keep_frames(mask), peak_dt_s=piece.peak_dt_s, takes=piece.takes,
                         span_s=(float(kept[0]), float(kept[-1])) if len(kept) else (0.0, 0.0))


def _folds(prepared):
    """(label, training pieces, held-out pieces) per fold: each piece left out
    once; with one piece its first and second halves in turn."""
    pieces = prepared.pieces
    if len(pieces) >= 2:
        return [(p.name, [q for q in pieces if q is not p], [p]) for p in pieces]
    p = pieces[0]
    first = np.arange(p.frames) < p.frames // 2
    return [("first half of %s" % p.name, [_BlockPiece(p, ~first)], [_BlockPiece(p, first)]),
            ("second half of %s" % p.name, [_BlockPiece(p, first)], [_BlockPiece(p, ~first)])]


# A frame at a performer's peak: its target peak(t) (the fraction of takes
# with a peak within +-dt) is at least this (the AUC's labels, the reach
# correlation's frames, learn.amplitude_rows' rows; learn/train.h kAtPeak).
AT_PEAK = _core.learn.AT_PEAK


def reach_correlation(pv, tv, tp):
    """Correlation of predicted and target sqrt(mu_v) on the frames at the
    performer's peaks (target peak(t) >= AT_PEAK): generation reads the
    amplitudes at its peaks only (and learn.amplitude_rows 1 fits them only
    there)."""
    at = np.asarray(tp) >= AT_PEAK
    return scoring.corr(np.asarray(pv)[at], np.asarray(tv)[at], math.nan)


def _words(value, levels):
    for threshold, text in levels:
        if value >= threshold:
            return text
    return levels[-1][1]


# Words for the generated motion's scores (midimotion.scoring: normalised
# peak F1 and reach, 1 = as consistent as the performer's own takes). On
# the fidelity benchmark (bench/fidelity) the default preset scores 0.95 /
# 0.94, a peak on every onset 0.33 / 0.15, the thesis's method 0.07 / 0.12.
PEAK_WORDS = ((0.8, "closely"), (0.6, "fairly well"), (0.3, "loosely"), (-math.inf, "hardly better than chance"))
REACH_WORDS = ((0.8, "closely"), (0.6, "fairly well"), (0.3, "loosely"), (-math.inf, "hardly at all"))
# Without two takes of a piece there is no performer's consistency to score
# motion against: words for the networks' predictions instead (peak(t) AUC,
# the oscillation size's correlation).
NETWORK_PEAK_WORDS = ((0.85, "closely"), (0.75, "fairly well"), (0.65, "loosely"),
                      (-math.inf, "hardly better than chance"))
NETWORK_REACH_WORDS = ((0.6, "closely"), (0.4, "fairly well"), (0.2, "loosely"), (-math.inf, "hardly at all"))
# The seeds of the motion generated for each left-out piece.
CHECK_SEEDS = (1, 2)


def predictions_and_targets(model, pieces):
    """The model's predicted peak(t) and sqrt(mu_v) beside their targets over
    the valid frames of ``pieces`` (prepared pieces), both trained hands:
    four lists of arrays (predicted peak, target peak, predicted sqrt(mu_v),
    target sqrt(mu_v)), one array per piece and hand."""
    pp, tp, pv, tv = [], [], [], []
    for piece in pieces:
        f = piece.features
        for hand in HAND_NAMES:
            t = piece.hand_targets(hand)
            if t is None or not model.hand(hand).trained:
                continue
            m = t["valid"].astype(bool)
            pr = model.predicted_curves(hand, f)
            pp.append(np.asarray(pr["peak"])[m])
            tp.append(t["peak"][m])
            pv.append(np.sqrt(np.maximum(np.asarray(pr["mu_v"])[m], 0.0)))
            tv.append(np.sqrt(np.maximum(t["mu_v"][m], 0.0)))
    return pp, tp, pv, tv


def _dance(model, piece, seed):
    """The motion a user gets for a prepared piece at the default speed (a
    ``core.Take`` on the piece's grid): generated, or, for a model of the
    causal preset (made for Live Dance), danced as Live Dance dances it."""
    params = _core.GenerateParams(fps=piece.features.fps, seed=seed)
    if int(model.learn.preset) == PRESET_CODES["causal"]:
        r = _core.generate.causal_run(model, piece.notes, params, frames=piece.frames, program=piece.program)
        return _core.Take(params.fps, np.ascontiguousarray(r["left"]), np.ascontiguousarray(r["right"]))
    return generation.generate(model, piece.notes, piece.program, params, duration_s=piece.frames / params.fps,
                               features=piece.features).take


def generated_fidelity(model, pieces, motion, rng, keep_going=None, failures=None):
    """A ``scoring.Tally`` of the motion ``model`` makes (``_dance``; seeds
    CHECK_SEEDS) for each prepared piece, scored against the piece's takes
    over the frames they all cover (``scoring.takes_truth``; peaks found
    with ``motion``, the analysis parameters of the targets). Pieces
    without two takes of a hand add nothing; a piece whose motion cannot be
    made adds its error to ``failures`` (a list) instead. keep_going() ->
    bool is asked before each piece (False: MidiMotionError 'cancelled')."""
    total = scoring.Tally()
    for piece in pieces:
        if keep_going is not None and not keep_going():
            raise make_error("cancelled", kind="cancelled")
        if piece.takes is None:
            continue
        peaks = {h: getattr(piece.targets, h).peak_times_s for h in HAND_NAMES}
        truth = scoring.takes_truth(piece.takes, peaks, piece.duration_s, piece.features.fps, piece.span_s)
        if truth is None:
            continue
        try:
            part = scoring.Tally()
            for seed in CHECK_SEEDS:
                part.add(truth.score_motion(_dance(model, piece, seed), rng, motion))
        except _core.MidiMotionError as exc:
            if failures is None:
                raise
            failures.append("%s: %s" % (piece.name, exc))
            continue
        total.add(part)
    return total


def held_out(prepared, progress=None, generated=True):
    """How well a model trained like ``prepared`` does on music it has not
    seen: the model is retrained once per fold (each piece left out; with
    one piece, each half), with the same parameters, and on the left-out
    music (a) the motion it makes is scored against the performer's takes
    (``generated_fidelity``; skipped with generated=False) and (b) its
    networks' predictions against the targets.

    Returns a dict: folds, peak_f1 and reach (the motion's normalised peak
    F1 and reach, midimotion.scoring: 1 is as consistent as the
    performer's own takes, 0 chance; nan where no left-out piece has two
    takes of a hand), scored (take comparisons pooled in them), live (the
    motion was danced as Live Dance dances, for a causal model), peak_auc
    (predicted peak(t) ranks the frames near the performer's peaks above
    the others: 0.5 chance, 1 perfect), peak_r (correlation of peak(t) with
    its target over every valid frame), reach_r (correlation of sqrt(mu_v),
    the oscillation size, with its target over the frames whose target
    peak(t) is at least 1/2, where generation reads it), rate (predicted
    over actual peak mass), ``peaks_text``/``reach_text`` in words (each of
    its motion score, or of its network score where that is nan) and
    ``warnings``. progress(step, total, error) -> bool as for training
    (steps of all folds; asked again before each left-out piece's motion)."""
    folds = _folds(prepared)
    per = 4 * int(prepared.learn.max_iterations)
    pp, tp, pv, tv = [], [], [], []
    tally, rng, failures = scoring.Tally(), np.random.default_rng(0), []
    last_error = [math.nan]  # the fold's last training error, shown again while its motion is scored
    for k, (_label, train, test) in enumerate(folds):
        sub = Prepared(train, prepared.analysis, prepared.music, prepared.motion, prepared.learn, 0.0)

        def fold_progress(step, total, error, k=k):
            last_error[0] = error
            return progress is None or progress(k * per + step, len(folds) * per, error)

        try:
            model = train_prepared(sub, fold_progress)
        except _core.MidiMotionError as exc:
            if getattr(exc, "kind", "") == "cancelled":
                raise
            continue  # a fold without usable frames of a hand
        for out, part in zip((pp, tp, pv, tv), predictions_and_targets(model, test)):
            out.extend(part)
        if generated:
            tally.add(generated_fidelity(model, test, prepared.motion, rng,
                                         lambda: fold_progress(per, per, last_error[0]), failures))
    out = {"folds": len(folds), "pieces": len(prepared.pieces), "warnings": [], "scored": tally.n,
           "peak_f1": tally.normalised_f1() if tally.n else math.nan,
           "reach": tally.reach_fraction() if tally.n else math.nan,
           "live": int(prepared.learn.preset) == PRESET_CODES["causal"]}
    if pp:
        pp, tp, pv, tv = (np.concatenate(x) for x in (pp, tp, pv, tv))
        out.update(peak_auc=scoring.auc(pp, tp >= AT_PEAK), peak_r=scoring.corr(pp, tp, math.nan),
                   reach_r=reach_correlation(pv, tv, tp), rate=float(pp.sum() / tp.sum()) if tp.sum() > 0 else math.nan)
    else:
        out.update(peak_auc=math.nan, peak_r=math.nan, reach_r=math.nan, rate=math.nan)
        out["warnings"].append("No held-out frames could be scored (check takes and trims).")
    _held_out_words(out, prepared, generated, failures)
    return out


def _measured(value):
    return value == value  # not nan


def _held_out_words(out, prepared, generated, failures):
    """peaks_text, reach_text and the warnings of a held-out check: each
    score in words of the motion's score where it was measured, else of
    the networks' ("not measured" without either)."""
    for key, motion, words, net, net_words, little in (
            ("peaks_text", "peak_f1", PEAK_WORDS, "peak_auc", NETWORK_PEAK_WORDS, (0.3, 0.65)),
            ("reach_text", "reach", REACH_WORDS, "reach_r", NETWORK_REACH_WORDS, (0.3, 0.2))):
        if _measured(out[motion]):
            out[key], low = _words(out[motion], words), not out[motion] >= little[0]
        elif _measured(out[net]):
            out[key], low = _words(out[net], net_words), not out[net] >= little[1]
        else:
            out[key], low = "not measured", False
        out["little_" + motion] = low
    per_hand = [sum(1 for c in (p.takes or {}).get("hands") or [0] * len(p.targets.left.peak_times_s)
                    if c in codes) for p in prepared.pieces for codes in ((0, 1), (0, 2))]
    if len(prepared.pieces) < 3:
        out["warnings"].append("Too few pieces (%d): timing learned from so little music may not carry over; "
                               "4 or more pieces of different music help most." % len(prepared.pieces))
    if min(per_hand, default=0) < 2:
        out["warnings"].append("Only one take of a piece (of a hand): the variation between takes cannot be learned.")
    if generated and not out["scored"] and not failures:
        out["warnings"].append("The motion could not be scored: no left-out piece has two takes of a hand that "
                               "cover %.0f s together; the words are of the networks' predictions."
                               % scoring.MIN_SCORED_S)
    if failures:
        out["warnings"].append("The motion of %d left-out piece(s) could not be made (%s)." % (
            len(failures), failures[0]))
    if out.pop("little_peak_f1"):
        out["warnings"].append("The model learned little about when this performer peaks on new music.")
    if out.pop("little_reach"):
        out["warnings"].append("The model learned little about how far this performer reaches on new music.")


def held_out_lines(h):
    """The held-out fidelity in words (a list of lines for reports and panels)."""
    if h is None:
        return []
    unit = "piece" if h["pieces"] > 1 else "half of the piece"
    danced = " (danced live)" if h["live"] else ""
    lines = ["On music it did not train on (each %s left out in turn)%s:" % (unit, danced)]
    rows = (("peaks follow", "peaks_text", "peak_f1", "peak_auc", "AUC %.2f; 0.5 is chance"),
            ("reach follows", "reach_text", "reach", "reach_r", "r %.2f"))
    for what, text, motion, net, net_text in rows:
        value = ("%.2f" % h[motion]) if _measured(h[motion]) else (net_text % h[net]) if _measured(h[net]) else ""
        lines.append(("  %s the performer %s (%s)" % (what, h[text], value)) if value else
                     "  %s the performer: %s" % (what, h[text]))
    if _measured(h["peak_f1"]) or _measured(h["reach"]):
        lines += ["  (1 = as consistent as the performer's own takes)",
                  "  networks: peak AUC %.2f, reach r %.2f" % (h["peak_auc"], h["reach_r"])]
    return lines + ["warning: " + w for w in h["warnings"]]


def select_weight_decay(prepared, candidates=(0.003, 0.01, 0.03), progress=None):
    """Model selection on the user's own examples: the weight decay among
    ``candidates`` whose held-out check (``held_out``) predicts the left-out
    music best (the sum of the peak(t) and oscillation-size correlations of
    its networks; the checks do not generate motion, ``generated=False``).
    Returns (decay, {decay: held-out dict})."""
    checks = {}
    for k, decay in enumerate(candidates):
        learn = _core.LearnParams.from_dict(prepared.learn.to_dict())
        learn.weight_decay = float(decay)
        sub = Prepared(prepared.pieces, prepared.analysis, prepared.music, prepared.motion, learn, 0.0)

        def step(s, total, error, k=k):
            return progress is None or progress(k * total + s, len(candidates) * total, error)

        checks[decay] = held_out(sub, step, generated=False)

    def score(h):
        return sum(x if x == x else -1.0 for x in (h["peak_r"], h["reach_r"]))

    best = max(candidates, key=lambda d: score(checks[d]))
    return best, checks
