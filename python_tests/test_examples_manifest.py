"""The example-set manifest (JSON version 1): reading, validation, unknown
keys kept, relative paths, missing files, overlap and resampling helpers."""

import json
import os

import numpy as np
import pytest

from midimotion import MidiMotionError, _core
from midimotion import examples as ex


def _touch(path, data=b"x"):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def _manifest(tmp_path, data, name="examples.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return str(path)


def _basic(extra_take=None, extra_piece=None, extra_set=None):
    take = {"motion": "takes/a1.csv", "offset_s": 1.5, "trim_start_s": 3.0, "trim_end_s": 2.0}
    take.update(extra_take or {})
    piece = {"name": "Waltz", "midi": "songs/a.mid", "track": 1, "takes": [take]}
    piece.update(extra_piece or {})
    data = {"format": "midimotion-examples", "version": 1, "fps": 60, "pieces": [piece]}
    data.update(extra_set or {})
    return data


@pytest.fixture
def files(tmp_path):
    _touch(str(tmp_path / "songs" / "a.mid"))
    _touch(str(tmp_path / "takes" / "a1.csv"))
    _touch(str(tmp_path / "takes" / "b.amc"))
    _touch(str(tmp_path / "takes" / "b.asf"))
    return tmp_path


def test_reads_fields_and_resolves_paths_against_the_manifest(files):
    s = ex.ExampleSet.load(_manifest(files, _basic()))
    assert s.fps == 60.0
    assert len(s.pieces) == 1
    p = s.pieces[0]
    assert (p.name, p.track) == ("Waltz", 1)
    assert p.midi == str(files / "songs" / "a.mid")
    t = p.takes[0]
    assert t.motion == str(files / "takes" / "a1.csv")
    assert (t.offset_s, t.trim_start_s, t.trim_end_s, t.hands) == (1.5, 3.0, 2.0, "both")
    assert t.skeleton is None and t.joints is None and t.extra == {}


def test_defaults_are_the_spec_trims_and_both_hands(files):
    data = _basic()
    data["pieces"][0]["takes"] = [{"motion": "takes/a1.csv"}]
    t = ex.ExampleSet.load(_manifest(files, data)).pieces[0].takes[0]
    assert (t.offset_s, t.trim_start_s, t.trim_end_s, t.hands) == (0.0, 3.0, 2.0, "both")
    assert _core.LearnParams().trim_start_s == t.trim_start_s
    assert _core.LearnParams().trim_end_s == t.trim_end_s


def test_unknown_keys_are_kept_at_every_level_and_written_back(files, tmp_path):
    data = _basic(extra_take={"performer": "A", "rating": [1, 2]},
                  extra_piece={"composer": "me"}, extra_set={"comment": {"why": "test"}})
    s = ex.ExampleSet.load(_manifest(files, data))
    assert s.extra == {"comment": {"why": "test"}}
    assert s.pieces[0].extra == {"composer": "me"}
    assert s.pieces[0].takes[0].extra == {"performer": "A", "rating": [1, 2]}
    out = s.save(str(files / "copy.json"))
    written = json.loads((files / "copy.json").read_text())
    assert written["comment"] == {"why": "test"}
    assert written["pieces"][0]["composer"] == "me"
    assert written["pieces"][0]["takes"][0]["performer"] == "A"
    assert written["pieces"][0]["takes"][0]["rating"] == [1, 2]
    # Same folder: the paths written are the manifest's own relative paths.
    assert written["pieces"][0]["midi"] == "songs/a.mid"
    assert written["pieces"][0]["takes"][0]["motion"] == "takes/a1.csv"
    assert out.path == str(files / "copy.json")


def test_saving_elsewhere_rewrites_paths_relative_to_the_new_manifest(files):
    s = ex.ExampleSet.load(_manifest(files, _basic()))
    sub = files / "deeper" / "set"
    s.save(str(sub / "e.json"))
    written = json.loads((sub / "e.json").read_text())
    assert written["pieces"][0]["midi"] == "../../songs/a.mid"
    again = ex.ExampleSet.load(str(sub / "e.json"))
    assert again.pieces[0].midi == s.pieces[0].midi
    assert again.pieces[0].takes[0].motion == s.pieces[0].takes[0].motion


def test_amc_take_keeps_skeleton_and_joints(files):
    take = {"motion": "takes/b.amc", "skeleton": "takes/b.asf", "hands": "left",
            "joints": {"left_hand": "lwrist", "chest": "thorax"}}
    data = _basic()
    data["pieces"][0]["takes"].append(take)
    s = ex.ExampleSet.load(_manifest(files, data))
    t = s.pieces[0].takes[1]
    assert t.skeleton == str(files / "takes" / "b.asf")
    assert t.joints == {"left_hand": "lwrist", "chest": "thorax"}
    assert t.hands == "left" and t.hands_code == 1
    s.save(str(files / "copy.json"))
    w = json.loads((files / "copy.json").read_text())["pieces"][0]["takes"][1]
    assert w["skeleton"] == "takes/b.asf" and w["joints"] == take["joints"] and w["hands"] == "left"


@pytest.mark.parametrize("change, field, words", [
    (lambda d: d.update(format="something-else"), "format", "not a MIDI Motion example set"),
    (lambda d: d.update(version=2), "version", "version 2 is not supported"),
    (lambda d: d.update(version="1"), "version", "must be an integer"),
    (lambda d: d.update(fps=-1), "fps", "positive"),
    (lambda d: d.update(pieces={}), "pieces", "must be a list"),
    (lambda d: d["pieces"][0].pop("name"), "pieces[0].name", "piece 1"),
    (lambda d: d["pieces"][0].update(track="1"), "pieces[0].track", "piece 1 'Waltz'"),
    (lambda d: d["pieces"][0].update(track=True), "pieces[0].track", "piece 1 'Waltz'"),
    (lambda d: d["pieces"][0].update(track=-1), "pieces[0].track", "track index"),
    (lambda d: d["pieces"][0].update(midi=3), "pieces[0].midi", "piece 1 'Waltz'"),
    (lambda d: d["pieces"][0]["takes"][0].update(offset_s="1.5"), "pieces[0].takes[0].offset_s",
     "piece 1 'Waltz', take 1 ('takes/a1.csv')"),
    (lambda d: d["pieces"][0]["takes"][0].update(trim_end_s=-1.0), "pieces[0].takes[0].trim_end_s", ">= 0"),
    (lambda d: d["pieces"][0]["takes"][0].update(hands="all"), "pieces[0].takes[0].hands", "both, left, right"),
    (lambda d: d["pieces"][0]["takes"][0].update(motion="takes/a1.txt"), "pieces[0].takes[0].motion", ".csv"),
    (lambda d: d["pieces"][0]["takes"][0].update(motion="takes/b.amc"), "pieces[0].takes[0].skeleton",
     "needs 'skeleton'"),
    (lambda d: d["pieces"][0]["takes"][0].update(joints={"left_wrist": "x"}), "pieces[0].takes[0].joints",
     "unknown role 'left_wrist'"),
    (lambda d: d["pieces"][0]["takes"][0].update(joints=["x"]), "pieces[0].takes[0].joints", "object"),
])
def test_wrong_content_is_refused_naming_the_place(files, change, field, words):
    data = _basic()
    change(data)
    path = _manifest(files, data)
    with pytest.raises(MidiMotionError) as info:
        ex.ExampleSet.load(path)
    err = info.value
    assert err.field == field
    assert words in str(err)
    assert err.path == path
    assert isinstance(err, ValueError)


def test_not_json_gives_the_line(files):
    path = files / "bad.json"
    path.write_text('{"format": "midimotion-examples",\n "version": 1,,\n}')
    with pytest.raises(MidiMotionError) as info:
        ex.ExampleSet.load(str(path))
    assert info.value.kind == "not_format"
    assert info.value.line == 2


@pytest.mark.parametrize("missing, field, words", [
    ("songs/a.mid", "pieces[0].midi", "piece 1 'Waltz': the MIDI file"),
    ("takes/a1.csv", "pieces[0].takes[0].motion", "piece 1 'Waltz', take 1 (a1.csv): the motion file"),
])
def test_a_missing_file_is_an_error_naming_piece_and_take(files, missing, field, words):
    os.unlink(str(files / missing))
    with pytest.raises(MidiMotionError) as info:
        ex.ExampleSet.load(_manifest(files, _basic()))
    assert info.value.kind == "io"
    assert info.value.field == field
    assert words in str(info.value)
    # Without the check the set still loads (e.g. to repair it).
    ex.ExampleSet.load(_manifest(files, _basic()), check_files=False)


def test_a_missing_skeleton_is_an_error(files):
    data = _basic()
    data["pieces"][0]["takes"][0] = {"motion": "takes/b.amc", "skeleton": "takes/none.asf"}
    with pytest.raises(MidiMotionError) as info:
        ex.ExampleSet.load(_manifest(files, data))
    assert info.value.field == "pieces[0].takes[0].skeleton"
    assert "piece 1 'Waltz', take 1 (b.amc): the skeleton file" in str(info.value)


def test_make_error_has_the_native_attributes():
    err = ex.make_error("went wrong", kind="io", path="a.json", field="pieces[0]")
    assert isinstance(err, MidiMotionError)
    assert (err.kind, err.message, err.path, err.field, err.line, err.byte_offset) == (
        "io", "went wrong", "a.json", "pieces[0]", -1, -1)
    assert str(err) == "a.json, field 'pieces[0]': went wrong"


def test_music_overlap():
    # Take 0..10 s; music starts 2 s into the take and lasts 5 s: overlap 5 s.
    assert ex.music_overlap_s(0.0, 10.0, 2.0, 5.0) == pytest.approx(5.0)
    # Trims 3 s and 2 s: usable take 3..8 s, music 2..7 s: 4 s.
    assert ex.music_overlap_s(0.0, 10.0, 2.0, 5.0, 3.0, 2.0) == pytest.approx(4.0)
    # Music starts before the take (negative offset): music -4..1 s, take 0..10: 1 s.
    assert ex.music_overlap_s(0.0, 10.0, -4.0, 5.0) == pytest.approx(1.0)
    # Music after the take: none.
    assert ex.music_overlap_s(0.0, 10.0, 12.0, 5.0) == 0.0
    # The take's own clock starting later counts.
    assert ex.music_overlap_s(5.0, 10.0, 0.0, 6.0) == pytest.approx(1.0)


def _ramp_take(n, fps):
    t = np.arange(n) / fps
    left = np.stack([t, 2 * t, np.full(n, 0.5)], axis=1)
    right = np.stack([-t, t * t, np.zeros(n)], axis=1)
    return _core.Take(fps=fps, left=left, right=right, left_arm_length=0.6, right_arm_length=0.61,
                      source="ramp", start_s=0.25)


def test_resampling_is_linear_and_keeps_the_clock():
    take = _ramp_take(121, 120.0)  # 1 s at 120 fps
    out = ex.resample_take(take, 60.0)
    assert out.frames == 61 and out.fps == 60.0
    # Halving the rate picks every other frame exactly.
    np.testing.assert_array_equal(out.left, np.asarray(take.left)[::2])
    np.testing.assert_array_equal(out.right, np.asarray(take.right)[::2])
    assert (out.start_s, out.left_arm_length, out.right_arm_length, out.source) == (0.25, 0.6, 0.61, "ramp")
    up = ex.resample_take(take, 200.0)
    assert up.frames == 201
    t = np.arange(201) / 200.0
    # Linear coordinates are reproduced exactly by linear interpolation.
    np.testing.assert_allclose(np.asarray(up.left)[:, 1], 2 * t, atol=1e-12)
    # The last output frame is not after the last input frame.
    assert (up.frames - 1) / 200.0 <= (take.frames - 1) / 120.0 + 1e-12
    assert ex.resample_take(take, 120.0) is take
    with pytest.raises(MidiMotionError):
        ex.resample_take(take, 0.0)


def test_in_memory_take_loads_resampled():
    ref = ex.TakeRef(take=_ramp_take(121, 120.0), offset_s=0.5)
    out = ref.load(60.0)
    assert out.frames == 61
    assert "ramp" in ref.label(0)
