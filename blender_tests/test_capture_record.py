"""Capture in Blender with the fake performer: live view, calibration and two
takes recorded to a song into an example-set piece, through the same step
functions the Capture panel's modal timer calls (background mode has no
event loop, so the test plays the timer)."""

import os
import time

import bpy
import pytest

from blender_version import ADDON
from smf_bytes import smf, track


def _midi(seconds=3.0):
    """A format-0 SMF at the default 120 bpm (480 ticks = 0.5 s): one note per half second."""
    events = []
    for k in range(int(seconds / 0.5)):
        events += [(480 * k, bytes([0x90, 60 + k % 12, 100])), (480 * (k + 1), bytes([0x80, 60 + k % 12, 0]))]
    return smf(0, 480, track(events))


def _modules():
    import importlib

    return (importlib.import_module(ADDON + ".blender.capture"),
            importlib.import_module(ADDON + ".blender.examples"),
            importlib.import_module(ADDON + ".blender.songs"))


def _wait_fake_time(session, seconds, timeout=10.0):
    """Waits until the fake performer's own clock has run `seconds`, playing the UI timer."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        st = session.status()
        if st["samples"] and st["last_time_s"] - st["first_time_s"] >= seconds:
            return
        time.sleep(0.01)
    raise AssertionError("the fake device did not run %.1f s" % seconds)


def _record(ops, context, timeout=20.0):
    ops.start_take(context)
    deadline = time.monotonic() + timeout
    phases = set()
    while time.monotonic() < deadline:
        phase = ops.live_step(context)
        phases.add(phase)
        if phase not in ("count_in", "recording"):
            break
        time.sleep(1.0 / 60.0)
    assert {"count_in", "recording"} <= phases
    return ops.finish_take(context)


def test_two_fake_takes_land_in_the_example_set(mm):
    ops, examples, songs = _modules()
    scene = bpy.context.scene
    song, _ = songs.store_song(scene, _midi(3.0), name="Capture Song")
    assert abs(song.duration_s - 3.0) < 1e-6
    examples.add_piece(scene, "Piece", song.name, 0)
    p = scene.midimotion_capture
    p.source = "fake"
    p.fake_rate = 240.0
    p.count_in_s = 0.4
    p.fps = 60.0
    s = ops.open_session(scene)
    try:
        # Calibration from the fake's script: hands on shoulders, then at rest.
        _wait_fake_time(s, 0.9)
        assert ops.calibrate_pose(scene, "shoulders") is None
        _wait_fake_time(s, 1.9)
        cal = ops.calibrate_pose(scene, "rest")
        assert cal.valid
        assert cal.left_arm_length == pytest.approx(0.6, abs=0.005)
        # Live view: the empties follow the hands (left hand on the +X side in Blender).
        ops.live_step(bpy.context)
        left, right = (bpy.data.objects[n] for n in ops.EMPTY_NAMES)
        assert left.location.x > right.location.x
        takes = [_record(ops, bpy.context) for _ in range(2)]
    finally:
        ops.close_session()
    piece = scene.midimotion_examples.pieces[0]
    assert len(piece.takes) == 2
    for (pg, warnings), stored in zip(takes, piece.takes):
        assert pg.name == stored.name
        # count-in + song at 60 fps (the last frame may fall either side of the end)
        assert abs(stored.frames - (0.4 + 3.0) * 60) <= 2
        assert stored.offset_s == pytest.approx(0.4, abs=0.03)
        assert stored.left_arm_length == pytest.approx(0.6, abs=0.005)
        assert stored.fps == 60.0
        assert not [w for w in warnings if "lost" in w]
        # The raw recording was saved and decodes to the same take again.
        assert stored.source.endswith(".mmraw") and os.path.isfile(stored.source)
        again = mm.capture.replay_to_take(stored.source, fps=60.0)
        assert again["offset_s"] == pytest.approx(stored.offset_s, abs=1e-6)  # a float32 property
        take = examples.take_from_pg(stored)
        assert again["take"].frames == stored.frames
        assert again["take"].left.tolist() == take.left.tolist()
        assert again["take"].right.tolist() == take.right.tolist()
        os.remove(stored.source)


def test_training_on_captured_takes(mm):
    training = pytest.importorskip(ADDON + ".midimotion.training",
                                   reason="the training pipeline has not landed yet")
    ops, examples, songs = _modules()
    scene = bpy.context.scene
    song, _ = songs.store_song(scene, _midi(3.0), name="Capture Song")
    examples.add_piece(scene, "Piece", song.name, 0)
    p = scene.midimotion_capture
    p.count_in_s = 0.2
    p.save_raw = False
    s = ops.open_session(scene)
    try:
        _wait_fake_time(s, 0.9)
        ops.calibrate_pose(scene, "shoulders")
        _wait_fake_time(s, 1.9)
        ops.calibrate_pose(scene, "rest")
        for _ in range(2):
            pg, _ = _record(ops, bpy.context)
            pg.trim_start_s = 0.2  # the song is short; the default trims would leave nothing
            pg.trim_end_s = 0.1
    finally:
        ops.close_session()
    example_set = examples.example_set_from_scene(scene)
    learn = mm._core.LearnParams(max_iterations=5, hidden_units=3, threads=1)
    assert [len(p.takes) for p in example_set.pieces] == [2]
    model = training.train_example_set(example_set, learn=learn)
    text = model.to_json()
    assert '"version"' in text and len(text) > 200
    # The model knows the captured performer's arm length (from the calibration).
    import json
    import re

    lengths = [float(m) for m in re.findall(r'"arm_length":\s*([0-9.eE+-]+)', text)]
    assert lengths and all(abs(v - 0.6) < 0.01 for v in lengths)
    json.loads(text)


def test_panel_operators_say_why_not(mm):
    assert hasattr(bpy.types, "MIDIMOTION_PT_capture")
    assert not bpy.ops.midimotion.capture_record.poll()
    assert not bpy.ops.midimotion.capture_calibrate.poll()
    assert bpy.ops.midimotion.capture_list() == {"FINISHED"}
