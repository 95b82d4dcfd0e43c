"""The native MIDI reader on the real files of ../shared/data/midi: note by
note against an independent reference built from python3-mido (see
midi_reference.py), the values their sources' own tests expect, and clean
errors or warnings for the malformed ones."""

import glob
import os

import numpy as np
import pytest

import midimotion
from midimotion._core import io

midi_reference = pytest.importorskip("midi_reference")

EXTENSIONS = (".mid", ".midi", ".kar", ".rmi")


def midi_files(shared_data):
    folder = os.path.join(shared_data, "midi")
    files = sorted(f for f in glob.glob(os.path.join(folder, "*")) if f.lower().endswith(EXTENSIONS))
    if not files:
        pytest.skip("no MIDI files in %s" % folder)
    return files


def load(shared_data, name, **kw):
    path = os.path.join(shared_data, "midi", name)
    if not os.path.isfile(path):
        pytest.skip("%s is not in the shared data" % name)
    return io.read_midi(path, **kw)


def mido_reference(path):
    try:
        return midi_reference.reference_song(path)
    except Exception:  # mido cannot read it: no reference
        return None


def test_every_file_mido_reads_matches_it_note_by_note(shared_data):
    compared = 0
    total_notes = 0
    for path in midi_files(shared_data):
        ref = mido_reference(path)
        if ref is None:
            continue
        ref_tracks, ref_tempos = ref
        song = io.read_midi(path)
        name = os.path.basename(path)
        if len(song.tracks) != len(ref_tracks):
            # mido reads only as many tracks as the header declares; we read
            # every MTrk chunk and say so in a warning.
            assert song.header_tracks == len(ref_tracks) < len(song.tracks), name
            assert any("declares" in w["message"] for w in song.warnings), name
        assert [(t["tick"], t["us_per_quarter"]) for t in song.tempo_map
                if t["track"] < len(ref_tracks)] == ref_tempos, name
        for i, (track, expected) in enumerate(zip(song.tracks, ref_tracks)):
            n = track.notes
            assert len(n) == len(expected), "%s track %d" % (name, i)
            if not expected:
                continue
            on, off, pitch, vel, ch = (np.array(c) for c in zip(*expected))
            np.testing.assert_array_equal(n.pitch, pitch, err_msg="%s track %d" % (name, i))
            np.testing.assert_array_equal(n.velocity, vel, err_msg="%s track %d" % (name, i))
            np.testing.assert_array_equal(n.channel, ch, err_msg="%s track %d" % (name, i))
            np.testing.assert_allclose(n.onset_s, on, atol=1e-6, rtol=0, err_msg="%s track %d" % (name, i))
            np.testing.assert_allclose(n.offset_s, off, atol=1e-6, rtol=0, err_msg="%s track %d" % (name, i))
            total_notes += len(n)
        compared += 1
    assert compared >= 40, "only %d files were readable by mido" % compared
    assert total_notes > 50000


def test_every_file_reads_or_fails_cleanly(shared_data):
    outcomes = {}
    for path in midi_files(shared_data):
        for strict in (False, True):
            try:
                song = io.read_midi(path, strict=strict)
            except midimotion.MidiMotionError as exc:
                assert exc.kind in ("not_format", "corrupt"), path
                assert exc.path == path
                assert 0 <= exc.byte_offset <= os.path.getsize(path)
                assert "byte %d" % exc.byte_offset in str(exc)
                outcomes[(os.path.basename(path), strict)] = exc.kind
            else:
                for w in song.warnings:
                    assert w["path"] == path and w["byte_offset"] >= 0 and w["message"]
                outcomes[(os.path.basename(path), strict)] = len(song.warnings)
    # Known malformed files: what each gives.
    expect = {
        ("jazzsoft_test-empty-file.mid", False): "not_format",
        ("nfroidure_MIDIBadHeaderChunk.mid", False): "not_format",
        ("nfroidure_MIDIBadHeaderLength.mid", False): "corrupt",
        ("symusic_Issue104_Bizarre_Love_Triangle2.mid", False): "corrupt",
        ("midly_PiDamaged.mid", True): "corrupt",
        ("nfroidure_MIDIBadTrackLength.mid", True): "corrupt",
        ("jazzsoft_test-corrupt-file-missing-byte.mid", True): "corrupt",
        ("drywetmidi_satsara1.mid", True): "corrupt",
        ("magenta_example_is_drum.mid", True): "corrupt",
        ("jazzsoft_test-illegal-message-all.mid", True): "corrupt",
    }
    for key, kind in expect.items():
        if key in outcomes:
            assert outcomes[key] == kind, key
    for name in ("midly_PiDamaged.mid", "nfroidure_MIDIBadTrackLength.mid",
                 "jazzsoft_test-corrupt-file-missing-byte.mid", "drywetmidi_satsara1.mid"):
        if (name, False) in outcomes:
            assert isinstance(outcomes[(name, False)], int) and outcomes[(name, False)] >= 1, name


