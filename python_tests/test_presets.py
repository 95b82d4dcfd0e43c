"""Training presets (issue 10): ``thesis`` is the thesis's method exactly,
``fidelity`` (the default) adds note-level cues, per-piece normalisation,
weight decay and rate-following candidate peaks; ``causal`` (issue 15) is
fidelity on the music heard so far only, for Live Dance; the held-out check
says how well a model predicts music it did not train on."""

import json

import numpy as np
import pytest

from midimotion import _core
from midimotion.generation import generate
from midimotion.training import (DEFAULT_PRESET, PRESETS, held_out, held_out_lines, prepare, preset_of,
                                 preset_params, train_prepared)

from test_learning_fidelity import PITCH_FOLLOWER, example_set


def small_set(pieces=(1, 2, 3)):
    return example_set(PITCH_FOLLOWER, list(pieces), 7)


def learn(**kw):
    d = dict(fps=30.0, max_iterations=40, seed=5, threads=1)
    d.update(kw)
    return _core.LearnParams(**d)


def with_preset(name, **kw):
    music, motion, lp = preset_params(name, learn=learn(**kw))
    return prepare(small_set(), music, motion, lp)


def test_thesis_preset_trains_and_generates_as_the_spec_defaults_bit_for_bit():
    # The SPEC defaults of every parameter struct are the thesis's method; the
    # thesis preset must leave every one of them as it is.
    music, motion, lp = preset_params("thesis", learn=learn())
    for got, cls in ((music, _core.MusicParams), (motion, _core.MotionParams)):
        assert got.to_dict() == cls().to_dict()
    assert lp.to_dict() == learn().to_dict()
    a = train_prepared(prepare(small_set(), music, motion, lp))
    b = train_prepared(prepare(small_set(), learn=learn()))
    ja, jb = json.loads(a.to_json()), json.loads(b.to_json())
    for key in ("music", "motion", "learn", "window_frames", "hands"):  # all but the timings
        assert ja[key] == jb[key], key
    assert preset_of(a) == "thesis"
    notes, program, _ = small_set().pieces[0].load_notes()
    g0 = generate(a, notes, program, _core.GenerateParams(fps=30.0, seed=3))
    g1 = generate(a, notes, program, _core.GenerateParams(fps=30.0, seed=3, peak_sampling=0))
    assert np.array_equal(np.asarray(g0.take.left), np.asarray(g1.take.left))
    # A model file written before the presets existed (no note_cues,
    # piece_normalise, preset) is a thesis model and generates the same motion.
    doc = json.loads(a.to_json())
    for stage, field in (("music", "note_cues"), ("music", "piece_normalise"), ("music", "metric_cues"),
                         ("motion", "hump_windows"), ("learn", "preset")):
        del doc[stage][field]
    old = _core.learn.Model.from_json(json.dumps(doc), "old.json")
    g2 = generate(old, notes, program, _core.GenerateParams(fps=30.0, seed=3))
    assert np.array_equal(np.asarray(g0.take.right), np.asarray(g2.take.right))


def test_fidelity_preset_is_the_default_and_generation_follows_the_models_preset():
    assert DEFAULT_PRESET == "fidelity" and set(PRESETS) == {"thesis", "fidelity", "causal"}
    m = train_prepared(with_preset("fidelity"))
    assert preset_of(m) == "fidelity"
    assert m.music.note_cues == 1 and m.music.piece_normalise == 1 and m.learn.weight_decay == 0.01
    assert m.music.metric_cues == 1 and m.learn.peak_rows == 1 and m.learn.peak_model == 1
    assert m.music.pedal_cues == 1  # the peak model's inputs only
    assert m.learn.peak_targets == 1 and m.learn.peak_context == 1
    assert m.learn.amplitude_rows == 1  # the spatial network fit at the performer's peaks
    assert m.motion.hump_windows == 1  # its targets over each peak's own oscillation
    trees = m.hand("left").temporal_trees
    assert trees["context_trees"] == m.learn.tree_rounds  # the second stage, with the neighbours
    assert trees["inputs"] == 22 + 13 + 4 + 2 and trees["trees"] == m.learn.tree_rounds and trees["nodes"] > trees["trees"]
    assert m.hand("left").spatial.inputs == 41 + 13 + 4
    notes, program, _ = small_set().pieces[0].load_notes()
    auto = generate(m, notes, program, _core.GenerateParams(fps=30.0, seed=3))
    rate = generate(m, notes, program, _core.GenerateParams(fps=30.0, seed=3, peak_sampling=1))
    thesis = generate(m, notes, program, _core.GenerateParams(fps=30.0, seed=3, peak_sampling=0))
    assert np.array_equal(np.asarray(auto.take.left), np.asarray(rate.take.left))
    assert not np.array_equal(np.asarray(auto.take.left), np.asarray(thesis.take.left))
    with pytest.raises(_core.MidiMotionError):
        preset_params("nonsense")


