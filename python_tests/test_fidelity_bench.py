"""A small slice of the fidelity benchmark (bench/fidelity, issue 10): two
performers of the reference family, four real pieces (45-s excerpts) in two
folds (trained on two, scored on the two others), one seed. Reads the real
MIDI of ../shared/data/midi and skips without it.

The thresholds sit well below what the slice measures (printed with -s) and
well above what a broken stage gives, so they catch a regression in
training, generation or scoring without flaking on seeds."""

import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "bench", "fidelity"))

SLICE = (("tonejs_bach_846.mid", None), ("pianomidi_chpn_op33_2_mazurka.mid", None),
         ("pfa_Mozart_Sonata_Facile_1.mid", None), ("drywetmidi_satsara1.mid", None))
PERFORMERS = ("melody", "pulse")


@pytest.fixture(scope="module")
def bench(request):
    import fidelity as fb  # noqa: E402
    folder = fb.data_dir()
    if folder is None:
        pytest.skip("../shared/data/midi is not beside this checkout (set MIDIMOTION_SHARED_MIDI); "
                    "skipping the fidelity benchmark slice")
    missing = [f for f, _ in SLICE if not os.path.exists(os.path.join(folder, f))]
    if missing:
        pytest.skip("the shared MIDI folder lacks %s" % ", ".join(missing))
    import bench_fidelity as bf  # noqa: E402
    bf.METHODS.setdefault("fidelity, no peak threshold", bf.VARIANTS["fidelity, no peak threshold"])
    results, nets, performers, seconds = bf.run(folder, PERFORMERS, seeds=1, stages=True, names=SLICE,
                                                methods=("thesis", "fidelity", "fidelity, no peak threshold"),
                                                splits=(((0, 1), (2, 3)), ((2, 3), (0, 1))), excerpt_s=45.0)
    print("\n" + bf.table(results, nets, performers))
    return results, nets


def pooled(results, method):
    import fidelity as fb
    t = fb.Tally()
    for p in PERFORMERS:
        t.add(results[method][p])
    return t


def test_scores_are_normalised_between_chance_and_the_performer(bench):
    results, _ = bench
    rand = pooled(results, "random")
    assert abs(rand.normalised_f1()) < 0.1, rand.normalised_f1()
    assert rand.ceil / rand.n > 0.6, "the performer's own takes should agree (ceiling %.2f)" % (rand.ceil / rand.n)
    assert abs(rand.reach_fraction()) < 0.3


def test_onset_sync_beats_chance(bench):
    results, _ = bench
    assert pooled(results, "onset-sync").normalised_f1() > 0.1


def test_generation_from_the_true_curves_keeps_most_of_the_timing_and_reach(bench):
    results, _ = bench
    t = pooled(results, "target curves")
    assert t.normalised_f1() > 0.4, t.normalised_f1()
    assert t.reach_fraction() > 0.4, t.reach_fraction()


def test_rate_following_peaks_keep_more_of_the_true_timing_than_the_thesis_rule(bench):
    results, _ = bench
    rate, thesis = pooled(results, "target curves, rate"), pooled(results, "target curves")
    assert rate.normalised_f1() > thesis.normalised_f1() + 0.05, (rate.normalised_f1(), thesis.normalised_f1())


def test_fidelity_preset_beats_the_thesis_on_unseen_pieces(bench):
    results, nets = bench
    fid, thesis = pooled(results, "fidelity"), pooled(results, "thesis")
    assert fid.normalised_f1() > thesis.normalised_f1() + 0.04, (fid.normalised_f1(), thesis.normalised_f1())
    auc = {m: sum(x["auc"] for p in PERFORMERS for x in nets[m][p]) / sum(len(nets[m][p]) for p in PERFORMERS)
           for m in ("fidelity", "thesis")}
    assert auc["fidelity"] > 0.6 and auc["fidelity"] > auc["thesis"] + 0.05, auc


def test_the_peak_threshold_keeps_the_performers_peaks_that_the_trees_are_unsure_of(bench):
    # On unseen music the peak trees give the performer's peaks well under 1:
    # drawn by their probability many are left out (GenerateParams.peak_threshold).
    results, _ = bench
    fid, plain = pooled(results, "fidelity"), pooled(results, "fidelity, no peak threshold")
    assert fid.rate_ratio() > plain.rate_ratio() + 0.1, (fid.rate_ratio(), plain.rate_ratio())
    # ... without losing timing (on the whole benchmark it gains 0.07).
    assert fid.normalised_f1() > plain.normalised_f1() - 0.03, (fid.normalised_f1(), plain.normalised_f1())