def test_error_names_offset_and_expectation(shared_data):
    path = os.path.join(shared_data, "midi", "symusic_Issue104_Bizarre_Love_Triangle2.mid")
    if not os.path.isfile(path):
        pytest.skip("file absent")
    with pytest.raises(midimotion.MidiMotionError) as info:
        io.read_midi(path)
    e = info.value
    assert e.kind == "corrupt"
    assert e.byte_offset == 16387  # the 0xF9 after "AE 6D": a status byte where a data byte belongs
    with open(path, "rb") as f:
        assert f.read()[16384:16388] == b"\x00\xae\x6d\xf9"
    assert "expected a data byte" in e.message


# Helper-scan counts from PROVENANCE.md: (MTrk chunks, notes, tempo events).
SCANS = {
    "tonejs_bach_846.mid": (11, 1284, 358),
    "tonejs_bach_format0.mid": (1, 415, 0),
    "tonejs_debussy_claire_de_lune.mid": (7, 1491, 733),
    "tonejs_bartok_concerto_for_orchestra_1.mid": (36, 19083, 165),
    "tonejs_beethoven_symphony_7_2_singletrack.mid": (1, 6077, 3),
    "tonejs_pitchBendTest.mid": (2, 3, 0),
    "tonejs_beat.mid": (2, 390, 1),
    "midly_Clementi.mid": (3, 666, 1),
    "midly_PiDamaged.mid": (3, 8532, 3),
    "midly_SysExTest.mid": (3, 0, 1),
    "midly_Beethoven.rmi": (15, 10423, 121),
    "music21_test04.mid": (19, 6059, 96),
    "music21_test09.mid": (3, 2875, 5),
    "music21_test16.mid": (1, 3, 1),
    "music21_test18.mid": (2, 34, 1),
    "magenta_example_is_drum.mid": (41, 40, 0),
    "symusic_issue90.mid": (2, 554, 12),
    "miditok_Maestro_1.mid": (2, 2367, 1),
    "mfaw_347-Was-Gott-Bach-Choral-BWV250.midi": (6, 278, 16),
    "pianomidi_chpn_op33_2_mazurka.mid": (3, 1933, 497),
    "pfa_Mozart_Sonata_Facile_1.mid": (17, 2714, 1679),
    "oga_Avgvst_Solitude.mid": (1, 2961, 1),
    "openjdk_MidiSMPTE.mid": (3, 12, 0),
    "drywetmidi_alexanderragtimeband.mid": (5, 1818, 1),
    "drywetmidi_satsara1.mid": (6, 1009, 34),
    "jazzsoft_test-illegal-message-all.mid": (1, 8, 0),
    "jazzsoft_test-running-status-sysex.mid": (1, 8, 0),
    "jazzsoft_test-corrupt-file-missing-byte.mid": (1, 8, 0),
    "jazzsoft_test-non-midi-track.mid": (1, 8, 0),
    "nfroidure_MIDIBadTrackLength.mid": (1, 4, 1),
}
# Helper-scan "last note-off at" times (s, 3 decimals).
LAST_NOTE_OFF = {
    "tonejs_bach_846.mid": 225.558, "tonejs_debussy_claire_de_lune.mid": 247.676,
    "tonejs_bartok_concerto_for_orchestra_1.mid": 530.491, "pianomidi_chpn_op33_2_mazurka.mid": 140.981,
    "pfa_Mozart_Sonata_Facile_1.mid": 261.092, "music21_test04.mid": 592.732, "oga_Avgvst_Solitude.mid": 128.812,
    "drywetmidi_alexanderragtimeband.mid": 209.471, "miditok_Maestro_1.mid": 346.918,
    "symusic_issue90.mid": 130.951, "mfaw_347-Was-Gott-Bach-Choral-BWV250.midi": 52.923,
    "jazzsoft_test-2-tracks-type-2.mid": 4.5, "music21_test10.mid": 10.098,
}


