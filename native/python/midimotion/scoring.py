"""How closely motion follows a performer: the scores of the fidelity
benchmark (bench/fidelity) and of the training's held-out check
(``training.held_out``), both measured on the motion itself, end to end.

A piece is scored over a span of music time (seconds) that every one of the
performer's takes covers; positions are frames x 3 on the piece's grid
(frame i at i / fps music seconds).

- **Peak F1**: peaks are the motion peaks of SPEC 2 (``_core.motion.analyse``,
  the analysis that makes the training targets). The consensus of a set of
  takes is every local maximum, reaching one half, of the fraction of those
  takes with a peak within +-``TOL_S``. F1 matches peaks one to one within
  +-``TOL_S``. For each take k the scored peaks are compared with the
  consensus of the other takes, and so is take k itself (the *ceiling*);
  *random* is peaks at uniform random times, as many as the scored peaks.
  Normalised F1 = (F1 - random at the scored count) / (ceiling - random at
  the take's count), pooled: 0 is chance at the same rate, 1 is as
  consistent as the performer.
- **Reach**: the ``SPREAD_WINDOW_S`` windowed standard deviation of the
  hand's distance from its mean position (the local size of its
  oscillation); its correlation with the mean of the other takes', as a
  fraction of the ceiling (take k against the mean of the others).

[D] The tolerance is the peak targets' dt (0.1 s); the random baseline is
the mean of ``RANDOM_DRAWS`` draws.
"""

import numpy as np

from . import _core, examples

TOL_S = 0.1
SPREAD_WINDOW_S = 1.0
RANDOM_DRAWS = 20
HANDS = ("left", "right")
HANDS_CODES = examples.HANDS  # a take's hands: 0 both, 1 left, 2 right


def motion_peaks(takes, frames, fps, motion=None):
    """Per take, per hand ('left', 'right'): its motion peak times (SPEC 2),
    seconds (``motion``: MotionParams of the analysis, None: SPEC defaults)."""
    a = _core.motion.analyse([{"takes": list(takes), "frames": int(frames)}], motion, float(fps))
    t = a.pieces[0]
    return [{"left": np.asarray(t.left.peak_times_s[k]), "right": np.asarray(t.right.peak_times_s[k])}
            for k in range(len(takes))]


def in_span(times, span):
    """The times within span = (start_s, end_s), ends included."""
    times = np.asarray(times, dtype=np.float64)
    return times[(times >= span[0]) & (times <= span[1])]


def consensus(peak_lists, duration_s, span, fps):
    """The consensus peaks of ``peak_lists`` (one array of times per take) on
    the grid of a piece of ``duration_s``, within ``span``: the local maxima
    (a plateau's middle) of the fraction of lists with a peak within
    +-TOL_S that reach 1/2."""
    n = int(round(duration_s * fps)) + 1
    t = np.arange(n) / fps
    frac = np.zeros(n)
    for p in peak_lists:
        hit = np.zeros(n, dtype=bool)
        for x in p:
            lo, hi = np.searchsorted(t, x - TOL_S - 1e-9), np.searchsorted(t, x + TOL_S + 1e-9)
            hit[lo:hi] = True
        frac += hit
    frac /= max(1, len(peak_lists))
    # Runs of equal frac; a run above both neighbours (the grid's ends count
    # as lower) and at least 1/2 is a consensus peak at its middle.
    first = np.concatenate([[0], np.flatnonzero(np.diff(frac) != 0) + 1])
    last = np.concatenate([first[1:] - 1, [n - 1]])
    level = frac[first]
    before = np.concatenate([[-np.inf], level[:-1]])
    after = np.concatenate([level[1:], [-np.inf]])
    top = (level >= 0.5) & (before < level) & (after < level)
    return in_span(0.5 * (t[first[top]] + t[last[top]]), span)


def f1(est, ref, tol=TOL_S):
    """F1 of one-to-one matches within tol (greedy by distance); 1 when both are empty."""
    est, ref = np.asarray(est), np.asarray(ref)
    if len(est) == 0 and len(ref) == 0:
        return 1.0
    if len(est) == 0 or len(ref) == 0:
        return 0.0
    d = np.abs(est[:, None] - ref[None, :])
    pairs = np.argwhere(d <= tol)
    order = np.argsort(d[pairs[:, 0], pairs[:, 1]], kind="stable")
    used_e, used_r, hits = set(), set(), 0
    for i, j in pairs[order]:
        if i not in used_e and j not in used_r:
            used_e.add(i)
            used_r.add(j)
            hits += 1
    return 2.0 * hits / (len(est) + len(ref))


