"""The fidelity scores (midimotion.scoring), used by the benchmark and by the
training's held-out check: peak F1 and its consensus, the spread behind
reach, and the truth of a piece's synced, trimmed takes, each against a
reference computed here another way."""

import numpy as np

from midimotion import _core, scoring

FPS = 30.0


def test_f1_matches_peaks_one_to_one_within_the_tolerance():
    # 1.0-1.05 and 3.05-3.0 match; 2.0 and 2.5 are 0.5 apart.
    assert scoring.f1([1.0, 2.0, 3.05], [1.05, 2.5, 3.0]) == 2 * 2 / 6
    # Two peaks near one reference peak: one match, not two.
    assert scoring.f1([1.0, 1.02], [1.01]) == 2 * 1 / 3
    # The closest pair matches first: taken in order, 1.05 would take 1.0 from
    # 0.99, which then has nothing within 0.1 s (F1 0.5).
    assert scoring.f1([1.05, 0.99], [1.0, 1.12]) == 1.0
    assert scoring.f1([], []) == 1.0 and scoring.f1([1.0], []) == 0.0


def test_consensus_is_where_half_the_takes_peak_within_the_tolerance():
    # Two of three takes peak within 0.1 s of each other near 1 s: the
    # fraction reaches 2/3 on the grid frames within 0.1 s of both, 0.95 ..
    # 1.1 s, and the consensus is that plateau's middle. One take alone at
    # 2 s (1/3) is not a consensus; the span leaves out 0.2 s.
    got = scoring.consensus([[0.2, 1.0], [1.05, 2.0], [0.2]], 3.0, (0.5, 3.0), FPS)
    frames = np.arange(int(round(3.0 * FPS)) + 1) / FPS
    both = frames[(np.abs(frames - 1.0) <= 0.1 + 1e-9) & (np.abs(frames - 1.05) <= 0.1 + 1e-9)]
    assert np.allclose(got, [0.5 * (both[0] + both[-1])])


def test_spread_is_the_windowed_standard_deviation_of_the_distance_from_the_mean():
    rng = np.random.default_rng(3)
    p = rng.normal(size=(200, 3))
    d = np.linalg.norm(p - p.mean(axis=0), axis=1)
    half = int(round(scoring.SPREAD_WINDOW_S * FPS)) // 2
    want = [np.std(d[max(0, i - half):i + half + 1]) for i in range(len(d))]
    assert np.allclose(scoring.spread(p, FPS), want, atol=1e-9)


def swing_take(times, amp, start_s=0.0, frames=400):
    """A take at FPS whose hands swing along x with a hump at each time."""
    t = start_s + np.arange(frames) / FPS
    x = sum(a * np.exp(-0.5 * ((t - c) / 0.08) ** 2) for c, a in zip(times, amp))
    pos = np.column_stack([x, np.zeros(frames), np.zeros(frames)])
    return _core.Take(fps=FPS, left=pos, right=pos.copy(), start_s=start_s)


def test_the_truth_of_synced_takes_scores_the_frames_all_of_them_cover():
    peaks_at = [2.0, 3.0, 4.2, 5.0, 6.5, 7.5, 9.0, 10.0, 11.5]
    rng = np.random.default_rng(1)
    takes, offsets = [], [0.5, 1.0, 0.0]
    for k, off in enumerate(offsets):
        # Take time = music time + offset; each take's peaks a little off the others'.
        jitter = rng.normal(0.0, 0.02, len(peaks_at))
        takes.append(swing_take(np.asarray(peaks_at) + jitter + off, 0.2 + 0.1 * rng.random(len(peaks_at))))
    piece = {"takes": takes, "offset_s": offsets, "trim_start_s": [1.0, 0.5, 1.5], "trim_end_s": [0.5, 1.0, 2.0],
             "hands": [0, 0, 0], "frames": int(14 * FPS)}
    analysis = _core.motion.analyse([piece], None, FPS)
    peaks = {h: getattr(analysis.pieces[0], h).peak_times_s for h in ("left", "right")}
    truth = scoring.takes_truth(piece, peaks, 14.0, FPS)
    # Take k covers music from start + trim_start - offset to its last frame - trim_end - offset.
    last = (400 - 1) / FPS
    lo = max(0.0 + ts - off for ts, off in zip(piece["trim_start_s"], offsets))
    hi = min(last - te - off for te, off in zip(piece["trim_end_s"], offsets))
    assert truth.first == int(np.ceil(lo * FPS - 1e-9))
    assert truth.span == (truth.first / FPS, int(np.floor(hi * FPS + 1e-9)) / FPS)
    # The takes' own motion scored against them: take 0 is, for k = 0, the
    # ceiling term itself, and its peaks match the others' closely.
    grid = np.arange(int(14 * FPS)) / FPS + offsets[0]
    on_grid = np.column_stack([np.interp(grid, np.arange(400) / FPS, np.asarray(takes[0].left)[:, a])
                               for a in range(3)])
    own = _core.Take(fps=FPS, left=on_grid, right=on_grid.copy())
    t = truth.score_motion(own, np.random.default_rng(0))
    assert t.n == 6 and t.normalised_f1() > 0.9 and t.reach_fraction() > 0.9
    # Peaks elsewhere than the performer's score about chance.
    shifted = scoring.Tally()
    for hand in ("left", "right"):
        shifted.add(truth.score(np.asarray(peaks_at) + 0.45, None, np.random.default_rng(0), hand))
    assert -0.3 < shifted.normalised_f1() < 0.2
    # With one take of a hand there is nothing to compare with.
    one = dict(piece, hands=[1, 2, 2])
    assert set(scoring.takes_truth(one, peaks, 14.0, FPS).hands) == {"right"}
    two = {key: (v[:2] if isinstance(v, list) else v) for key, v in piece.items()}
    assert scoring.takes_truth(dict(two, hands=[1, 2]), peaks, 14.0, FPS) is None
    # A take synced past the piece covers none of it and is left out, as the
    # analysis leaves it out; the others are scored as before.
    far = dict(piece, takes=takes + [takes[0]], offset_s=offsets + [100.0], trim_start_s=piece["trim_start_s"] + [0.0],
               trim_end_s=piece["trim_end_s"] + [0.0], hands=[0, 0, 0, 0])
    far_peaks = {h: list(peaks[h]) + [[]] for h in peaks}
    kept = scoring.takes_truth(far, far_peaks, 14.0, FPS)
    assert kept.span == truth.span and len(kept.hands["left"]["own"]) == 3
    # Fewer seconds covered by all the takes than can be scored.
    late = dict(piece, offset_s=[0.5, 1.0, -9.0])
    assert scoring.takes_truth(late, peaks, 14.0, FPS) is None