def test_helper_scan_counts_and_last_note_off(shared_data):
    checked = 0
    for name, (tracks, notes, tempos) in SCANS.items():
        path = os.path.join(shared_data, "midi", name)
        if not os.path.isfile(path):
            continue
        song = io.read_midi(path)
        assert (len(song.tracks), song.note_count, len(song.tempo_map)) == (tracks, notes, tempos), name
        checked += 1
    for name, t in LAST_NOTE_OFF.items():
        path = os.path.join(shared_data, "midi", name)
        if not os.path.isfile(path):
            continue
        song = io.read_midi(path)
        last = max(float(tr.notes.offset_s.max()) for tr in song.tracks if len(tr.notes))
        assert abs(last - t) < 0.0015, name
        checked += 1
    assert checked > 20


def test_tonejs_bach_846(shared_data):
    song = load(shared_data, "tonejs_bach_846.mid")
    assert len(song.tracks) == 11 and len(song.tempo_map) == 358
    assert song.tracks[0].name == "Das wohltemperierte Klavier I - Praeludium und Fuge 1 in C-Dur BWV 846"
    assert len(song.tracks[0].notes) == 0  # the conductor track
    t = song.tracks[1]
    assert len(t.notes) == 415
    assert t.notes.pitch[0] == 67 and t.note_on_tick[0] == 241 and t.note_off_tick[0] - t.note_on_tick[0] == 120
    assert t.notes.velocity[0] == 56
    assert t.notes.onset_s[0] == pytest.approx(0.407, abs=5e-4)
    assert t.notes.offset_s[0] - t.notes.onset_s[0] == pytest.approx(0.2026, abs=2e-4)  # Tonejs rounds
    assert t.notes.pitch[1] == 72 and t.note_on_tick[1] == 361
    assert t.notes.onset_s[1] == pytest.approx(0.6097, abs=1e-4)  # Tonejs truncates


def test_tonejs_bach_format0(shared_data):
    song = load(shared_data, "tonejs_bach_format0.mid")
    assert song.format == 0 and len(song.tracks) == 1
    assert "Piano right" in song.tracks[0].name
    assert len(song.tracks[0].notes) == 415


def test_tonejs_debussy_tempo_and_sustain(shared_data):
    song = load(shared_data, "tonejs_debussy_claire_de_lune.mid")
    assert song.ticks_per_quarter == 480
    tempo = song.tempo_map
    assert len(tempo) == 733
    assert tempo[0]["tick"] == 0 and tempo[0]["bpm"] == pytest.approx(100, abs=0.5)
    assert tempo[10]["tick"] == 5040 and round(tempo[10]["bpm"]) == 67
    assert tempo[10]["time_s"] == pytest.approx(9.369, abs=1e-3)  # Tonejs rounds
    assert [(s["numerator"], s["denominator"]) for s in song.time_signatures] == [(9, 8)]
    # Tonejs' tracks[1]: the track with the pedal.
    pedal_tracks = sorted(song.tracks, key=lambda t: -len(t.controller_events(64)["tick"]))
    pedal = pedal_tracks[0].controller_events(64)
    assert len(pedal["tick"]) == 326
    assert pedal["tick"][2] == 5132 and pedal["time_s"][2] == pytest.approx(9.541, abs=5e-4)
    assert pedal["value"][2] >= 64  # Tonejs: value 1 (pedal down)
    assert len(pedal_tracks[0].controller_events(91)["tick"]) == 1
    c = pedal_tracks[0].controllers
    assert c["controller"].dtype == np.uint8 and len(c["time_s"]) == len(c["value"])


def pedal_reference(song, track):
    """The held intervals of controller 64 (values >= 64) on the channels of
    the track's notes, from every track's control changes in time order: a
    state machine written for this test, over the events the reader lists."""
    channels = set(np.asarray(song.tracks[track].notes.channel).tolist())
    events = []
    for k, t in enumerate(song.tracks):
        e = t.controller_events(64)
        events += [(int(tick), k, i, float(ts), int(ch), int(v) >= 64)
                   for i, (tick, ts, ch, v) in enumerate(zip(e["tick"], e["time_s"], e["channel"], e["value"]))
                   if int(ch) in channels]
    held, since, out = set(), 0.0, []
    for _tick, _k, _i, ts, ch, down in sorted(events):
        before = bool(held)
        (held.add if down else held.discard)(ch)
        if not before and held:
            since = ts
        elif before and not held and ts > since:
            out.append((since, ts))
    if held and song.duration_s > since:
        out.append((since, song.duration_s))
    return out


