"""The live generator's bindings (``_core.generate.LiveDance`` and
``causal_run``, generate/live.h): the shapes of what they return, that a
dance fed note by note equals the offline causal run, MIDI messages in
either form, and errors naming the field. A small causal model (preset 2,
causal music features) is trained in the test on the bundled synthetic
example set, as test_rig_generation trains its model."""

import os

import numpy as np
import pytest

from midimotion import MidiMotionError, _core
from test_rig_generation import EXAMPLES, _blender_rig, _params

gen = _core.generate
ROLES = ("left_upper_arm", "left_forearm", "left_hand", "right_upper_arm", "right_forearm", "right_hand")
MODES = ("QUATERNION", "XYZ", "YXZ", "QUATERNION", "ZXY", "XZY")


@pytest.fixture(scope="module")
def model():
    if not os.path.exists(EXAMPLES):
        pytest.skip("the bundled synthetic example set is missing")
    from midimotion.examples import ExampleSet
    from midimotion.training import train_example_set

    music = _core.MusicParams()
    music.causal = 1
    learn = _core.LearnParams(max_iterations=40)
    learn.preset = 2
    return train_example_set(ExampleSet.load(EXAMPLES), music=music, learn=learn)


def _notes():
    """Eight seconds of notes made in memory: a rising and falling line with chords."""
    on, off, pitch, vel = [], [], [], []
    t = 0.25
    for k in range(24):
        chord = 3 if k % 5 == 0 else 1
        for c in range(chord):
            on.append(t + 0.004 * c)
            off.append(t + 0.25)
            pitch.append(55 + (k * 5) % 17 + 4 * c)
            vel.append(60 + (k * 13) % 60)
        t += 0.3 if k % 7 else 0.9
    return _core.NoteArrays(np.array(on), np.array(off), np.array(pitch), np.array(vel))


def _events(notes):
    """(time, kind, pitch, velocity) in the order causal_run feeds them: ons first at equal times."""
    ev = [(t, 0, p, v) for t, p, v in zip(notes.onset_s, notes.pitch, notes.velocity)]
    ev += [(t, 1, p, 0) for t, p in zip(notes.offset_s, notes.pitch)]
    return sorted(ev, key=lambda e: (e[0], e[1], e[2]))


def test_causal_run_returns_positions_peaks_bones_modes_and_counts(model):
    notes = _notes()
    rig = gen.RigAtRest(**_blender_rig())
    r = gen.causal_run(model, notes, _params(), rig=rig)
    n = int(np.ceil(max(notes.offset_s) * 30.0 - 1e-9)) + 1
    assert r["left"].shape == (n, 3) and r["right"].shape == (n, 3)
    assert isinstance(r["peak_times_s"], list) and len(r["peak_times_s"]) == 2
    assert all(isinstance(p, list) for p in r["peak_times_s"])
    assert sorted(r["bones"]) == sorted(ROLES) and sorted(r["modes"]) == sorted(ROLES)
    for role, mode in zip(ROLES, MODES):
        assert r["modes"][role] == mode
        assert r["bones"][role].shape == (n, 4 if mode == "QUATERNION" else 3)
    assert set(r["report"]) == {"left", "right", "late"} and r["report"]["late"] == 0
    for side, peaks in zip(("left", "right"), r["peak_times_s"]):
        counts = r["report"][side]
        assert counts["candidates"] == counts["peaks"] + counts["trimmed"]
        assert counts["peaks"] == len(peaks) > 0
    assert np.ptp(r["left"][:, 2]) > 0.0  # preset 2 generates as fidelity: peaks out of the frontal plane
    # Without a rig: positions only; frames given.
    plain = gen.causal_run(model, notes, _params(), frames=40)
    assert plain["left"].shape == (40, 3) and plain["bones"] == {} and plain["modes"] == {}


