"""Example sets with real files: notes of a piece's track, takes from CSV,
BVH and ASF/AMC at the set's frame rate, in-memory sets saved as files, and
``midimotion examples check``."""

import json
import os
import shutil

import numpy as np
import pytest

from midimotion import MidiMotionError, _core
from midimotion import examples as ex
from smf_bytes import notes_smf


NOTES = [(i * 0.5, 0.5, 60 + i, 64 + 4 * i) for i in range(8)]  # 8 eighths at 120 bpm: 2 s


def _take(n=120, fps=60.0, phase=0.0):
    t = np.arange(n) / fps
    left = np.stack([0.2 + 0.1 * np.sin(3 * t + phase), 0.1 * np.cos(2 * t), 0.3 + 0.0 * t], axis=1)
    right = np.stack([-0.2 - 0.1 * np.sin(t), 0.05 * t, 0.25 + 0.0 * t], axis=1)
    return _core.Take(fps=fps, left=left, right=right, left_arm_length=0.6, right_arm_length=0.6, source="test")


@pytest.fixture
def small_set(tmp_path):
    (tmp_path / "songs").mkdir()
    (tmp_path / "songs" / "a.mid").write_bytes(notes_smf(NOTES))
    (tmp_path / "takes").mkdir()
    _core.io.write_take_csv(str(tmp_path / "takes" / "a1.csv"), _take(n=240, fps=120.0))
    _core.io.write_take_csv(str(tmp_path / "takes" / "a2.csv"), _take(n=90, fps=60.0, phase=1.0))
    data = {"format": "midimotion-examples", "version": 1, "fps": 60, "pieces": [
        {"name": "Scale", "midi": "songs/a.mid", "track": 1, "takes": [
            {"motion": "takes/a1.csv", "offset_s": 0.0, "trim_start_s": 0.25, "trim_end_s": 0.25},
            {"motion": "takes/a2.csv", "offset_s": 0.5, "trim_start_s": 1.0, "trim_end_s": 1.0}]}]}
    path = tmp_path / "examples.json"
    path.write_text(json.dumps(data))
    return str(path)


def test_load_notes_of_the_piece_track(small_set):
    piece = ex.ExampleSet.load(small_set).pieces[0]
    notes, program, duration_s = piece.load_notes()
    assert len(notes) == 8 and program == 0
    np.testing.assert_allclose(notes.onset_s, [0.25 * i for i in range(8)])
    np.testing.assert_array_equal(notes.pitch, [60 + i for i in range(8)])
    np.testing.assert_array_equal(notes.velocity, [64 + 4 * i for i in range(8)])
    assert duration_s == pytest.approx(2.0)
    # In memory: the same bytes give the same notes.
    with open(piece.midi, "rb") as f:
        mem = ex.Piece("Scale", f.read(), 1)
    np.testing.assert_array_equal(mem.load_notes()[0].onset_s, notes.onset_s)


def test_a_track_that_does_not_exist_names_the_piece(small_set):
    s = ex.ExampleSet.load(small_set)
    s.pieces[0].track = 2
    with pytest.raises(MidiMotionError) as info:
        s.pieces[0].load_notes()
    assert "piece 'Scale': track 2 does not exist (the file has 2 tracks" in str(info.value)
    assert info.value.field == "track"


def test_takes_load_at_the_set_rate(small_set, tmp_path):
    s = ex.ExampleSet.load(small_set)
    a1, a2 = (t.load(s.fps) for t in s.pieces[0].takes)
    assert (a1.fps, a1.frames) == (60.0, 120)  # 240 frames at 120 fps = 120 frames at 60 fps
    np.testing.assert_array_equal(np.asarray(a1.left), np.asarray(_take(n=240, fps=120.0).left)[::2])
    native, _meta = _core.io.read_take_csv(str(tmp_path / "takes" / "a2.csv"))
    np.testing.assert_array_equal(np.asarray(a2.left), np.asarray(native.left))
    assert s.pieces[0].takes[0].load(None).fps == 120.0


def test_piece_takes_is_what_motion_analysis_takes(small_set):
    s = ex.ExampleSet.load(small_set)
    d = s.piece_takes(s.pieces[0])
    assert [t.frames for t in d["takes"]] == [120, 90]
    assert d["offset_s"] == [0.0, 0.5] and d["trim_start_s"] == [0.25, 1.0] and d["hands"] == [0, 0]
    assert d["frames"] == 120  # the 2 s song at 60 fps


def test_summary_durations_and_overlaps(small_set):
    rows = ex.ExampleSet.load(small_set).summary()[0]
    assert rows["notes"] == 8 and rows["duration_s"] == pytest.approx(2.0)
    t1, t2 = rows["takes"]
    assert (t1["frames"], t1["duration_s"]) == (120, pytest.approx(2.0))
    assert t1["overlap_s"] == pytest.approx(2.0) and t1["trimmed_overlap_s"] == pytest.approx(1.5)
    # Take 2: 1.5 s long, music from 0.5 s: 1.0 s overlap; trims leave 1.0..0.5 s: nothing.
    assert t2["overlap_s"] == pytest.approx(1.0) and t2["trimmed_overlap_s"] == 0.0


