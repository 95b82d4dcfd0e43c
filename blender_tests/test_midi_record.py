"""Record MIDI against an Action, with the fake keyboard: the notes land in a
song of the .blend (saved as a MIDI file that reads back through our reader
and mido) and in a new piece of the example set whose take is the Action,
with the timestamps of the fake's stream within one frame; its raw
recording replayed as the input gives the same take. Driven through
the step functions the Record MIDI panel's modal timer calls (background
mode has no event loop, so the test plays the timer and the timeline)."""

import importlib
import os
import shutil
import time
import types

import bpy
import pytest

from blender_version import ADDON, action_fcurves

FPS = 30


def _ops():
    return importlib.import_module(ADDON + ".blender.midi_record")


def _rig_with_action(make_rigs, frames=31):
    """The metarig with an Action that swings the left upper arm over `frames` frames from frame 1."""
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = FPS, 1.0
    rig = make_rigs.build("metarig")
    bone = rig.pose.bones["upper_arm.L"]
    bone.rotation_mode = "XYZ"
    for frame, angle in ((1, 0.0), ((frames + 1) // 2, 0.8), (frames, 0.0)):
        bone.rotation_euler = (angle, 0.0, 0.0)
        bone.keyframe_insert("rotation_euler", frame=frame)
    action = rig.animation_data.action
    action.name = "Swing"
    bpy.context.view_layer.objects.active = rig
    assert action_fcurves(action)
    return rig, action


def _play(ops, context, steps_s=1.0 / FPS, timeout=10.0):
    """Plays the timer and the timeline until the take ends; returns the
    steady-clock time at which playback started (bounds) and the phases seen."""
    s = ops.session()
    first = context.scene.frame_start
    phases, anchor = [], None
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        before = s.now()
        phase = ops.record_step(context)
        if phase == "recording" and anchor is None:
            anchor = (before, s.now())
        phases.append(phase)
        if phase not in ("count_in", "recording"):
            break
        if phase == "recording":
            context.scene.frame_current = first + int(s.timeline_now() * FPS)
        time.sleep(steps_s)
    return anchor, phases


def _script(mm, notes):
    return mm._core.capture.fake_midi_script(notes=notes, step_s=0.085, start_s=0.35)


def _exact_onsets(mm, script, jitter_s, seed, fake_start, anchor_clock):
    """Timeline seconds of each scripted note-on: its arrival on the fake's clock, from playback start."""
    arrivals = mm._core.capture.fake_midi_arrivals(script=script, jitter_s=jitter_s, seed=seed)
    return [(t + fake_start - anchor_clock, int(p)) for t, st, p, v in
            zip(arrivals, script["status"], script["data1"], script["data2"]) if st & 0xF0 == 0x90 and v > 0]


def _mido_onsets(path):
    mido = pytest.importorskip("mido")
    t, out = 0.0, []
    for msg in mido.MidiFile(path):
        t += msg.time
        if msg.type == "note_on" and msg.velocity > 0:
            out.append((t, msg.note))
    return out


def test_fake_take_becomes_a_song_and_a_piece_with_the_action_as_its_take(mm, make_rigs):
    ops = _ops()
    scene = bpy.context.scene
    rig, action = _rig_with_action(make_rigs)
    p = scene.midimotion_midi_record
    p.source, p.action, p.count_in_s, p.bpm, p.save_raw = "fake", action, 0.25, 96.0, True
    p.render_sound = shutil.which("fluidsynth") is not None
    other = bpy.data.actions.new("Other")  # the armature's own Action, back after the take
    rig.animation_data.action = other
    script = _script(mm, 14)
    jitter = 0.004
    t0 = mm._core.capture.steady_clock().now()
    s = ops.open_input(scene, script=script, jitter_s=jitter)
    t1 = s.now()
    try:
        assert ops.start_take(bpy.context) == "count_in"
        assert (scene.frame_start, scene.frame_end) == (1, 31)
        anchor, phases = _play(ops, bpy.context)
        assert phases[0] == "count_in" and "recording" in phases and phases[-1] == "done", phases
        timeline = s.recorder.messages(timeline=True)
        result = ops.finish_take(bpy.context)
    finally:
        ops.close_input()
    # The notes inside the take, each at its arrival within one frame (the
    # uncertainty of the fake's start and of the playback start is ms).
    onsets = _exact_onsets(mm, script, jitter, 1, (t0 + t1) / 2, sum(anchor) / 2)
    assert not [t for t, _ in onsets if abs(t) < 0.01 or abs(t - 1.0) < 0.01], "a note on the take's edge"
    exact = [(t, pitch) for t, pitch in onsets if 0.0 <= t <= 1.0]
    assert len(exact) >= 6
    song_pg = result["song"]
    song = mm._core.io.read_midi(result["path"])
    notes = song.tracks[0].notes
    got = list(zip(notes.onset_s, (int(x) for x in notes.pitch)))
    assert [g[1] for g in got] == [e[1] for e in exact]
    for (g, _), (e, _) in zip(got, exact):
        assert abs(g - e) < 1.0 / FPS
    # The file: within a tick of the recorded timeline times, through mido too.
    tick_s = 60.0 / 96.0 / 960
    recorded_on = [t for t, st, v in zip(timeline["time_s"], timeline["status"], timeline["data2"])
                   if st & 0xF0 == 0x90 and v > 0 and 0.0 <= t <= 1.0]
    assert len(recorded_on) == len(got)
    for (g, _), r, (m, _) in zip(got, recorded_on, _mido_onsets(result["path"])):
        assert abs(g - r) <= tick_s and abs(m - r) <= tick_s + 1e-9
    assert song.summary()["tempo_map"][0]["bpm"] == pytest.approx(96.0, abs=1e-3)
    # Stored in the .blend as an imported song, with its sound strip when fluidsynth is there.
    assert scene.midimotion_songs[song_pg.name].note_count == len(got)
    assert song_pg.duration_s == pytest.approx(1.0, abs=1e-3)
    if p.render_sound:
        songs = importlib.import_module(ADDON + ".blender.songs")
        assert songs.sound_strip(scene, song_pg) is not None
    # The piece: that song, the Action as its take from its first frame.
    piece = scene.midimotion_examples.pieces[-1]
    assert piece.song == song_pg.name and piece.name == "Swing"
    take = piece.takes[0]
    assert take.source == "action:%s/Swing" % rig.name
    assert take.frames == 31 and take.offset_s == 0.0 and take.fps == FPS
    assert "notes" in p.status and "lost" not in p.status
    assert rig.animation_data.action == other
    os.remove(result["path"])

    # The raw recording replayed as the input gives the same take again.
    assert result["raw_path"] and os.path.isfile(result["raw_path"])
    p.source, p.raw_path = "replay", result["raw_path"]
    ops.open_input(scene)
    try:
        ops.start_take(bpy.context)
        _play(ops, bpy.context)
        again = ops.finish_take(bpy.context)
    finally:
        ops.close_input()
    replayed = mm._core.io.read_midi(again["path"]).tracks[0].notes
    assert [int(x) for x in replayed.pitch] == [g[1] for g in got]
    for a, (g, _) in zip(replayed.onset_s, got):
        assert abs(a - g) < 1.0 / FPS
    for path in (again["path"], again["raw_path"], result["raw_path"]):
        if path:
            os.remove(path)


def test_a_keyboard_that_vanishes_mid_take_keeps_what_was_recorded(mm, make_rigs):
    ops = _ops()
    scene = bpy.context.scene
    _rig, action = _rig_with_action(make_rigs)
    p = scene.midimotion_midi_record
    p.source, p.action, p.count_in_s, p.render_sound = "fake", action, 0.0, False
    s = ops.open_input(scene, script=_script(mm, 14), disconnect_at_s=0.75)
    try:
        ops.start_take(bpy.context)
        _anchor, phases = _play(ops, bpy.context)
        assert phases[-1] == "disconnected", phases
        result = ops.finish_take(bpy.context)
    finally:
        ops.close_input()
    assert s.status()["state"] == "disconnected"
    assert any("disconnected" in w and "kept" in w for w in result["warnings"]), result["warnings"]
    assert "input lost" in p.status
    song = mm._core.io.read_midi(result["path"])
    assert 2 <= song.note_count <= 5  # the notes between playback start and 0.75 s after the fake's start
    assert song.duration_s < 0.9
    assert scene.midimotion_examples.pieces[-1].song == result["song"].name
    os.remove(result["path"])


def test_a_take_whose_folder_cannot_be_written_is_kept_in_the_temporary_folder(mm, make_rigs, tmp_path,
                                                                                  monkeypatch):
    ops = _ops()
    scene = bpy.context.scene
    _rig, action = _rig_with_action(make_rigs)
    p = scene.midimotion_midi_record
    p.source, p.action, p.count_in_s, p.render_sound, p.save_raw = "fake", action, 0.0, False, True
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("a file where the take folder would go")
    monkeypatch.setattr(ops, "_folder", lambda: str(blocker / "midi_recorded"))
    ops.open_input(scene, script=_script(mm, 14))
    try:
        ops.start_take(bpy.context)
        _play(ops, bpy.context)
        result = ops.finish_take(bpy.context)
    finally:
        ops.close_input()
    for path in (result["path"], result["raw_path"]):
        assert os.path.isfile(path) and path.startswith(ops._temporary_folder())
    assert sum("could not be written" in w for w in result["warnings"]) == 2, result["warnings"]
    assert mm._core.io.read_midi(result["path"]).note_count >= 6
    for path in (result["path"], result["raw_path"]):
        os.remove(path)


def test_the_real_alsa_input_says_what_is_missing(mm, make_rigs):
    if not mm._core.capture.alsa_midi_available():
        pytest.skip("this build has no ALSA backend")
    if os.path.exists("/dev/snd/seq"):
        pytest.skip("this machine has an ALSA sequencer")
    _rig, action = _rig_with_action(make_rigs)
    p = bpy.context.scene.midimotion_midi_record
    p.source, p.action = "alsa", action
    with pytest.raises(RuntimeError, match="/dev/snd/seq"):
        bpy.ops.midimotion.midi_record()
    assert _ops().session() is None
    assert len(bpy.context.scene.midimotion_songs) == 0
    # Refresh lists no port and says why (a warning, not an error).
    assert bpy.ops.midimotion.midi_inputs_refresh() == {"FINISHED"}
    props = importlib.import_module(ADDON + ".props.midi_record")
    assert [item[0] for item in props.PORT_ITEMS] == [""]


def test_record_needs_an_action(make_rigs):
    _rig_with_action(make_rigs)
    assert not bpy.ops.midimotion.midi_record.poll()


def test_the_panel_draws_with_this_blenders_layout(make_rigs):
    from test_compat import _Layout

    _rig, action = _rig_with_action(make_rigs)
    bpy.context.scene.midimotion_midi_record.action = action
    calls = []
    bpy.types.MIDIMOTION_PT_midi_record.draw(types.SimpleNamespace(layout=_Layout(calls)), bpy.context)
    props = [a[1] for name, a, _kw in calls if name == "prop"]
    assert {"source", "port", "action", "count_in_s", "bpm"} <= set(props)
    assert ("operator", ("midimotion.midi_record",)) in [(n, a[:1]) for n, a, _kw in calls]