@pytest.mark.parametrize("name, track", [("tonejs_debussy_claire_de_lune.mid", 2),
                                         ("pfa_Mozart_Sonata_Facile_1.mid", 1), ("miditok_Maestro_1.mid", 1)])
def test_the_notes_carry_the_sustain_pedal_of_their_channels(shared_data, name, track):
    song = load(shared_data, name)
    pedal = song.tracks[track].notes.pedal
    want = pedal_reference(song, track)
    assert len(want) > 100
    assert list(zip(pedal.down_s.tolist(), pedal.up_s.tolist())) == pytest.approx(want, abs=1e-12)
    assert pedal.held_at(want[0][0]) and not pedal.held_at(want[0][0] - 1e-6)


def test_a_pedal_is_checked_when_made_and_carried_by_notes_and_excerpts():
    p = midimotion._core.Pedal([0.5, 2.0], [1.0, 3.0])
    assert len(p) == 2 and p.held_at(0.5) and not p.held_at(1.0)
    assert p.shifted(0.5).down_s.tolist() == [0.0, 1.5]
    with pytest.raises(midimotion._core.MidiMotionError) as err:
        midimotion._core.Pedal([0.5, 0.8], [1.0, 3.0])
    assert err.value.field == "pedal[1]"
    n = midimotion._core.NoteArrays([0.0], [1.0], [60], [80])
    assert len(n.pedal) == 0
    n.pedal = p
    assert n.pedal.up_s.tolist() == [1.0, 3.0]


TRUTHS = ("tonejs_bach_846.mid", "tonejs_bach_format0.mid", "tonejs_debussy_claire_de_lune.mid",
          "tonejs_bartok_concerto_for_orchestra_1.mid", "tonejs_beethoven_symphony_7_2_singletrack.mid")


def read_truth(path):
    tracks, current = [], None
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("track "):
                current = (line[6:], [])
                tracks.append(current)
            elif line.strip() and current is not None:
                p, s, e = line.split("\t")
                current[1].append((int(p), float(s), float(e)))
    return tracks


@pytest.mark.parametrize("name", TRUTHS)
def test_tonejs_pretty_midi_truths(shared_data, name):
    song = load(shared_data, name)
    truth_path = os.path.join(shared_data, "midi", name + ".txt")
    if not os.path.isfile(truth_path):
        pytest.skip("no truth file")
    all_notes = [(int(p), float(s), float(e)) for t in song.tracks
                 for p, s, e in zip(t.notes.pitch, t.notes.onset_s, t.notes.offset_s)]
    pitch = np.array([n[0] for n in all_notes])
    start = np.array([n[1] for n in all_notes])
    end = np.array([n[2] for n in all_notes])
    misses = 0
    excused = 0
    checked = 0
    for _, notes in read_truth(truth_path):
        for p, s, e in notes[:30]:  # Compare.ts: first 30 notes of each track, 0.1 s tolerance
            same = pitch == p
            ok = np.any(same & (np.abs(start - s) < 0.1) & (np.abs(end - e) < 0.1))
            if not ok:
                # pretty_midi closes every sounding note of a pitch at its first
                # note-off; we pair first in, first out (SPEC 1.1). Excused only
                # when we have the note's onset and an earlier overlapping note
                # of the same pitch that ends where the truth says this one ends.
                overlap = (np.any(same & (np.abs(start - s) < 0.1))
                           and np.any(same & (start < s - 0.1) & (np.abs(end - e) < 0.1)))
                excused += overlap
                misses += not overlap
            checked += 1
    assert checked > 0 and misses == 0 and excused <= 2


def test_smpte_division_openjdk(shared_data):
    song = load(shared_data, "openjdk_MidiSMPTE.mid")
    d = song.division
    assert d["smpte"] and d["smpte_format"] == 30 and d["ticks_per_frame"] == 120
    assert song.duration_s <= 14.0  # OpenJDK bug 4291250
    assert song.duration_s == pytest.approx(43243 / 3600.0, abs=1e-9)
    assert any("still on" in w["message"] for w in song.warnings)  # its note-offs miss their note-ons