def test_in_memory_set_saves_files_and_loads_back(tmp_path):
    midi = notes_smf(NOTES)
    takes = [_take(phase=k) for k in range(3)]
    s = ex.ExampleSet(fps=60.0, pieces=[
        ex.Piece("Piece A", midi, 1, takes=[ex.TakeRef(take=takes[0], offset_s=0.25, name="first"),
                                            ex.TakeRef(take=takes[1], hands="left", extra={"who": "me"})],
                 midi_name="song"),
        ex.Piece("Piece B", midi, 1, takes=[ex.TakeRef(take=takes[2], trim_start_s=0.0)])])
    out = tmp_path / "out" / "set.json"
    s.save(str(out))
    data = json.loads(out.read_text())
    # One MIDI file for the song both pieces share; one CSV per take.
    assert [p["midi"] for p in data["pieces"]] == ["songs/song.mid", "songs/song.mid"]
    assert [t["motion"] for p in data["pieces"] for t in p["takes"]] == [
        "takes/Piece_A_first.csv", "takes/Piece_A_2.csv", "takes/Piece_B_1.csv"]
    assert (tmp_path / "out" / "songs" / "song.mid").read_bytes() == midi
    again = ex.ExampleSet.load(str(out))
    loaded = [t.load(None) for p in again.pieces for t in p.takes]
    for a, b in zip(loaded, takes):
        np.testing.assert_array_equal(np.asarray(a.left), np.asarray(b.left))
        np.testing.assert_array_equal(np.asarray(a.right), np.asarray(b.right))
    refs = [t for p in again.pieces for t in p.takes]
    assert [(r.name, r.offset_s, r.hands, r.trim_start_s) for r in refs] == [
        ("first", 0.25, "both", 3.0), ("", 0.0, "left", 3.0), ("", 0.0, "both", 0.0)]
    assert refs[1].extra == {"who": "me"}
    assert not [f for f in os.listdir(str(tmp_path / "out")) if f.startswith(".tmp")]


def test_skeletal_takes_equal_the_native_extraction(shared_data, tmp_path):
    mocap = os.path.join(shared_data, "mocap")
    for name in ("cmu_05.asf", "cmu_05_03.amc", "bvhtoolbox_walk01.bvh"):
        shutil.copy(os.path.join(mocap, name), str(tmp_path / name))
    (tmp_path / "a.mid").write_bytes(notes_smf(NOTES))
    data = {"format": "midimotion-examples", "version": 1, "fps": 60, "pieces": [
        {"name": "P", "midi": "a.mid", "track": 1, "takes": [
            {"motion": "cmu_05_03.amc", "skeleton": "cmu_05.asf"},
            {"motion": "bvhtoolbox_walk01.bvh", "joints": {"chest": "Spine1"}}]}]}
    (tmp_path / "e.json").write_text(json.dumps(data))
    s = ex.ExampleSet.load(str(tmp_path / "e.json"))
    amc, bvh = (t.load(60.0) for t in s.pieces[0].takes)
    io = _core.io
    ref = io.extract_take(io.read_amc(str(tmp_path / "cmu_05_03.amc"), io.read_asf(str(tmp_path / "cmu_05.asf"))),
                          fps=60.0)
    np.testing.assert_array_equal(np.asarray(amc.left), np.asarray(ref.left))
    ref = io.extract_take(io.read_bvh(str(tmp_path / "bvhtoolbox_walk01.bvh")), joints={"chest": "Spine1"}, fps=60.0)
    np.testing.assert_array_equal(np.asarray(bvh.right), np.asarray(ref.right))


def test_check_command_lists_and_exits_by_usability(cli, small_set, tmp_path):
    proc = cli("examples", "check", small_set, check=False)
    assert proc.returncode == 1  # take 2 has no overlap after trims
    out = proc.stdout
    assert "1 pieces, 2 takes, 60 fps" in out
    assert "piece 'Scale'" in out and "track 1, program 0, 8 notes, 2.00 s" in out
    assert "take 1 (a1.csv): 120 frames, 2.00 s" in out and "overlaps music 2.00 s (1.50 s after trims)" in out
    assert "warning: piece 'Scale', take 2 (a2.csv) does not overlap its music after trims" in out
    data = json.loads(open(small_set).read())
    data["pieces"][0]["takes"].pop()
    (tmp_path / "ok.json").write_text(json.dumps(data))
    listing = json.loads(cli("examples", "check", str(tmp_path / "ok.json"), "--json").stdout)
    assert listing["pieces"][0]["takes"][0]["frames"] == 120 and listing["unusable"] == []
    os.unlink(str(tmp_path / "takes" / "a1.csv"))
    proc = cli("examples", "check", str(tmp_path / "ok.json"), check=False)
    assert proc.returncode == 2
    assert "piece 1 'Scale', take 1 (a1.csv): the motion file" in proc.stderr


def test_a_bad_take_file_is_an_error_naming_piece_and_take(small_set, tmp_path):
    (tmp_path / "takes" / "a2.csv").write_text("time,left_x\n0,1\n")
    s = ex.ExampleSet.load(small_set)
    with pytest.raises(MidiMotionError) as info:
        s.summary()
    err = info.value
    assert str(err).startswith(str(tmp_path / "takes" / "a2.csv"))
    assert "piece 'Scale', take 2 (a2.csv): expected the header" in str(err)
    assert err.line == 1 and err.field == "header"
