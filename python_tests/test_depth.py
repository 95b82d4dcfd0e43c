"""Depth (issue 12, "flat motion"): the examples' peaks out of the frontal
plane are learned (motion analysis, the model file) and kept by generation
with the fidelity preset, leaving the peaks' times and distances as they
are; the thesis preset stays in the frontal plane. A small model is trained
in the test on the bundled synthetic example set."""

import json
import os

import numpy as np
import pytest

from midimotion import _core, generation
from midimotion.training import preset_params

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
EXAMPLES = os.path.join(REPO, "examples", "synthetic", "examples.json")
HELDOUT = os.path.join(REPO, "examples", "synthetic", "songs", "synthetic_heldout.mid")


def _model(preset):
    from midimotion.examples import ExampleSet
    from midimotion.training import train_example_set

    if not os.path.exists(EXAMPLES):
        pytest.skip("the bundled synthetic example set is missing")
    music, motion, learn = preset_params(preset, learn={"max_iterations": 40})
    return train_example_set(ExampleSet.load(EXAMPLES), music, motion, learn)


@pytest.fixture(scope="module")
def models():
    return {p: _model(p) for p in ("thesis", "fidelity")}


@pytest.fixture(scope="module")
def track():
    song = _core.io.read_midi(HELDOUT)
    return next(t for t in song.tracks if len(t.notes))


def test_the_examples_depth_is_in_the_model_and_its_file(models):
    m = models["fidelity"]
    for side in ("left", "right"):
        h = m.hand(side)
        assert h.depth_sd_rad > np.radians(1.0), (side, np.degrees(h.depth_sd_rad))  # the set reaches forward a bit
        assert abs(h.depth_mean_rad) < np.radians(30.0)
    again = _core.learn.Model.from_json(m.to_json(), "again.json")
    assert again.left.depth_mean_rad == m.left.depth_mean_rad and again.right.depth_sd_rad == m.right.depth_sd_rad
    # A file of an earlier build has no depth: it loads flat.
    doc = json.loads(m.to_json())
    for side in ("left", "right"):
        doc["hands"][side].pop("depth_mean_rad")
        doc["hands"][side].pop("depth_sd_rad")
    old = _core.learn.Model.from_json(json.dumps(doc), "old.json")
    assert old.left.depth_mean_rad == 0.0 and old.left.depth_sd_rad == 0.0
    doc["hands"]["left"]["depth_sd_rad"] = -0.1
    with pytest.raises(_core.MidiMotionError) as err:
        _core.learn.Model.from_json(json.dumps(doc), "bad.json")
    assert err.value.field == "hands.left.depth_sd_rad"


def _generate(model, track, depth=-1):
    p = _core.GenerateParams(seed=4, depth=depth)
    return generation.generate(model, track.notes, track.program, p, duration_s=20.0)


def test_the_fidelity_preset_leaves_the_frontal_plane_and_the_thesis_stays_in_it(models, track):
    for preset, leaves in (("thesis", False), ("fidelity", True)):
        m = models[preset]
        for side, hand in (("left", 0), ("right", 1)):
            z = np.asarray(getattr(_generate(m, track).take, side))[:, 2] - m.hand(side).centre[2]
            if leaves:
                assert np.ptp(z) > 0.01, (preset, side, np.ptp(z))
            else:
                np.testing.assert_allclose(z, 0.0, atol=1e-12)


def test_depth_changes_no_peak_time_and_no_peak_distance_from_the_centre(models, track):
    # Control points: rest, peak, minimum, peak, ..., peak, rest. The fidelity
    # model swings: each minimum is the centre in the frontal plane, at its
    # two peaks' mean depth.
    m = models["fidelity"]
    flat, deep = _generate(m, track, depth=0), _generate(m, track, depth=1)
    for side in ("left", "right"):
        np.testing.assert_array_equal(flat.peak_times_s[side], deep.peak_times_s[side])
        a, b = flat.hands[side], deep.hands[side]
        np.testing.assert_array_equal(a["control_times_s"], b["control_times_s"])
        centre = np.asarray(m.hand(side).centre)
        pa, pb = np.asarray(a["control_points"]) - centre, np.asarray(b["control_points"]) - centre
        assert len(pb) >= 5
        peaks, minima = slice(1, -1, 2), slice(2, -1, 2)
        np.testing.assert_allclose(np.linalg.norm(pb[peaks], axis=1), np.linalg.norm(pa[peaks], axis=1), atol=1e-12)
        np.testing.assert_allclose(pb[minima, :2], 0.0, atol=1e-12)
        np.testing.assert_allclose(pb[minima, 2], 0.5 * (pb[1:-2:2, 2] + pb[3:-1:2, 2]), atol=1e-12)
        assert np.abs(pb[peaks, 2]).max() > 0.005
    # -1 is the model's preset: the fidelity model's depth is on.
    auto = _generate(m, track)
    np.testing.assert_array_equal(np.asarray(auto.take.left), np.asarray(deep.take.left))
