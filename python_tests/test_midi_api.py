"""The MIDI part of midimotion._core.io and the `midimotion midi` command,
on small files made here (no shared data needed)."""

import json
import os

import numpy as np
import pytest

import midimotion
from midimotion import midi as mmidi
from midimotion._core import NoteArrays, io
from smf_bytes import smf


EOT = b"\x00\xff\x2f\x00"
# Conductor: 60 bpm from tick 0, 4/4; piano: program 5, sustain, C E G.
CONDUCTOR = b"\x00\xff\x51\x03\x0f\x42\x40\x00\xff\x58\x04\x04\x02\x18\x08" + EOT
PIANO = (b"\x00\xff\x03\x05Piano\x00\xc0\x05\x00\xb0\x40\x7f"
         b"\x00\x90\x3c\x64\x00\x40\x50\x60\x3c\x00\x00\x43\x46\x60\x40\x00\x00\x43\x00\x00\xb0\x40\x00" + EOT)
SONG = smf(1, 96, CONDUCTOR, PIANO)


def test_parse_midi_gives_numpy_arrays():
    song = io.parse_midi(SONG, name="tiny.mid")
    assert song.path == "tiny.mid" and song.format == 1 and len(song.tracks) == 2
    piano = song.tracks[1]
    assert piano.name == "Piano" and piano.program == 5 and piano.programs == [5] and piano.channels == [0]
    n = piano.notes
    assert isinstance(n, NoteArrays) and len(n) == 3
    assert n.onset_s.dtype == np.float64 and n.pitch.dtype == np.uint8
    np.testing.assert_array_equal(n.pitch, [60, 64, 67])
    np.testing.assert_allclose(n.onset_s, [0.0, 0.0, 1.0])
    np.testing.assert_allclose(n.offset_s, [1.0, 2.0, 2.0])  # 96 ticks = 1 s at 60 bpm
    cc = piano.controllers
    np.testing.assert_array_equal(cc["controller"], [64, 64])
    np.testing.assert_array_equal(cc["value"], [127, 0])
    np.testing.assert_allclose(cc["time_s"], [0.0, 2.0])
    assert song.tempo_map == [{"tick": 0, "time_s": 0.0, "us_per_quarter": 1000000, "bpm": 60.0, "track": 0}]
    assert song.time_signatures[0]["numerator"] == 4
    assert song.duration_s == pytest.approx(2.0)
    assert song.warnings == []


def test_errors_are_midimotion_errors_with_place():
    with pytest.raises(midimotion.MidiMotionError) as info:
        io.parse_midi(b"", name="empty.mid")
    assert info.value.kind == "not_format" and info.value.byte_offset == 0 and info.value.path == "empty.mid"
    bad = SONG[:22] + b"\x00\x3c\x64" + SONG[25:]  # running status with no status, in track 0
    with pytest.raises(midimotion.MidiMotionError) as info:
        io.parse_midi(bad, name="bad.mid")
    assert info.value.kind == "corrupt" and info.value.byte_offset == 23
    assert "status byte" in info.value.message
    with pytest.raises(midimotion.MidiMotionError) as info:
        io.read_midi("/nonexistent/file.mid")
    assert info.value.kind == "io"


def test_warnings_and_strict():
    cut = SONG[:-4]  # the piano track loses its End of Track (length overruns the file)
    song = io.parse_midi(cut, name="cut.mid")
    assert len(song.tracks[1].notes) == 3
    assert song.warnings and all(w["path"] == "cut.mid" for w in song.warnings)
    assert song.warnings[0]["byte_offset"] > 0 and "overruns" in song.warnings[0]["message"]
    with pytest.raises(midimotion.MidiMotionError) as info:
        io.parse_midi(cut, name="cut.mid", strict=True)
    assert info.value.kind == "corrupt"


def test_write_read_round_trip(tmp_path):
    song = io.parse_midi(SONG)
    path = str(tmp_path / "out.mid")
    io.write_midi(song, path)
    again = io.read_midi(path)
    assert os.listdir(str(tmp_path)) == ["out.mid"]  # no temporary file left
    for a, b in zip(song.tracks, again.tracks):
        assert a.name == b.name and a.programs == b.programs
        np.testing.assert_array_equal(a.notes.onset_s, b.notes.onset_s)
        np.testing.assert_array_equal(a.notes.offset_s, b.notes.offset_s)
        np.testing.assert_array_equal(a.controllers["value"], b.controllers["value"])
    assert again.tempo_map == song.tempo_map


