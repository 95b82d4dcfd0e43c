"""The training pipeline (SPEC 4): from an example set to a trained model.

For every piece: read its track's notes, extract the music features at the
learning frame rate (``_core.music.extract_features``), load its takes at
that rate; analyse the motion of all takes together
(``_core.motion.analyse``: targets per frame, the window S, v_max/a_max,
motion centre and arm length per hand); then train the four networks
(``_core.learn.train``, native threads, the GIL released) on the frames the
analysis marks usable. ``prepare`` and ``learned_curves`` expose the
intermediate arrays, for plots of what was learned.
"""

import math
import time

import numpy as np

from . import _core

TARGET_NAMES = ("mu_m", "sigma_m", "mu_v", "sigma_v", "peak")
HAND_NAMES = ("left", "right")


def _params(cls, value):
    if value is None:
        return cls()
    if isinstance(value, dict):
        return cls.from_dict(value)
    return value


class PreparedPiece:
    """One piece ready for training: its features and per-hand targets."""

    def __init__(self, name, notes, program, duration_s, features, targets):
        self.name = name
        self.notes = notes
        self.program = program
        self.duration_s = duration_s
        self.features = features  # _core.music.Features
        self.targets = targets    # _core.motion.PieceTargets (left/right HandTargets)

    @property
    def frames(self):
        return int(self.features.frames)

    def hand_targets(self, hand):
        """The targets of hand 'left'/'right' as a dict of numpy arrays
        (mu_m, sigma_m, mu_v, sigma_v, peak, valid), or None without motion."""
        t = getattr(self.targets, hand)
        valid = np.asarray(t.valid, dtype=np.uint8)
        if valid.size != self.frames or not valid.any():
            return None
        out = {name: np.asarray(getattr(t, name), dtype=np.float64) for name in TARGET_NAMES}
        out["valid"] = valid
        return out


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
        """The ``pieces`` and ``stats`` arguments of ``_core.learn.train``."""
        pieces = []
        for p in self.pieces:
            d = {"spatial": p.features.spatial, "temporal": p.features.temporal}
            for hand in HAND_NAMES:
                d[hand] = p.hand_targets(hand)
            pieces.append(d)
        stats = {"window_frames": int(self.analysis.window_frames)}
        for hand in HAND_NAMES:
            s = getattr(self.analysis, hand)
            stats[hand] = {"arm_length": float(s.arm_length), "v_max": float(s.v_max),
                           "a_max": float(s.a_max), "centre": np.asarray(s.centre, dtype=np.float64)}
        return pieces, stats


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
    loaded, takes = [], []
    for piece in example_set.pieces:
        notes, program, duration_s = piece.load_notes()
        frames = int(math.ceil(duration_s * fps - 1e-9))
        features = _core.music.extract_features(notes, program, music, fps, frames)
        loaded.append((piece, notes, program, duration_s, features))
        takes.append({"takes": [t.load(fps) for t in piece.takes],
                      "offset_s": [t.offset_s for t in piece.takes],
                      "trim_start_s": [t.trim_start_s for t in piece.takes],
                      "trim_end_s": [t.trim_end_s for t in piece.takes],
                      "hands": [t.hands_code for t in piece.takes],
                      "frames": frames})
    analysis = _core.motion.analyse(takes, motion, fps)
    pieces = [PreparedPiece(piece.name, notes, program, duration_s, features, analysis.pieces[i])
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
        entry = {"predicted": model.predict(hand, f.spatial, f.temporal)}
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
    """{hand: {'rows', 'seconds'}}: the frames each hand's networks trained on
    (after trims and invalid frames) and the seconds of music they cover at
    the model's fps; plus 'frames' and 'seconds' of all the pieces."""
    r = model.report
    fps = float(model.learn.fps)
    out = {"frames": int(r["frames"]), "seconds": float(r["frames"]) / fps}
    for hand in HAND_NAMES:
        rows = int(r[hand]["temporal"]["rows"]) if r[hand]["temporal"]["trained"] else 0
        out[hand] = {"rows": rows, "seconds": rows / fps}
    return out


def coverage_warnings(model, minimum_s=MIN_COVERED_S):
    """Warnings for hands trained on less than ``minimum_s`` of music."""
    c = coverage(model)
    out = []
    for hand in HAND_NAMES:
        if c[hand]["seconds"] < minimum_s:
            out.append("the %s hand trained on %d rows, %.1f s of the %.1f s of music (below the %.0f s minimum): "
                       "the model has seen too few oscillations to learn from; add takes that cover more of the "
                       "songs, or check the takes' sync and trims"
                       % (hand, c[hand]["rows"], c[hand]["seconds"], c["seconds"], minimum_s))
    return out


def coverage_line(model):
    """'rows used: left N (x s), right M (y s) of F frames (z s of music)'."""
    c = coverage(model)
    return "rows used: left %d (%.1f s), right %d (%.1f s) of %d frames (%.1f s of music)" % (
        c["left"]["rows"], c["left"]["seconds"], c["right"]["rows"], c["right"]["seconds"], c["frames"],
        c["seconds"])


def report_lines(model, seconds=None):
    """A short human-readable training report (one line per network), the
    rows used and the music they cover, and warnings (lines starting
    'warning: ') when that is below MIN_COVERED_S."""
    r = model.report
    lines = []
    for hand in HAND_NAMES:
        for net in ("temporal", "spatial"):
            n = r[hand][net]
            if not n["trained"]:
                lines.append("%-5s %-8s not trained (no usable frames)" % (hand, net))
                continue
            lines.append("%-5s %-8s %6d rows  %4d iterations  error %.6g -> %.6g  (%s, %.2f s)"
                         % (hand, net, n["rows"], n["iterations"], n["initial_error"], n["final_error"],
                            n["stop_reason"], n["seconds"]))
    total = "%d pieces, %d frames, %d threads, training %.2f s" % (r["pieces"], r["frames"], r["threads"],
                                                                   r["seconds"])
    if seconds is not None:
        total += ", total %.2f s" % seconds
    lines.append(total)
    lines.append(coverage_line(model))
    lines += ["warning: " + w for w in coverage_warnings(model)]
    return lines
