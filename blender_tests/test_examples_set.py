"""An example set built in Blender from songs and takes: the in-memory set for
training, save and reload of the .blend, export to a JSON manifest and load
into a fresh file, and errors as reports."""

import importlib
import json
import os

import bpy
import numpy as np
import pytest

from blender_version import ADDON
from smf_bytes import smf, tempo_event, track


def _equal_notes_smf(pitches, bpm=120, division=480, beats=0.5):
    """A type 1 SMF: a conductor track and one track of equal notes."""
    step = int(beats * division)
    notes = []
    for k, p in enumerate(pitches):
        notes += [(k * step, bytes([0x90, p, 80])), ((k + 1) * step, bytes([0x80, p, 0]))]
    return smf(1, division, track([(0, tempo_event(bpm))]), track(notes))


def _bl():
    return importlib.import_module(ADDON + ".blender.examples")


def _take(mm, n=120, fps=60.0, phase=0.0):
    t = np.arange(n) / fps
    left = np.stack([0.2 + 0.1 * np.sin(3 * t + phase), 0.1 * np.cos(2 * t), 0.3 + 0.0 * t], axis=1)
    right = np.stack([-0.2 - 0.1 * np.sin(t), 0.05 * t, 0.25 + 0.0 * t], axis=1)
    return mm._core.Take(fps=fps, left=left, right=right, left_arm_length=0.6, right_arm_length=0.62,
                         source="test")


def _build(mm, tmp_path):
    """Two songs imported through the MIDI part's operator, two pieces, three takes."""
    paths = []
    for name, pitches in (("scale", range(60, 68)), ("arpeggio", [60, 64, 67, 72] * 3)):
        path = tmp_path / (name + ".mid")
        path.write_bytes(_equal_notes_smf(list(pitches)))
        paths.append(str(path))
        assert bpy.ops.midimotion.import_midi(filepath=str(path), add_sound=False) == {"FINISHED"}
        assert bpy.ops.midimotion.example_piece_add() == {"FINISHED"}
    scene = bpy.context.scene
    bl = _bl()
    ex = scene.midimotion_examples
    assert [(p.name, p.song, p.track) for p in ex.pieces] == [("scale track 1", "scale", 1),
                                                              ("arpeggio track 1", "arpeggio", 1)]
    bl.add_take(scene, 0, _take(mm), source="capture:test", offset_s=0.5)
    t = bl.add_take(scene, 0, _take(mm, n=150, phase=1.0), source="b.csv", offset_s=-0.25, hands="left")
    t.trim_start_s, t.trim_end_s = 0.5, 0.75
    bl.add_take(scene, 1, _take(mm, n=200, fps=120.0, phase=2.0), source="c.csv", offset_s=0.0, hands="right")
    return paths


def _describe(example_set):
    return [(p.name, p.track, [(t.name, t.offset_s, t.trim_start_s, t.trim_end_s, t.hands) for t in p.takes])
            for p in example_set.pieces]


def _same_samples(set_a, set_b):
    for pa, pb in zip(set_a.pieces, set_b.pieces):
        for ta, tb in zip(pa.takes, pb.takes):
            a, b = ta.load(None), tb.load(None)
            assert (a.fps, a.frames) == (b.fps, b.frames)
            np.testing.assert_array_equal(np.asarray(a.left), np.asarray(b.left))
            np.testing.assert_array_equal(np.asarray(a.right), np.asarray(b.right))


def test_example_set_from_scene_is_ready_for_training(mm, tmp_path):
    paths = _build(mm, tmp_path)
    s = _bl().example_set_from_scene(bpy.context.scene)
    assert s.fps == 60.0
    assert _describe(s) == [
        ("scale track 1", 1, [("test", 0.5, 3.0, 2.0, "both"), ("b", -0.25, 0.5, 0.75, "left")]),
        ("arpeggio track 1", 1, [("c", 0.0, 3.0, 2.0, "right")])]
    notes, program, duration = s.pieces[0].load_notes()
    native = mm._core.io.read_midi(paths[0])
    np.testing.assert_array_equal(notes.onset_s, native.tracks[1].notes.onset_s)
    assert duration == pytest.approx(native.duration_s) and duration == pytest.approx(2.0)
    take = s.pieces[1].takes[0].load(s.fps)  # 120 fps stored, 60 fps for training
    assert (take.fps, take.frames) == (60.0, 100)
    d = s.piece_takes(s.pieces[0])
    assert d["frames"] == 120 and d["hands"] == [0, 1]


