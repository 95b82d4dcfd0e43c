"""Takes in the .blend: stored samples, add_take, save and reload, takes from
CSV files through the operator, hand paths in the viewport."""

import importlib
import os

import bpy
import numpy as np
import pytest

from blender_version import ADDON


def _examples():
    return importlib.import_module(ADDON + ".blender.examples")


def _take(mm, n=90, fps=30.0, phase=0.0, source="synthetic"):
    t = np.arange(n) / fps
    left = np.stack([0.2 + 0.1 * np.sin(t + phase), 0.1 * np.cos(2 * t), 0.3 + 0.01 * t], axis=1)
    right = np.stack([-0.2 - 0.1 * np.sin(t), 0.05 * t, 0.25 + 0.0 * t], axis=1)
    return mm._core.Take(fps=fps, left=left, right=right, left_arm_length=0.61, right_arm_length=0.6,
                         source=source, start_s=0.5)


def _same_take(a, b):
    assert a.frames == b.frames and a.fps == b.fps and a.start_s == b.start_s
    np.testing.assert_array_equal(np.asarray(a.left), np.asarray(b.left))
    np.testing.assert_array_equal(np.asarray(a.right), np.asarray(b.right))
    assert (a.left_arm_length, a.right_arm_length) == (b.left_arm_length, b.right_arm_length)


def test_add_take_stores_the_samples_exactly(mm):
    bl = _examples()
    scene = bpy.context.scene
    piece = bl.add_piece(scene, "Waltz", "song.mid", 1)
    take = _take(mm)
    pg = bl.add_take(scene, 0, take, source="/somewhere/a1.csv", offset_s=1.25, hands="left")
    assert scene.midimotion_examples.pieces[0] == piece
    assert (pg.name, pg.source, pg.offset_s, pg.hands) == ("a1", "/somewhere/a1.csv", 1.25, "left")
    assert (pg.trim_start_s, pg.trim_end_s) == (3.0, 2.0)
    assert (pg.frames, pg.fps) == (90, 30.0)
    assert pg.duration_s == pytest.approx(3.0)
    _same_take(bl.take_from_pg(pg), take)
    # A second take of the same name gets a unique one and becomes active.
    pg2 = bl.add_take(scene, 0, _take(mm, phase=1.0), source="/elsewhere/a1.csv", offset_s=0.0)
    assert pg2.name == "a1.002"
    assert piece.take_index == 1


def test_add_take_refuses_bad_arguments(mm):
    bl = _examples()
    scene = bpy.context.scene
    with pytest.raises(mm.MidiMotionError) as info:
        bl.add_take(scene, 0, _take(mm), source="x", offset_s=0.0)
    assert info.value.field == "piece_index"
    bl.add_piece(scene, "P", "s", 0)
    with pytest.raises(mm.MidiMotionError) as info:
        bl.add_take(scene, 0, _take(mm), source="x", offset_s=0.0, hands="both hands")
    assert info.value.field == "hands"


def test_corrupt_samples_are_refused(mm):
    bl = _examples()
    scene = bpy.context.scene
    bl.add_piece(scene, "P", "s", 0)
    pg = bl.add_take(scene, 0, _take(mm), source="x", offset_s=0.0)
    pg.frames = 91
    with pytest.raises(mm.MidiMotionError) as info:
        bl.take_from_pg(pg)
    assert "stored samples" in str(info.value)


