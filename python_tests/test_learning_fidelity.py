"""Learning fidelity (issue 4): two performers that differ in one habit only
-- one peaks on loudness accents and ignores pitch, the other on melodic high
points reached by a leap and ignores loudness -- are each learned from some
pieces; on pieces neither model has seen, each model's predicted peak(t)
must match its own performer's peak probability far better than the other
model does. This is the thesis's central claim, made a test.

The pieces are composed so that the two cues are independent: a melody that
drifts down by steps and leaps up at random moments, with soft notes and
loud accents at other random moments. The motion is SYNTHETIC (the
reference performer of the native core).
"""


import numpy as np
import pytest

from midimotion import _core
from midimotion.examples import ExampleSet, Piece, TakeRef
from midimotion.training import prepare, train_prepared
from smf_bytes import legato_smf

FPS = 30.0
STEP_S = 0.25          # one note every eighth at 120 bpm
# The songs are smf_bytes.legato_smf: 120 bpm, an eighth (STEP_S) 240 ticks at 480 a beat.
TRAIN_PIECES = 4
TEST_PIECES = 2
TAKES = 3
PIECE_S = 60.0

LOUDNESS_FOLLOWER = {"loudness_accent_weight": 1.0, "pitch_leap_weight": 0.0}
PITCH_FOLLOWER = {"loudness_accent_weight": 0.0, "pitch_leap_weight": 1.0}


def compose(seed):
    """(onsets, pitches, velocities): leaps and accents at independent random times."""
    rng = np.random.default_rng(seed)
    n = int(PIECE_S / STEP_S)
    pitch, vel = np.empty(n, dtype=int), np.full(n, 30, dtype=int)
    p, next_leap, next_accent = 70, rng.integers(6, 14), rng.integers(6, 14)
    for i in range(n):
        if i == next_leap:
            p += 7
            next_leap = i + rng.integers(6, 17)
        elif i % 2 == 0:
            p -= 1  # a slow stepwise descent: no pitch maxima between leaps
        p = int(np.clip(p, 45, 95))
        pitch[i] = p
        if i == next_accent:
            vel[i] = 115
            next_accent = i + rng.integers(6, 17)
    return np.arange(n) * STEP_S, pitch, vel


def example_set(habits, seeds, take_seed):
    pieces = []
    for s in seeds:
        _on, pitch, vel = compose(s)
        piece = Piece("piece %d" % s, legato_smf(pitch, vel), track=0)
        notes, program, _dur = piece.load_notes()
        for k in range(TAKES):
            offset = 0.5 + 0.1 * k
            take = _core.motion.perform(notes, program, habits, take_seed * 1000 + s * 10 + k, FPS, -1, offset)
            piece.takes.append(TakeRef(take=take, offset_s=offset, trim_start_s=1.0, trim_end_s=0.5))
        pieces.append(piece)
    return ExampleSet(fps=FPS, pieces=pieces)


def learn_params():
    return _core.LearnParams(fps=FPS, max_iterations=200, seed=3, threads=0)


def peak_curves(model, prepared):
    """Per unseen piece and hand: (predicted peak, true peak, valid mask)."""
    out = []
    for piece in prepared.pieces:
        f = piece.features
        for hand in ("left", "right"):
            truth = piece.hand_targets(hand)
            pred = model.predict(hand, f.spatial, f.temporal)["peak"]
            out.append((pred, truth["peak"], truth["valid"].astype(bool)))
    return out


def agreement(model, prepared):
    """Correlation and mean cross-entropy of the model's peak(t) against the
    performer's peak probability, over the valid frames of all unseen pieces."""
    pred = np.concatenate([p[m] for p, _t, m in peak_curves(model, prepared)])
    true = np.concatenate([t[m] for _p, t, m in peak_curves(model, prepared)])
    corr = float(np.corrcoef(pred, true)[0, 1])
    y = np.clip(pred, 1e-9, 1 - 1e-9)
    ce = float(np.mean(-(true * np.log(y) + (1 - true) * np.log(1 - y))))
    return corr, ce


@pytest.fixture(scope="module")
def fidelity():
    train_seeds = list(range(1, TRAIN_PIECES + 1))
    test_seeds = list(range(101, 101 + TEST_PIECES))
    performers = {"loudness": LOUDNESS_FOLLOWER, "pitch": PITCH_FOLLOWER}
    models, unseen = {}, {}
    for name, habits in performers.items():
        models[name] = train_prepared(prepare(example_set(habits, train_seeds, 1), learn=learn_params()))
        unseen[name] = prepare(example_set(habits, test_seeds, 2), learn=learn_params())
    table = {(m, p): agreement(models[m], unseen[p]) for m in performers for p in performers}
    print("\nlearning fidelity on %d unseen pieces (model -> performer: correlation, cross-entropy)" % TEST_PIECES)
    for (m, p), (corr, ce) in sorted(table.items()):
        print("  %-8s model -> %-8s performer: r = %.3f, CE = %.4f" % (m, p, corr, ce))
    return table


def test_each_model_predicts_its_own_performer_far_better(fidelity):
    for own, other in (("loudness", "pitch"), ("pitch", "loudness")):
        r_own, ce_own = fidelity[(own, own)]
        r_other, ce_other = fidelity[(other, own)]
        assert r_own > 0.5, "the %s model does not predict its own performer (r = %.3f)" % (own, r_own)
        assert r_own > r_other + 0.3, (
            "on the %s performer: own model r = %.3f, other model r = %.3f" % (own, r_own, r_other))
        assert ce_own < ce_other, (
            "on the %s performer: own model CE = %.4f, other model CE = %.4f" % (own, ce_own, ce_other))


def test_the_two_performers_really_differ(fidelity):
    # The other performer's model is close to uninformative about this one.
    assert abs(fidelity[("pitch", "loudness")][0]) < 0.3
    assert abs(fidelity[("loudness", "pitch")][0]) < 0.3