def random_f1(count, ref, span, rng):
    """Mean F1 against ref of ``count`` peaks at uniform random times in span."""
    return float(np.mean([f1(np.sort(rng.uniform(span[0], span[1], count)), ref) for _ in range(RANDOM_DRAWS)]))


def spread(positions, fps):
    """Per frame, the centred SPREAD_WINDOW_S windowed standard deviation of
    |h - mean(h)| (mean over the given frames)."""
    p = np.asarray(positions)
    d = np.linalg.norm(p - p.mean(axis=0), axis=1)
    w = int(round(SPREAD_WINDOW_S * fps))
    c1 = np.concatenate([[0.0], np.cumsum(d)])
    c2 = np.concatenate([[0.0], np.cumsum(d * d)])
    n = len(d)
    lo = np.clip(np.arange(n) - w // 2, 0, n)
    hi = np.clip(np.arange(n) + w // 2 + 1, 0, n)
    cnt = hi - lo
    mean = (c1[hi] - c1[lo]) / cnt
    var = np.maximum((c2[hi] - c2[lo]) / cnt - mean * mean, 0.0)
    return np.sqrt(var)


def corr(a, b, degenerate=0.0):
    """Pearson correlation; ``degenerate`` when either is constant or there
    are fewer than 3 values (0 for reach: a constant spread follows
    nothing; nan for a network's score that cannot be measured)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if len(a) < 3 or a.std() < 1e-12 or b.std() < 1e-12:
        return degenerate
    return float(np.corrcoef(a, b)[0, 1])


def auc(score, label):
    """Area under the ROC curve of ``score`` for the boolean ``label`` (ties
    count one half); nan without both classes."""
    score, label = np.asarray(score, dtype=np.float64), np.asarray(label, dtype=bool)
    pos, neg = int(label.sum()), int((~label).sum())
    if pos == 0 or neg == 0:
        return float("nan")
    order = np.argsort(score, kind="mergesort")
    s = score[order]
    ranks = np.empty(len(s))
    _, first, counts = np.unique(s, return_index=True, return_counts=True)
    for f, c in zip(first, counts):  # ties share their mean rank
        ranks[order[f:f + c]] = f + (c + 1) / 2.0
    return float((ranks[label].sum() - pos * (pos + 1) / 2.0) / (pos * neg))


class Tally:
    """Pooled sums of the scores of one method (add() pools two)."""

    def __init__(self):
        self.f1 = self.rand = self.ceil = self.rand_ceil = self.reach = self.reach_ceil = 0.0
        self.n = 0
        self.peaks = self.ref_peaks = 0

    def add(self, other):
        for k, v in other.__dict__.items():
            setattr(self, k, getattr(self, k) + v)

    def normalised_f1(self):
        den = self.ceil - self.rand_ceil
        return (self.f1 - self.rand) / den if den > 1e-12 else float("nan")

    def reach_fraction(self):
        return self.reach / self.reach_ceil if abs(self.reach_ceil) > 1e-12 else float("nan")

    def raw_f1(self):
        return self.f1 / self.n if self.n else float("nan")

    def rate_ratio(self):
        return self.peaks / self.ref_peaks if self.ref_peaks else float("nan")


class Truth:
    """The performer's takes of one piece (at least two), ready to score
    motion against: per hand, each take's peak times (music seconds) and
    its positions on the piece's grid from frame ``first`` on (the same
    number of frames for every take), scored over ``span`` (music seconds,
    inside those frames) of a piece of ``duration_s``."""

    def __init__(self, peaks, positions, duration_s, span, fps, first=0):
        self.duration_s, self.span, self.fps = float(duration_s), span, float(fps)
        self.first = int(first)
        self.rows = len(next(iter(positions.values()))[0])
        self.lo, self.hi = int(round(span[0] * fps)) - self.first, int(round(span[1] * fps)) - self.first
        self.hands = {}
        for hand in peaks:
            own = [in_span(p, span) for p in peaks[hand]]
            cons = [consensus([own[j] for j in range(len(own)) if j != k], duration_s, span, fps)
                    for k in range(len(own))]
            spreads = [spread(p, fps)[self.lo:self.hi] for p in positions[hand]]
            others = [np.mean([spreads[j] for j in range(len(spreads)) if j != k], axis=0)
                      for k in range(len(spreads))]
            self.hands[hand] = dict(own=own, cons=cons, spreads=spreads, others=others)

    def score(self, peak_times, positions, rng, hand):
        """A Tally of one hand's peaks (times) and positions (the grid's
        frames x 3 from frame 0, or None to score the peaks only)."""
        h = self.hands[hand]
        out = Tally()
        est = in_span(peak_times, self.span)
        sp = None
        if positions is not None:
            rows = np.asarray(positions)[self.first:self.first + self.rows]
            sp = spread(rows, self.fps)[self.lo:self.hi]
        for k in range(len(h["own"])):
            out.f1 += f1(est, h["cons"][k])
            out.rand += random_f1(len(est), h["cons"][k], self.span, rng)
            out.ceil += f1(h["own"][k], h["cons"][k])
            out.rand_ceil += random_f1(len(h["own"][k]), h["cons"][k], self.span, rng)
            out.reach_ceil += corr(h["spreads"][k], h["others"][k])
            if sp is not None:
                out.reach += corr(sp[:len(h["others"][k])], h["others"][k])
            out.peaks += len(est)
            out.ref_peaks += len(h["own"][k])
            out.n += 1
        return out

    def score_motion(self, take, rng, motion=None):
        """A Tally of a two-hand motion (a ``core.Take`` on the piece's grid)
        over the hands this truth has, its peaks found by the motion analysis."""
        n = int(take.frames)
        peaks = motion_peaks([take], n, self.fps, motion)[0]
        total = Tally()
        for hand in self.hands:
            total.add(self.score(peaks[hand], np.asarray(getattr(take, hand)), rng, hand))
        return total


MIN_SCORED_S = 4.0


def takes_truth(piece_takes, peak_times, duration_s, fps, span=None):
    """A Truth of the takes danced to one piece, over the grid frames that
    every take covers (after sync and trims; within ``span``, music
    seconds, when given), for each hand that two takes or more dance; None
    when no hand has two takes or fewer than MIN_SCORED_S seconds are
    covered by all of them.

    piece_takes  the motion analysis' input for the piece (dict: takes,
                 offset_s, trim_start_s, trim_end_s, hands, frames)
    peak_times   {hand: per take its motion peak times, music seconds (the
                 analysis' HandTargets.peak_times_s; empty for a take
                 without that hand)}"""
    hands_code = [HANDS_CODES.index(c) if isinstance(c, str) else c  # the analysis takes either spelling
                  for c in (piece_takes.get("hands") or [0] * len(piece_takes["takes"]))]
    aligned = {k: _core.motion.align_take(piece_takes, k, float(fps)) for k in range(len(hands_code))}
    # A take that covers no frame (the analysis leaves it out) is left out here too.
    covering = [k for k, a in aligned.items() if a["last"] >= a["first"]]
    uses = {"left": [k for k in covering if hands_code[k] in (0, 1)],
            "right": [k for k in covering if hands_code[k] in (0, 2)]}
    uses = {h: ks for h, ks in uses.items() if len(ks) >= 2}
    if not uses:
        return None
    aligned = {k: aligned[k] for k in sorted(set(sum(uses.values(), [])))}
    lo = max(a["first"] for a in aligned.values())
    hi = min(a["last"] for a in aligned.values())
    if span is not None:
        lo = max(lo, int(np.ceil(span[0] * fps - 1e-9)))
        hi = min(hi, int(np.floor(span[1] * fps + 1e-9)))
    if hi - lo < MIN_SCORED_S * fps:
        return None
    positions = {h: [np.asarray(aligned[k][h])[lo - aligned[k]["first"]:hi - aligned[k]["first"] + 1]
                     for k in ks] for h, ks in uses.items()}
    peaks = {h: [np.asarray(peak_times[h][k]) for k in ks] for h, ks in uses.items()}
    return Truth(peaks, positions, duration_s, (lo / fps, hi / fps), fps, first=lo)