def test_fidelity_learns_peaks_at_the_onset_groups_and_predicts_them_only_there():
    prepared = with_preset("fidelity")
    m = train_prepared(prepared)
    rows = at_peaks = 0
    for piece in prepared.pieces:
        f = piece.features
        frames = np.asarray(piece.data.onset_frames)
        left = piece.hand_targets("left")
        at_peaks += int(np.count_nonzero(left["valid"].astype(bool) & (left["peak"] >= 0.5)))
        # The onset frames are the groups' onsets on the frame grid (halves
        # rounded up), once each.
        expected = np.unique(np.floor(np.asarray(f.onset_groups_s) * f.fps + 0.5).astype(int))
        assert np.array_equal(frames, expected[(expected >= 0) & (expected < piece.frames)])
        rows += int(np.count_nonzero(piece.hand_targets("left")["valid"][frames]))
        peak = np.asarray(m.predicted_curves("left", f)["peak"])
        # Held on each onset frame and the frames within peak_dt of it (as a
        # target marks a peak on a frame).
        half = int(np.floor(m.motion.peak_dt_s * f.fps + 1e-9))
        near = np.min(np.abs(np.arange(piece.frames)[:, None] - frames[None, :]), axis=1) <= half
        assert np.all(peak[~near] == 0.0) and peak[near].max() > 0.0
        # The groups of these pieces lie further apart than 2 peak_dt, so each
        # onset frame holds its own group's output (overlaps: the C++ tests).
        assert np.min(np.diff(np.asarray(f.onset_groups_s))) > 2 * m.motion.peak_dt_s
        # At the onset frames: the peak model's output there (with the second
        # stage, learn.peak_context 1, which sees the first's at the neighbours).
        at = np.asarray(m.onset_peaks("left", f.temporal, frames, f.fps))
        assert np.array_equal(peak[frames], at)
        first = np.clip(np.asarray(m.predict("left", f.spatial, f.temporal)["peak"])[frames], 0, 1)
        assert not np.array_equal(at, first)
    assert m.report["left"]["temporal"]["rows"] == rows
    # learn.amplitude_rows 1: the spatial network at the frames of the performer's peaks.
    assert 0 < m.report["left"]["spatial"]["rows"] == at_peaks
    # The report's coverage counts the hand's usable frames, not the rows a
    # network took from them, and this set covers more than the minimum.
    from midimotion import training
    usable = sum(int(np.count_nonzero(p.hand_targets("left")["valid"])) for p in prepared.pieces)
    assert training.coverage(m)["left"]["rows"] == m.report["left"]["usable_frames"] == usable > at_peaks
    assert training.coverage_warnings(m) == []


def test_fidelity_counts_each_peak_once_at_its_nearest_onset_group():
    # learn.peak_targets 1: the peak model's target at a group is the
    # fraction of covering takes with a peak whose nearest group it is
    # (within peak_dt), computed here from the analysis' own peak times.
    prepared = with_preset("fidelity")
    dt = prepared.motion.peak_dt_s
    for piece in prepared.pieces:
        groups = np.asarray(piece.features.onset_groups_s)
        frames = np.asarray(piece.data.onset_frames)
        hand = piece.targets.left
        count = np.zeros(len(frames))
        for times in hand.peak_times_s:
            hit = set()
            for t in np.asarray(times):
                g = int(np.argmin(np.abs(groups - t)))  # the earlier at a tie, as argmin
                f = int(np.floor(groups[g] * piece.features.fps + 0.5))  # halves up, as onset_frames
                if abs(groups[g] - t) <= dt and f in frames:
                    hit.add(int(np.searchsorted(frames, f)))
            for k in hit:
                count[k] += 1
        covering = np.asarray(hand.takes_covering)[frames]
        want = np.where(covering > 0, np.minimum(1.0, count / np.maximum(covering, 1)), 0.0)
        got = piece.data.onset_peak("left")
        assert np.allclose(got, want, atol=1e-12) and got.max() > 0.0