def test_overlap_shown_per_take(mm, tmp_path):
    _build(mm, tmp_path)
    scene = bpy.context.scene
    bl = _bl()
    piece = scene.midimotion_examples.pieces[0]
    duration = bl.song_duration_s(scene, piece)
    assert duration == pytest.approx(2.0)
    # Take 1: 2 s long, music from 0.5 s to 2.5 s: overlap 1.5 s; after trims (3 s, 2 s) none.
    assert bl.take_overlap_s(piece.takes[0], duration) == pytest.approx(1.5)
    assert bl.take_overlap_s(piece.takes[0], duration, trimmed=True) == 0.0
    # Take 2: 2.5 s, music -0.25..1.75 s; trimmed take 0.5..1.75 s: 1.25 s.
    assert bl.take_overlap_s(piece.takes[1], duration, trimmed=True) == pytest.approx(1.25)


def test_everything_survives_save_and_reload(mm, tmp_path):
    _build(mm, tmp_path)
    before = _bl().example_set_from_scene(bpy.context.scene)
    path = str(tmp_path / "set.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    after = _bl().example_set_from_scene(bpy.context.scene)
    assert _describe(after) == _describe(before)
    assert [p.midi for p in after.pieces] == [p.midi for p in before.pieces]
    _same_samples(before, after)


def test_export_then_load_into_a_fresh_file_gives_the_same_set(mm, tmp_path):
    paths = _build(mm, tmp_path)
    before = _bl().example_set_from_scene(bpy.context.scene)
    out = tmp_path / "export" / "examples.json"
    assert bpy.ops.midimotion.examples_export(filepath=str(out)) == {"FINISHED"}
    data = json.loads(out.read_text())
    assert data["format"] == "midimotion-examples" and data["version"] == 1 and data["fps"] == 60
    assert [p["midi"] for p in data["pieces"]] == ["songs/scale.mid", "songs/arpeggio.mid"]
    with open(paths[0], "rb") as f:
        assert (tmp_path / "export" / "songs" / "scale.mid").read_bytes() == f.read()
    motions = [t["motion"] for p in data["pieces"] for t in p["takes"]]
    assert all(m.startswith("takes/") and m.endswith(".csv") for m in motions)
    assert all((tmp_path / "export" / m).is_file() for m in motions)
    # The manifest also stands outside Blender.
    outside = mm.examples.ExampleSet.load(str(out))
    assert _describe(outside) == _describe(before)

    bpy.ops.wm.read_homefile(use_empty=True)
    assert bpy.ops.midimotion.examples_import(filepath=str(out)) == {"FINISHED"}
    scene = bpy.context.scene
    assert [s.name for s in scene.midimotion_songs] == ["scale", "arpeggio"]
    after = _bl().example_set_from_scene(scene)
    assert _describe(after) == _describe(before)
    assert [p.midi for p in after.pieces] == [p.midi for p in before.pieces]
    _same_samples(before, after)
    # Loading again reuses the songs (same bytes) and replaces the pieces.
    assert bpy.ops.midimotion.examples_import(filepath=str(out)) == {"FINISHED"}
    assert len(scene.midimotion_songs) == 2 and len(scene.midimotion_examples.pieces) == 2


def test_bad_manifests_are_error_reports_and_change_nothing(mm, tmp_path):
    _build(mm, tmp_path)
    out = tmp_path / "export" / "examples.json"
    bpy.ops.midimotion.examples_export(filepath=str(out))
    data = json.loads(out.read_text())
    os.unlink(str(tmp_path / "export" / data["pieces"][1]["takes"][0]["motion"]))
    scene = bpy.context.scene
    before = _describe(_bl().example_set_from_scene(scene))
    with pytest.raises(RuntimeError) as info:
        bpy.ops.midimotion.examples_import(filepath=str(out))
    assert "piece 2 'arpeggio track 1', take 1 (c): the motion file" in str(info.value)
    data["version"] = 7
    bad = tmp_path / "export" / "v7.json"
    bad.write_text(json.dumps(data))
    with pytest.raises(RuntimeError) as info:
        bpy.ops.midimotion.examples_import(filepath=str(bad))
    assert "version 7 is not supported" in str(info.value)
    assert _describe(_bl().example_set_from_scene(scene)) == before


def test_a_piece_without_its_song_names_the_piece(mm, tmp_path):
    _build(mm, tmp_path)
    scene = bpy.context.scene
    scene.midimotion_examples.pieces[1].song = "gone"
    with pytest.raises(mm.MidiMotionError) as info:
        _bl().example_set_from_scene(scene)
    assert "piece 2 'arpeggio track 1': the song 'gone' is not in the scene" in str(info.value)
    with pytest.raises(RuntimeError):
        bpy.ops.midimotion.examples_export(filepath=str(tmp_path / "x.json"))
    assert not (tmp_path / "x.json").exists()


def test_list_operators_add_move_remove(mm, tmp_path):
    _build(mm, tmp_path)
    ex = bpy.context.scene.midimotion_examples
    ex.piece_index = 0
    assert bpy.ops.midimotion.example_piece_move(direction="DOWN") == {"FINISHED"}
    assert [p.song for p in ex.pieces] == ["arpeggio", "scale"] and ex.piece_index == 1
    piece = ex.pieces[1]
    piece.take_index = 1
    assert bpy.ops.midimotion.example_take_move(direction="UP") == {"FINISHED"}
    assert [t.name for t in piece.takes] == ["b", "test"]
    assert bpy.ops.midimotion.example_take_remove() == {"FINISHED"}
    assert [t.name for t in piece.takes] == ["test"]
    assert bpy.ops.midimotion.example_piece_remove() == {"FINISHED"}
    assert [p.song for p in ex.pieces] == ["arpeggio"]
    bpy.ops.wm.read_homefile(use_empty=True)
    assert not bpy.ops.midimotion.example_piece_add.poll()
    assert not bpy.ops.midimotion.example_take_remove.poll()


def test_the_bundled_synthetic_set_loads(mm, repo_dir):
    path = os.path.join(repo_dir, "examples", "synthetic", "examples.json")
    if not os.path.isfile(path):
        pytest.skip("the bundled synthetic example set is not built")
    outside = mm.examples.ExampleSet.load(path)
    assert bpy.ops.midimotion.examples_import(filepath=path) == {"FINISHED"}
    inside = _bl().example_set_from_scene(bpy.context.scene)

    def timing(s):
        return [(p.name, p.track, [(t.offset_s, t.trim_start_s, t.trim_end_s, t.hands) for t in p.takes])
                for p in s.pieces]

    assert timing(inside) == timing(outside)
    assert sum(len(p.takes) for p in inside.pieces) >= 3
    _same_samples(outside, inside)


class _Layout:
    """Stands in for a UILayout: accepts every call, returns itself."""

    def __init__(self):
        self.calls = []

    def __getattr__(self, name):
        def call(*args, **kwargs):
            self.calls.append((name, args, kwargs))
            return self
        return call

    def __setattr__(self, name, value):
        object.__setattr__(self, name, value)


def test_panels_draw_without_errors(mm, tmp_path):
    _build(mm, tmp_path)
    ui = importlib.import_module(ADDON + ".ui.examples_panel")
    for panel in (ui.MIDIMOTION_PT_examples, ui.MIDIMOTION_PT_example_bones):
        fake = type("P", (), {"layout": _Layout(), "_draw_takes": staticmethod(
            ui.MIDIMOTION_PT_examples._draw_takes)})()
        panel.draw(fake, bpy.context)
        labels = [c[2].get("text", "") for c in fake.layout.calls if c[0] == "label"]
        if panel is ui.MIDIMOTION_PT_examples:
            assert "Music: 3.00 s" in labels  # the active piece: 12 eighths at 120 bpm
            assert any(text.startswith("Overlaps music") for text in labels)
    ex = bpy.context.scene.midimotion_examples
    for ul, data, prop in ((ui.MIDIMOTION_UL_example_pieces, ex, "pieces"),
                           (ui.MIDIMOTION_UL_example_takes, ex.pieces[0], "takes")):
        item = getattr(data, prop)[0]
        ul.draw_item(None, bpy.context, _Layout(), data, item, 0, data, "", 0)


def test_offsets_typed_in_the_panel_keep_their_digits(mm, tmp_path):
    _build(mm, tmp_path)
    take = bpy.context.scene.midimotion_examples.pieces[0].takes[0]
    take.offset_s, take.trim_start_s = 0.1, 2.3
    ref = _bl().example_set_from_scene(bpy.context.scene).pieces[0].takes[0]
    assert (ref.offset_s, ref.trim_start_s) == (0.1, 2.3)
