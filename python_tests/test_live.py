"""Live Dance from Python (issue 15): a LiveSession on the fake keyboard,
stepped frame by frame on a simulated clock, computes what the offline causal
run (``_core.generate.causal_run``) computes on the notes it kept, within
1e-9 (hand positions, peaks and the rig's bone rotations); its song is the
keyboard's script and reads back from a MIDI file; on the real clock it
keeps up with the timeline; a vanished keyboard keeps what was played."""

import numpy as np
import pytest

from midimotion import _core
from midimotion.live import LiveSession
from midimotion.training import prepare, preset_params, train_prepared

from test_learning_fidelity import PITCH_FOLLOWER, example_set

cap = _core.capture
FPS = 30.0
ROLES = ("left_upper_arm", "left_forearm", "left_hand", "right_upper_arm", "right_forearm", "right_hand")


@pytest.fixture(scope="module")
def model():
    """A small model trained with the causal preset (plumbing, not quality)."""
    lp = _core.LearnParams(fps=FPS, max_iterations=30, seed=5, threads=1)
    return train_prepared(prepare(example_set(PITCH_FOLLOWER, [1, 2], 7), *preset_params("causal", learn=lp)))


def _params(seed=4):
    return _core.GenerateParams(fps=FPS, seed=seed)


def _script():
    return cap.fake_midi_script(notes=20, step_s=0.23, start_s=0.3)


def _script_notes(script):
    """(timeline onset, pitch) of each scripted note-on (the fake starts at timeline 0)."""
    return [(float(t), int(p)) for t, st, p, v in zip(script["time_s"], script["status"], script["data1"],
                                                      script["data2"]) if st & 0xF0 == 0x90 and v > 0]


def _stepped(model, rig, frames, script):
    """A session on a simulated clock: the fake plays its whole script at once
    (its sleeps move the clock), then tick() steps the timeline frame by frame."""
    s = LiveSession.open("fake", script=script, clock=cap.SimulatedClock(5.0))
    s.start(model, _params(), rig=rig)
    assert s.recorder.wait(10.0) and s.status()["state"] == "ended"
    ticks = [s.tick(i / FPS) for i in range(frames)]
    return ticks, s.stop(bpm=100.0)


def test_stepped_frame_by_frame_it_dances_as_the_offline_causal_run(model):
    rig = _core.generate.RigAtRest.bvh_arms((0.6, 0.6))
    frames = int(6.0 * FPS)
    script = _script()
    ticks, out = _stepped(model, rig, frames, script)
    assert [t["frame"] for t in ticks] == list(range(frames))
    assert [t["time_s"] for t in ticks] == pytest.approx([i / FPS for i in range(frames)], abs=1e-12)
    assert out["late"] == 0 and out["motion"]["report"]["late"] == 0
    notes = out["song"].tracks[0].notes
    # The song is the script, at its exact times (the recorder keeps seconds).
    exact = _script_notes(script)
    assert [int(p) for p in notes.pitch] == [p for _, p in exact]
    assert np.abs(np.asarray(notes.onset_s) - [t for t, _ in exact]).max() < 1e-9
    ref = _core.generate.causal_run(model, notes, _params(), frames=frames, rig=rig)
    got = out["motion"]
    for side in ("left", "right"):
        live, offline = np.asarray(got[side]), np.asarray(ref[side])
        assert live.shape == offline.shape == (frames, 3)
        assert np.abs(live - offline).max() <= 1e-9, side
        # Each tick gave the newest frame of that history.
        assert np.abs(np.array([t[side] for t in ticks]) - live).max() <= 1e-12
    for live, offline in zip(got["peak_times_s"], ref["peak_times_s"]):
        assert len(live) == len(offline)
        assert np.abs(np.asarray(live, dtype=float) - np.asarray(offline, dtype=float)).max(initial=0.0) <= 1e-9
    assert sum(len(p) for p in got["peak_times_s"]) > 0, "the model never peaked on 20 notes"
    assert set(got["bones"]) == set(ROLES) and got["modes"] == ref["modes"]
    for role in ROLES:
        assert np.abs(np.asarray(got["bones"][role]) - np.asarray(ref["bones"][role])).max() <= 1e-9, role
        assert np.abs(np.array([t["bones"][role] for t in ticks]) - np.asarray(got["bones"][role])).max() <= 1e-12


def test_the_kept_song_reads_back_from_a_midi_file_at_the_chosen_tempo(model, tmp_path):
    script = _script()
    _ticks, out = _stepped(model, None, int(2.0 * FPS), script)
    path = str(tmp_path / "live.mid")
    _core.io.write_midi(out["song"], path)
    back = _core.io.read_midi(path)
    assert back.summary()["tempo_map"][0]["bpm"] == pytest.approx(100.0, abs=1e-3)
    tick_s = 60.0 / 100.0 / 960
    onsets = np.asarray(back.tracks[0].notes.onset_s)
    exact = _script_notes(script)
    assert len(onsets) == len(exact)
    assert np.abs(onsets - [t for t, _ in exact]).max() <= tick_s
    assert out["motion"]["bones"] == {}  # no rig, no bones
    assert out["end_s"] >= exact[-1][0]


def test_on_the_real_clock_each_tick_reaches_the_timelines_now(model):
    s = LiveSession.open("fake", script=cap.fake_midi_script(notes=6, step_s=0.1, start_s=0.05))
    s.start(model, _params())
    assert s.latest() is None
    seen = []
    while True:
        frame = s.tick()
        now = s.timeline_now()
        seen.append(frame["frame"])
        # The newest frame is the last one at or before the timeline's now.
        assert frame["time_s"] <= now + 1e-9 and now - frame["time_s"] < 1.0
        if now > 0.9:
            break
        s.recorder.wait(1.0 / 60.0)
    assert seen == sorted(seen) and seen[-1] >= int(0.9 * FPS) - 1
    out = s.stop()
    assert out["song"].note_count >= 5 and out["motion"]["left"].shape[0] == seen[-1] + 1
    assert s.phase == "done" and not s.running


def test_a_keyboard_that_vanishes_keeps_what_was_played(model):
    s = LiveSession.open("fake", script=cap.fake_midi_script(notes=12, step_s=0.1, start_s=0.05),
                         disconnect_at_s=0.42)
    s.start(model, _params())
    while s.phase == "recording":
        s.tick()
        s.recorder.wait(0.02)
    assert s.phase == "disconnected"
    out = s.stop()
    assert any("disconnected" in w for w in out["warnings"]), out["warnings"]
    assert 2 <= out["song"].note_count <= 5
    assert out["motion"]["left"].shape[0] >= 1 and s.phase == "disconnected"


def test_errors_name_what_is_wrong(model):
    with pytest.raises(_core.MidiMotionError) as err:
        LiveSession.open("theremin")
    assert err.value.field == "source"
    with pytest.raises(_core.MidiMotionError) as err:
        LiveSession.open("replay")
    assert err.value.field == "path"
    s = LiveSession.open("fake", script=_script(), clock=cap.SimulatedClock(0.0))
    with pytest.raises(_core.MidiMotionError) as err:
        s.tick()
    assert err.value.field == "dance"
    assert s.stop() is None  # nothing started: only the input stops
    s = LiveSession.open("fake", script=_script(), clock=cap.SimulatedClock(0.0))
    s.start(model, _params())
    with pytest.raises(_core.MidiMotionError) as err:
        s.start(model, _params())
    assert err.value.field == "dance"
    s.stop()