def test_held_out_check_scores_left_out_pieces_and_warns_in_words():
    h = held_out(with_preset("fidelity"))
    assert h["folds"] == 3 and h["pieces"] == 3
    # The pitch follower's leaps are learnable: well above chance on left-out
    # pieces, in the generated motion (3 takes, 2 hands, 2 seeds per piece)
    # as in the networks' predictions.
    assert h["scored"] == 3 * 3 * 2 * 2
    assert h["peak_f1"] > 0.7 and h["reach"] > 0.3 and h["peak_auc"] > 0.7, h
    lines = held_out_lines(h)
    assert lines[1] == "  peaks follow the performer %s (%.2f)" % (h["peaks_text"], h["peak_f1"])
    assert "as consistent as the performer's own takes" in lines[3] and "AUC" in lines[4]
    assert not any("Too few pieces" in w for w in h["warnings"])
    one = held_out(prepare(small_set([1]), *preset_params("fidelity", learn=learn())))
    assert one["folds"] == 2 and "half" in held_out_lines(one)[0]
    assert any("Too few pieces (1)" in w for w in one["warnings"])
    # One take of a piece: no performer's consistency to score the motion
    # against; the words are the networks'.
    es = small_set()
    for piece in es.pieces:
        del piece.takes[1:]
    single = held_out(prepare(es, *preset_params("fidelity", learn=learn())))
    assert single["scored"] == 0 and single["peak_f1"] != single["peak_f1"]
    assert "AUC" in held_out_lines(single)[1] and any("Only one take" in w for w in single["warnings"])


def test_held_out_check_asks_progress_before_each_motion_and_keeps_a_failed_piece_as_a_warning(monkeypatch):
    from midimotion import training
    prepared = with_preset("fidelity")
    calls = []
    h = held_out(prepared, lambda step, total, error: calls.append((step, total, error)) or True)
    per = 4 * prepared.learn.max_iterations
    assert calls[-1][:2] == (3 * per, 3 * per) and all(e == e for _, _, e in calls)  # never nan
    # Esc before a piece's motion: cancelled, nothing scored.
    model = train_prepared(prepared)
    with pytest.raises(_core.MidiMotionError) as exc:
        training.generated_fidelity(model, prepared.pieces, prepared.motion, np.random.default_rng(0),
                                    keep_going=lambda: False)
    assert exc.value.kind == "cancelled"
    # A piece whose motion cannot be made: the others are scored, the check says which failed.
    real = training._dance

    def fails_on_the_first_piece(model, piece, seed):
        if piece.name == prepared.pieces[0].name:
            raise _core.MidiMotionError("no motion here")
        return real(model, piece, seed)

    monkeypatch.setattr(training, "_dance", fails_on_the_first_piece)
    failed = held_out(prepared)
    assert 0 < failed["scored"] < h["scored"]
    assert any("could not be made (%s: no motion here)" % prepared.pieces[0].name in w for w in failed["warnings"])


def test_held_out_words_come_from_each_score_that_was_measured():
    # Reach of the motion not measurable (nan) while its peaks were: the
    # reach words are the networks', without a warning the nan would give.
    from midimotion.training import _held_out_words
    out = {"peak_f1": 0.9, "reach": float("nan"), "peak_auc": 0.8, "reach_r": 0.5, "scored": 8, "warnings": []}
    _held_out_words(out, with_preset("fidelity"), True, [])
    assert out["peaks_text"] == "closely" and out["reach_text"] == "fairly well"
    assert out["warnings"] == []
    out.update(pieces=3, folds=3, live=False, peak_r=0.7, rate=1.0)
    lines = held_out_lines(out)
    assert lines[1].endswith("(0.90)") and lines[2].endswith("(r 0.50)")
    # Neither measured: said so, no number.
    out = {"peak_f1": float("nan"), "reach": float("nan"), "peak_auc": float("nan"), "reach_r": float("nan"),
           "scored": 0, "warnings": []}
    _held_out_words(out, with_preset("fidelity"), False, [])
    assert out["peaks_text"] == out["reach_text"] == "not measured"


def test_held_out_check_scores_the_generated_motion_not_only_the_networks():
    # The thesis's networks predict the pitch follower's peak(t) well on
    # left-out pieces, but its generation puts peaks on every hump of
    # peak(t) (bench/fidelity): the check must say so, as the benchmark does.
    fidelity, thesis = held_out(with_preset("fidelity")), held_out(with_preset("thesis"))
    assert thesis["peak_auc"] > 0.8
    assert thesis["peak_f1"] < fidelity["peak_f1"] - 0.4, (thesis, fidelity)
    assert thesis["peaks_text"] != "closely" and fidelity["peaks_text"] == "closely"


def test_train_command_presets_and_explicit_options(cli, tmp_path):
    manifest = str(tmp_path / "examples.json")
    small_set([1, 2]).save(manifest)
    out = str(tmp_path / "model.json")
    proc = cli("train", manifest, "-o", out, "--iterations", "20", "--threads", "1")
    m = _core.learn.load_model(out)
    assert preset_of(m) == "fidelity" and m.music.note_cues == 1
    assert "On music it did not train on" in proc.stdout and "Too few pieces (2)" in proc.stdout
    proc = cli("train", manifest, "-o", out, "--iterations", "20", "--preset", "thesis", "--weight-decay", "0.5",
               "--no-held-out")
    m = _core.learn.load_model(out)
    assert preset_of(m) == "thesis" and m.music.note_cues == 0 and m.learn.weight_decay == 0.5
    assert "did not train on" not in proc.stdout
    bad = cli("train", manifest, "-o", out, "--preset", "nonsense", check=False)
    assert bad.returncode == 2 and "preset" in bad.stderr