def test_excerpts_keep_the_beat_grid_and_the_pulse_performer_calls_strong_beats():
    # The metric habit of the family needs the tempo map and time signatures
    # to reach the excerpts' notes: the Satie sarabande is in 3/4, its
    # chords mostly on the beat.
    import numpy as np
    import fidelity as fb
    from midimotion import _core
    folder = fb.data_dir()
    if folder is None or not os.path.exists(os.path.join(folder, "drywetmidi_satsara1.mid")):
        pytest.skip("../shared/data/midi/drywetmidi_satsara1.mid is not there; skipping the beat-grid check")
    piece = fb.ExcerptPiece("satie", os.path.join(folder, "drywetmidi_satsara1.mid"), None, 45.0)
    notes, program, _ = piece.load_notes()
    meter = notes.meter
    assert len(meter) > 30 and set(np.asarray(meter.beats_in_bar).tolist()) == {3}
    assert float(np.asarray(meter.beat_s)[0]) <= 0.0  # shifted onto the excerpt's timeline
    habits = dict(fb.PERFORMERS["pulse"])
    with_metre = np.asarray(_core.motion.perform_plan(notes, program, habits, 1, fb.FPS, -1, 0.0)["called_s"])
    habits["metric_weight"] = 0.0
    without = np.asarray(_core.motion.perform_plan(notes, program, habits, 1, fb.FPS, -1, 0.0)["called_s"])
    downbeats = np.asarray(meter.beat_s)[np.asarray(meter.beat_in_bar) == 0]

    def on_downbeats(calls):
        return np.mean(np.min(np.abs(calls[:, None] - downbeats[None, :]), axis=1) < 0.05)
    assert len(with_metre) > len(without)
    assert on_downbeats(with_metre) > on_downbeats(without) + 0.1, (on_downbeats(with_metre), on_downbeats(without))


def test_the_pedal_cues_let_the_peak_model_follow_a_pedalling_performer():
    # The pedalling performer peaks where a pedal press follows an onset;
    # trained on one piece with a pedal, scored on another: with the pedal
    # cues (the fidelity preset) its timing carries over, without them the
    # model cannot tell those onsets from the others.
    import fidelity as fb
    import bench_fidelity as bf
    folder = fb.data_dir()
    names = fb.PEDAL_PIECES[:2]
    if folder is None or any(not os.path.exists(os.path.join(folder, f)) for f, _ in names):
        pytest.skip("../shared/data/midi lacks the pedal pieces (%s); skipping the pedal check"
                    % ", ".join(f for f, _ in names))
    bf.METHODS.setdefault("fidelity, no pedal cues", bf.VARIANTS["fidelity, no pedal cues"])
    results, _nets, _p, _s = bf.run(folder, ["pedalling"], seeds=1, names=names, splits=(((0,), (1,)), ((1,), (0,))),
                                    methods=("fidelity", "fidelity, no pedal cues"), excerpt_s=45.0,
                                    family=fb.PEDAL_PERFORMERS)
    with_cues = results["fidelity"]["pedalling"].normalised_f1()
    without = results["fidelity, no pedal cues"]["pedalling"].normalised_f1()
    print("pedalling performer, peak F1 with / without the pedal cues: %.2f / %.2f" % (with_cues, without))
    assert with_cues > without + 0.15, (with_cues, without)


def test_generation_from_the_true_curves_makes_no_motion_peaks_of_its_own(bench):
    # Untrimmed, from the performer's own curves, the generated motion has
    # about as many motion peaks as the performer (the thesis's one-sided
    # geometry made about 1.45 times as many: each minimum point was a maximum of
    # dist from the motion's own mean), most of them on the performer's.
    results, _ = bench
    t = pooled(results, "target curves, rate, no trimming")
    assert 0.7 < t.rate_ratio() < 1.2, t.rate_ratio()
    assert t.normalised_f1() > 0.7, t.normalised_f1()
