"""MIDI input from Python: the fake keyboard recorded on a simulated clock,
takes saved as MIDI files read back through our reader and mido, the record
session's phases, and the ALSA backend's error where there is no sequencer."""

import os

import numpy as np
import pytest

from midimotion import _core
from midimotion import midi_record

cap = _core.capture


def _exact_notes(script, arrivals):
    """(onset, offset, pitch) of each scripted note from its messages' arrival times."""
    held, notes = {}, []
    for t, st, d1, d2 in zip(arrivals, script["status"], script["data1"], script["data2"]):
        kind = st & 0xF0
        if kind == 0x90 and d2 > 0:
            held.setdefault(d1, []).append(t)
        elif kind == 0x80 or kind == 0x90:
            notes.append((held[d1].pop(0), t, int(d1)))
    return sorted(notes)


def _mido_notes(path):
    mido = pytest.importorskip("mido")
    t, held, notes = 0.0, {}, []
    for msg in mido.MidiFile(path):
        t += msg.time
        if msg.type == "note_on" and msg.velocity > 0:
            held.setdefault(msg.note, []).append(t)
        elif msg.type in ("note_off", "note_on"):
            notes.append((held[msg.note].pop(0), t, msg.note))
    return sorted(notes)


@pytest.mark.parametrize("bpm", [72.0, 133.0])
def test_fake_keyboard_take_saved_as_midi_reads_back_within_a_tick(tmp_path, bpm):
    script = cap.fake_midi_script(notes=24, step_s=0.21, start_s=0.3)
    clock = cap.SimulatedClock(40.0)
    rec = cap.MidiRecorder(cap.midi_fake_device(script=script, jitter_s=0.006, seed=3, clock=clock))
    rec.anchor(10.0, clock_s=40.0)  # timeline 10 s at the fake's start
    rec.start()
    assert rec.wait(10.0)
    assert rec.status()["state"] == "ended"
    arrivals = cap.fake_midi_arrivals(script=script, jitter_s=0.006, seed=3)
    exact = _exact_notes(script, arrivals)
    song = rec.take(begin_s=10.0, end_s=16.0, bpm=bpm, ticks_per_quarter=480)
    path = str(tmp_path / "take.mid")
    _core.io.write_midi(song, path)
    tick_s = 60.0 / bpm / 480
    ours = _core.io.read_midi(path)
    assert ours.summary()["tempo_map"][0]["bpm"] == pytest.approx(bpm, abs=1e-3)
    n = ours.tracks[0].notes
    got = sorted(zip(np.asarray(n.onset_s), np.asarray(n.offset_s), np.asarray(n.pitch).astype(int)))
    assert len(got) == len(exact) == 24
    for (a_on, a_off, a_p), (e_on, e_off, e_p) in zip(got, exact):
        assert a_p == e_p
        assert abs(a_on - e_on) <= tick_s and abs(a_off - e_off) <= tick_s
    via_mido = _mido_notes(path)
    assert len(via_mido) == 24
    for (m_on, m_off, m_p), (e_on, e_off, e_p) in zip(via_mido, exact):
        assert m_p == e_p
        assert abs(m_on - e_on) <= tick_s + 1e-9 and abs(m_off - e_off) <= tick_s + 1e-9


def test_decode_midi_handles_running_status_realtime_and_sysex():
    m = cap.decode_midi(bytes([0x90, 60, 100, 0xF8, 62, 0xFE, 90, 0xF0, 1, 2, 0xF7, 0xB0, 64, 127, 65, 0]), 1.5)
    assert list(m["status"]) == [0x90, 0x90, 0xB0, 0xB0]
    assert list(m["data1"]) == [60, 62, 64, 65]
    assert list(m["data2"]) == [100, 90, 127, 0]
    assert np.all(m["time_s"] == 1.5)


def test_bad_script_names_the_message():
    script = {"time_s": [0.0], "status": [0x70], "data1": [1], "data2": [2]}
    with pytest.raises(_core.MidiMotionError) as e:
        cap.midi_fake_device(script=script)
    assert e.value.field == "messages[0]"


def test_session_phases_and_a_disconnection_keep_the_notes_so_far():
    script = cap.fake_midi_script(notes=12, step_s=0.1, start_s=0.05)
    s = midi_record.MidiRecordSession.open("fake", script=script, disconnect_at_s=0.72)
    s.start()
    assert s.begin_take(start_s=2.0, end_s=4.0, count_in_s=0.0) == "recording"
    while s.tick() == "recording":
        s.recorder.wait(0.02)
    assert s.phase == "disconnected"
    out = s.end_take(bpm=100.0)
    assert any("disconnected" in w and "kept" in w for w in out["warnings"]), out["warnings"]
    notes = out["song"].tracks[0].notes
    assert 4 <= len(notes.onset_s) <= 7  # the notes before 0.72 s (6 at 0.1 s steps, one may hang)
    assert out["end_s"] < 4.0
    s.stop()


def test_session_count_in_then_recording_until_the_end():
    script = cap.fake_midi_script(notes=4, step_s=0.05, start_s=0.0)
    s = midi_record.MidiRecordSession.open("fake", script=script)
    s.start()
    assert s.begin_take(start_s=0.0, end_s=0.25, count_in_s=0.1) == "count_in"
    phases = []
    while s.tick() in ("count_in", "recording"):
        phases.append(s.phase)
        s.recorder.wait(0.01)
    assert phases[0] == "count_in" and "recording" in phases and s.phase == "done"
    out = s.end_take()
    assert out["end_s"] == pytest.approx(0.25)
    # notes 60 and 62 (at 0 and 0.05 s after the input started) were played
    # during the count-in and are not in the take; later ones may be
    notes = out["song"].tracks[0].notes
    assert not {60, 62} & set(int(p) for p in notes.pitch)
    assert np.all(np.asarray(notes.onset_s) >= 0.0)
    s.stop()


def test_alsa_without_a_sequencer_fails_with_what_to_check():
    if not cap.alsa_midi_available():
        pytest.skip("this build has no ALSA backend")
    if os.path.exists("/dev/snd/seq"):
        pytest.skip("this machine has an ALSA sequencer")
    with pytest.raises(_core.MidiMotionError) as e:
        midi_record.MidiRecordSession.open("alsa")
    assert e.value.kind == "device"
    assert "/dev/snd/seq" in str(e.value) and "snd-seq" in str(e.value)
    found = cap.enumerate_midi()
    assert found["devices"] == [] and "/dev/snd/seq" in found["message"]


def test_a_message_time_that_is_not_finite_names_the_message():
    messages = {"time_s": np.array([0.5, float("nan")]), "status": np.array([0x90, 0x80]),
                "data1": np.array([60, 60]), "data2": np.array([100, 0])}
    with pytest.raises(_core.MidiMotionError) as err:
        cap.midi_song(messages)
    assert err.value.field == "messages[1].time_s"