def test_a_hand_whose_examples_never_moved_rests_at_its_centre():
    # A performer who stood still (e.g. one who follows accents, on music
    # without any) leaves v_max = a_max = 0; generation must not fail.
    m = train_prepared(with_preset("fidelity"))
    doc = json.loads(m.to_json())
    doc["hands"]["left"]["v_max"] = 0.0
    doc["hands"]["left"]["a_max"] = 0.0
    still = _core.learn.Model.from_json(json.dumps(doc), "still.json")
    notes, program, _ = small_set().pieces[0].load_notes()
    g = generate(still, notes, program, _core.GenerateParams(fps=30.0, seed=3))
    left = np.asarray(g.take.left)
    assert g.report["trained"] == {"left": False, "right": True}
    assert np.allclose(left, left[0]) and np.allclose(left[0], np.asarray(still.hand("left").centre))


def test_weight_decay_selection_scores_each_candidate_on_left_out_pieces():
    from midimotion.training import select_weight_decay
    best, checks = select_weight_decay(with_preset("fidelity"), candidates=(0.001, 0.3))
    assert set(checks) == {0.001, 0.3} and best in checks
    assert all(h["folds"] == 3 for h in checks.values())
    score = {d: h["peak_r"] + h["reach_r"] for d, h in checks.items()}
    assert score[best] == max(score.values())


def test_causal_preset_is_fidelity_on_causal_music_inputs_and_the_model_records_it():
    music, motion, lp = preset_params("causal", learn=learn())
    f_music, f_motion, f_lp = preset_params("fidelity", learn=learn())
    assert music.to_dict() == dict(f_music.to_dict(), causal=1, pedal_cues=0)  # live: the press after an onset is unheard
    # Live: the spatial network on every frame, on SPEC's window S (each
    # peak's own oscillation measured no change live, bench/fidelity).
    assert motion.to_dict() == dict(f_motion.to_dict(), hump_windows=0)
    assert lp.to_dict() == dict(f_lp.to_dict(), preset=2, peak_rows=0, peak_model=0, peak_targets=0, peak_context=0,
                                   amplitude_rows=0)  # live: every frame
    m = train_prepared(with_preset("causal"))
    assert preset_of(m) == "causal"
    # Its held-out check scores the motion as Live Dance dances it, and says so.
    h = held_out(with_preset("causal"))
    assert h["live"] and h["scored"] > 0 and "(danced live)" in held_out_lines(h)[0]
    assert m.music.causal == 1 and m.learn.preset == 2 and m.music.note_cues == 1 and m.music.metric_cues == 1
    again = _core.learn.Model.from_json(m.to_json(), "causal.json")
    assert preset_of(again) == "causal" and again.music.causal == 1
    # The other presets keep their codes and the whole file's inputs.
    assert [preset_of(_core.learn.Model.from_json(_with_code(m, code), "m.json")) for code in (0, 1)] == [
        "thesis", "fidelity"]
    assert preset_params("fidelity")[0].causal == 0 and preset_params("thesis")[0].causal == 0


def _with_code(model, code):
    doc = json.loads(model.to_json())
    doc["learn"]["preset"] = code
    return json.dumps(doc)


def test_a_causal_model_generates_offline_as_the_fidelity_method_does():
    m = train_prepared(with_preset("causal"))
    notes, program, _ = small_set().pieces[0].load_notes()
    auto = generate(m, notes, program, _core.GenerateParams(fps=30.0, seed=3))
    rate = generate(m, notes, program, _core.GenerateParams(fps=30.0, seed=3, peak_sampling=1, amplitude_sampling=1,
                                                               peak_power=2.0, depth=1, swing=1, trim_profile=1,
                                                               peak_threshold=0.3))
    assert np.array_equal(np.asarray(auto.take.left), np.asarray(rate.take.left))


def test_train_command_takes_the_causal_preset(cli, tmp_path):
    manifest = str(tmp_path / "examples.json")
    small_set([1, 2]).save(manifest)
    out = str(tmp_path / "model.json")
    proc = cli("train", manifest, "-o", out, "--iterations", "20", "--threads", "1", "--preset", "causal",
               "--no-held-out")
    m = _core.learn.load_model(out)
    assert preset_of(m) == "causal" and m.music.causal == 1 and m.learn.weight_decay == 0.01
    assert "preset causal" in proc.stdout
    assert "causal" in cli("train", "--help").stdout