def test_song_built_from_seconds():
    song = io.Song(ticks_per_quarter=480)
    song.add_tempo(90.0)
    notes = NoteArrays([0.0, 0.5, 1.0], [0.5, 1.0, 2.0], [60, 62, 64], [80, 90, 100], [1, 1, 1])
    track = song.add_track(io.Track(name="Melody", notes=notes, program=40))
    assert track.name == "Melody" and len(song.tracks) == 1
    again = io.parse_midi(io.encode_midi(song))
    t = again.tracks[0]
    assert t.name == "Melody" and t.program == 40 and t.channels == [1]
    np.testing.assert_allclose(t.notes.onset_s, notes.onset_s, atol=1.0 / (480 * 1.5) / 2 + 1e-12)
    np.testing.assert_allclose(t.notes.offset_s, notes.offset_s, atol=1.0 / (480 * 1.5) / 2 + 1e-12)
    assert again.tempo_map[0]["bpm"] == pytest.approx(90.0, rel=1e-6)
    with pytest.raises(midimotion.MidiMotionError):
        song.add_tempo(0.0)


def test_summary_and_helpers():
    song = io.parse_midi(SONG)
    s = song.summary(notes=True)
    assert [t["index"] for t in s["tracks"]] == [0, 1]
    assert s["tracks"][1]["notes"][0] == {"onset_s": 0.0, "offset_s": 1.0, "pitch": 60, "velocity": 100,
                                          "channel": 0}
    assert s["tracks"][1]["pitch_min"] == 60 and s["tracks"][1]["pitch_max"] == 67
    json.dumps(s)
    assert mmidi.program_name(5) == "Electric Piano 2"
    assert mmidi.program_name(0, [9]) == "Drums"
    np.testing.assert_allclose(mmidi.bar_times(song), [0.0])  # one 4/4 bar of 4 s covers 2 s
    np.testing.assert_allclose(mmidi.bar_times(song, beats=True), [0.0, 1.0, 2.0])


def test_cli_lists_tracks_and_json(cli, tmp_path):
    path = tmp_path / "tiny.mid"
    path.write_bytes(SONG)
    out = cli("midi", path).stdout
    assert "Piano" in out and "Electric Piano 2" in out and "C4-G4" in out
    assert "60.000 bpm" in out
    out = cli("midi", path, "--notes").stdout
    assert "0.000000 1.000000 60 C4 100 1" in out
    data = json.loads(cli("midi", path, "--json").stdout)
    assert [t["index"] for t in data["tracks"]] == [0, 1]
    piano = data["tracks"][1]
    assert piano["name"] == "Piano" and piano["program"] == 5 and piano["channels"] == [0]
    assert [n["pitch"] for n in piano["notes"]] == [60, 64, 67]
    assert piano["notes"][1]["offset_s"] == pytest.approx(2.0)
    assert data["tempo_map"][0]["bpm"] == 60.0 and data["warnings"] == []
    data = json.loads(cli("midi", path, "--json", "--track", "1", "--no-notes").stdout)
    assert [t["index"] for t in data["tracks"]] == [1] and "notes" not in data["tracks"][0]


def test_cli_errors_and_strict(cli, tmp_path):
    bad = tmp_path / "bad.mid"
    bad.write_bytes(b"RIFF\x04\x00\x00\x00WAVE")
    proc = cli("midi", bad, check=False)
    assert proc.returncode == 2 and "byte 8" in proc.stderr and "RMID" in proc.stderr
    assert "Traceback" not in proc.stderr
    cut = tmp_path / "cut.mid"
    cut.write_bytes(SONG[:-4])
    data = json.loads(cli("midi", cut, "--json").stdout)
    assert data["warnings"] and data["warnings"][0]["byte_offset"] > 0
    proc = cli("midi", cut, "--strict", check=False)
    assert proc.returncode == 2 and "strict" in proc.stderr


def test_cli_on_a_shared_file(cli, shared_data):
    path = os.path.join(shared_data, "midi", "tonejs_bach_846.mid")
    if not os.path.isfile(path):
        pytest.skip("file absent")
    data = json.loads(cli("midi", path, "--json").stdout)
    song = io.read_midi(path)
    assert len(data["tracks"]) == 11 and len(data["tempo_map"]) == 358
    notes = data["tracks"][1]["notes"]
    assert len(notes) == 415
    np.testing.assert_array_equal([n["onset_s"] for n in notes], song.tracks[1].notes.onset_s)
    assert notes[0]["pitch"] == 67