def test_takes_survive_save_and_reload(mm, tmp_path):
    bl = _examples()
    scene = bpy.context.scene
    scene.midimotion_examples.fps = 50.0
    bl.add_piece(scene, "One", "a.mid", 1)
    bl.add_piece(scene, "Two", "b.mid", 2)
    takes = [_take(mm, n=40 + 10 * k, phase=k) for k in range(3)]
    bl.add_take(scene, 0, takes[0], source="a", offset_s=0.5)
    bl.add_take(scene, 1, takes[1], source="b", offset_s=-1.0, hands="right")
    t = bl.add_take(scene, 1, takes[2], source="c", offset_s=2.0)
    t.trim_start_s, t.trim_end_s = 1.5, 0.25
    path = str(tmp_path / "set.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    assert len(bpy.context.scene.midimotion_examples.pieces) == 0
    bpy.ops.wm.open_mainfile(filepath=path)
    ex = bpy.context.scene.midimotion_examples
    assert ex.fps == 50.0
    assert [(p.name, p.song, p.track, len(p.takes)) for p in ex.pieces] == [
        ("One", "a.mid", 1, 1), ("Two", "b.mid", 2, 2)]
    stored = [ex.pieces[0].takes[0], ex.pieces[1].takes[0], ex.pieces[1].takes[1]]
    for pg, take in zip(stored, takes):
        _same_take(bl.take_from_pg(pg), take)
    assert (stored[1].offset_s, stored[1].hands) == (-1.0, "right")
    assert (stored[2].trim_start_s, stored[2].trim_end_s) == (1.5, 0.25)


def test_take_from_csv_through_the_operator_equals_the_native_reader(mm, tmp_path):
    bl = _examples()
    scene = bpy.context.scene
    bl.add_piece(scene, "P", "s", 0)
    paths = []
    for k in range(2):
        paths.append(str(tmp_path / ("take%d.csv" % k)))
        mm._core.io.write_take_csv(paths[-1], _take(mm, n=30 + k, fps=60.0, phase=k))
    result = bpy.ops.midimotion.example_take_add_file(
        directory=str(tmp_path), files=[{"name": os.path.basename(p)} for p in paths], offset_s=0.75)
    assert result == {"FINISHED"}
    takes = scene.midimotion_examples.pieces[0].takes
    assert [t.name for t in takes] == ["take0", "take1"]
    for pg, path in zip(takes, paths):
        native, _meta = mm._core.io.read_take_csv(path)
        _same_take(bl.take_from_pg(pg), native)
        assert pg.offset_s == 0.75 and pg.source == path


def test_a_bad_csv_is_an_error_report_and_adds_nothing(mm, tmp_path):
    bl = _examples()
    scene = bpy.context.scene
    bl.add_piece(scene, "P", "s", 0)
    good = str(tmp_path / "good.csv")
    mm._core.io.write_take_csv(good, _take(mm))
    bad = tmp_path / "bad.csv"
    bad.write_text("time,left_x,left_y\n0,1,2\n")
    with pytest.raises(RuntimeError) as info:  # how bpy.ops raises an operator's error report
        bpy.ops.midimotion.example_take_add_file(directory=str(tmp_path),
                                                 files=[{"name": "good.csv"}, {"name": "bad.csv"}])
    assert "bad.csv" in str(info.value)
    assert len(scene.midimotion_examples.pieces[0].takes) == 0


def test_hand_paths_are_curves_through_the_samples(mm):
    bl = _examples()
    scene = bpy.context.scene
    piece = bl.add_piece(scene, "P", "s", 0)
    take = _take(mm, n=50)
    pg = bl.add_take(scene, 0, take, source="x", offset_s=0.0)
    root = bl.show_hand_paths(scene, piece, pg, location=(1.0, 2.0, 3.0))
    kids = sorted(root.children, key=lambda o: o.name)
    assert [o.name for o in kids] == ["P / x left hand", "P / x right hand"]
    for obj, positions in zip(kids, (take.left, take.right)):
        pts = obj.data.splines[0].points
        co = np.empty(len(pts) * 4, dtype=np.float32)
        pts.foreach_get("co", co)
        np.testing.assert_allclose(co.reshape(-1, 4)[:, :3], np.asarray(positions), atol=1e-6)
    # Body frame y (up) ends up on Blender's z, z (forward) on -y, at the cursor.
    bpy.context.view_layer.update()
    world = np.array(kids[0].matrix_world)
    p = np.asarray(take.left)[7]
    expected = np.array([p[0] + 1.0, -p[2] + 2.0, p[1] + 3.0])
    np.testing.assert_allclose((world @ np.append(p, 1.0))[:3], expected, atol=1e-6)
    # Shown again: replaced, not duplicated.
    bl.show_hand_paths(scene, piece, pg)
    assert len([o for o in bpy.data.objects if o.name.startswith("P / x")]) == 3