def test_symusic_issue90_durations(shared_data):
    song = load(shared_data, "symusic_issue90.mid")
    t = next(t for t in song.tracks if len(t.notes))
    dur = t.notes.offset_s - t.notes.onset_s
    assert len(set(np.round(dur, 6))) > 1
    assert dur[0] == pytest.approx(0.95, abs=0.05) and dur[1] == pytest.approx(0.95, abs=0.05)
    assert all(0.45 <= d <= 0.55 for d in dur[2:5])
    assert 1.5 <= dur[0] / dur[2] <= 2.5


def test_music21_tempo_marks_and_truncation(shared_data):
    song = load(shared_data, "music21_test10.mid")
    assert [round(t["bpm"]) for t in song.tempo_map] == [120, 110, 90, 60]
    song = load(shared_data, "music21_test12.mid")
    assert [len(t.notes) for t in song.tracks if len(t.notes)] == [3, 3, 3, 3]
    song = load(shared_data, "music21_test04.mid")
    assert song.header_tracks == 18 and len(song.tracks) == 19
    assert any("declares 18 tracks" in w["message"] for w in song.warnings)
    song = load(shared_data, "music21_test01.mid")
    assert song.ticks_per_quarter == 960 and len(song.tracks) == 2


def test_nfroidure_lyrics_and_format2(shared_data):
    song = load(shared_data, "nfroidure_MIDIOkFormat1-lyrics.mid")
    lyrics = [e for e in song.tracks[0].texts if e["type"] == 5]
    assert [e["text"] for e in lyrics[:2]] == ["He", "llo"]
    assert lyrics[0]["time_s"] == 0.0 and int(lyrics[1]["time_s"] * 1000) == 666
    song = load(shared_data, "nfroidure_MIDIOkFormat2.mid")
    assert song.format == 2 and len(song.tracks) == 9


def test_drums_rmid_sysex_and_damaged(shared_data):
    song = load(shared_data, "magenta_example_is_drum.mid")
    drum_ons = sum(int(np.sum(t.notes.channel == 9)) for t in song.tracks)
    assert drum_ons == 2
    again = io.parse_midi(io.encode_midi(song))
    assert sum(int(np.sum(t.notes.channel == 9)) for t in again.tracks) == 2
    song = load(shared_data, "midly_Beethoven.rmi")
    assert song.rmid and len(song.tracks) == 15
    song = load(shared_data, "midly_SysExTest.mid")
    assert sum(len(t.sysex) for t in song.tracks) == 3
    song = load(shared_data, "midly_PiDamaged.mid")
    assert song.warnings and song.note_count == 8532
    with pytest.raises(midimotion.MidiMotionError):
        load(shared_data, "midly_PiDamaged.mid", strict=True)
    song = load(shared_data, "jazzsoft_test-illegal-message-all.mid")
    assert list(song.tracks[0].notes.pitch) == [60, 62, 64, 65, 67, 69, 71, 72]  # the C-major scale
    song = load(shared_data, "jazzsoft_test-running-status-sysex.mid")
    assert list(song.tracks[0].notes.pitch) == [60, 62, 64, 65, 67, 69, 71, 72]


def test_round_trip_of_every_readable_file(shared_data):
    for path in midi_files(shared_data):
        try:
            song = io.read_midi(path)
        except midimotion.MidiMotionError:
            continue
        again = io.parse_midi(io.encode_midi(song), name="rt")
        name = os.path.basename(path)
        assert len(again.tracks) == max(1, len(song.tracks)), name
        assert [(t["tick"], t["us_per_quarter"]) for t in again.tempo_map] == \
            [(t["tick"], t["us_per_quarter"]) for t in song.tempo_map], name
        for a, b in zip(song.tracks, again.tracks):
            assert a.name == b.name and a.programs == b.programs, name
            np.testing.assert_array_equal(a.note_on_tick, b.note_on_tick, err_msg=name)
            np.testing.assert_array_equal(a.note_off_tick, b.note_off_tick, err_msg=name)
            np.testing.assert_array_equal(a.notes.pitch, b.notes.pitch, err_msg=name)
            np.testing.assert_array_equal(a.notes.onset_s, b.notes.onset_s, err_msg=name)
            for key in ("tick", "controller", "value", "channel"):
                np.testing.assert_array_equal(a.controllers[key], b.controllers[key], err_msg=name)