def test_a_dance_fed_note_by_note_equals_the_causal_run(model):
    notes = _notes()
    rig = gen.RigAtRest(**_blender_rig())
    offline = gen.causal_run(model, notes, _params(), rig=rig)
    live = gen.LiveDance(model, _params(), rig=rig)
    assert live.frames == 0 and live.fps == 30.0 and live.time_s == pytest.approx(-1.0 / 30.0)
    events, k, tick = _events(notes), 0, 0.0
    end_s = (offline["left"].shape[0] - 1) / 30.0
    while tick < end_s:
        while k < len(events) and events[k][0] <= tick:
            t, kind, pitch, vel = events[k]
            assert (live.note_off(t, pitch) if kind else live.note_on(t, pitch, vel)) is False
            k += 1
        before = live.frames
        assert live.advance(tick) == live.frames - before
        tick += 0.037
    for t, kind, pitch, vel in events[k:]:
        live.note_off(t, pitch) if kind else live.note_on(t, pitch, vel)
    live.advance(end_s)
    got = live.result()
    for key in ("left", "right"):
        np.testing.assert_allclose(got[key], offline[key], rtol=0, atol=1e-12)
    assert got["peak_times_s"] == offline["peak_times_s"]
    for role in ROLES:
        np.testing.assert_allclose(got["bones"][role], offline["bones"][role], rtol=0, atol=1e-12)
    cur = live.current()
    assert cur["frame"] == live.frames - 1 and cur["time_s"] == pytest.approx(cur["frame"] / 30.0)
    assert cur["left"].shape == (3,) and cur["right"].shape == (3,)
    np.testing.assert_array_equal(cur["left"], got["left"][-1])
    for role, mode in zip(ROLES, MODES):
        np.testing.assert_array_equal(cur["bones"][role], got["bones"][role][-1])


def test_feed_takes_a_messages_dict_or_a_list_and_counts_late_events(model):
    script = [(0.5, 0x90, 60, 100), (0.5, 0x90, 64, 90), (0.7, 0xB0, 64, 127), (0.9, 0x80, 60, 0),
              (1.1, 0x90, 64, 0), (1.5, 0x90, 67, 80)]
    as_list = gen.LiveDance(model, _params())
    assert as_list.feed(script) == 0
    as_dict = gen.LiveDance(model, _params())
    columns = {"time_s": np.array([m[0] for m in script]), "status": np.array([m[1] for m in script]),
               "data1": np.array([m[2] for m in script]), "data2": np.array([m[3] for m in script])}
    assert as_dict.feed(columns) == 0
    for d in (as_list, as_dict):
        assert d.advance(3.0) == 91
    np.testing.assert_array_equal(as_list.result()["left"], as_dict.result()["left"])
    # Behind the computed frames: moved and counted.
    assert as_list.feed([(1.0, 0x90, 62, 70), (2.0, 0x80, 62, 0)]) == 2
    assert as_list.note_on(0.1, 50, 60) is True
    assert as_list.result()["report"]["late"] == 3


def test_errors_name_the_field(model):
    live = gen.LiveDance(model, _params())
    with pytest.raises(MidiMotionError) as err:
        live.current()
    assert err.value.field == "frame"
    for call, field in ((lambda: live.note_on(0.5, 200, 90), "pitch"), (lambda: live.note_on(0.5, 60, 0), "velocity"),
                        (lambda: live.note_off(float("nan"), 60), "t_s"), (lambda: live.advance(float("nan")), "t_s"),
                        (lambda: live.advance(1e12), "t_s"),
                        (lambda: live.feed([(0.5, 0x90, 60)]), "messages[0]"),
                        (lambda: live.feed([(0.5, 0x90, 300, 1)]), "messages[0]"),
                        (lambda: live.feed({"time_s": [0.5]}), "status"),
                        (lambda: live.feed(3), "messages")):
        with pytest.raises(MidiMotionError) as err:
            call()
        assert err.value.field == field
    assert live.frames == 0
    with pytest.raises(MidiMotionError) as err:
        gen.LiveDance(model, {"fps": 0.0})
    assert err.value.field == "GenerateParams.fps"
    with pytest.raises(MidiMotionError) as err:
        gen.causal_run(model, _notes(), _params(), frames=-2)
    assert err.value.field == "frames"
    with pytest.raises(MidiMotionError) as err:
        gen.causal_run(model, _core.NoteArrays(np.array([2.0]), np.array([1.0]), np.array([60]), np.array([90])))
    assert err.value.field in ("notes[0]", "offset_s")
