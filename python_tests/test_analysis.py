"""Music features, motion analysis and the reference performer through the
Python package; the features command; the SYNTHETIC example set reproduces."""

import csv
import filecmp
import os
import subprocess
import sys

import numpy as np
import pytest

from midimotion import _core
from smf_bytes import smf, tempo_event, track

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _notes(rows):
    a = np.array(rows, dtype=float)
    return _core.NoteArrays(a[:, 0], a[:, 1], a[:, 2].astype(int), a[:, 3].astype(int))


def test_features_shapes_names_and_values():
    notes = _notes([[1.0, 3.0, 60, 127]])
    f = _core.music.extract_features(notes, 0, {"sustain": 1}, 10.0)
    assert f.spatial.shape == (31, 41) and f.temporal.shape == (31, 22)
    assert len(_core.music.SPATIAL_NAMES) == 41 and len(_core.music.TEMPORAL_NAMES) == 22
    assert f.spatial.flags["C_CONTIGUOUS"]
    assert f.loudness[20] == pytest.approx(0.5, abs=1e-12)
    assert np.allclose(f.times[:3], [0.0, 0.1, 0.2])
    assert f.loudness_maxima_s.tolist() == pytest.approx([1.0005])
    assert f.phrases.tolist() == [[1.0, 3.0]]
    with pytest.raises(_core.MidiMotionError) as e:
        _core.music.extract_features(notes, 0, {"kappa": 3.0}, 10.0)
    assert e.value.field == "MusicParams.kappa"


def test_analyse_recovers_performer_peaks():
    # Quarter notes with every onset a call: the analysis finds the peaks.
    on = np.arange(2.0, 12.0, 0.5)
    notes = _core.NoteArrays(on, on + 0.4, np.full(on.size, 64), np.full(on.size, 80))
    habits = dict(_core.motion.performer_habits(), onset_weight=1.0, timing_jitter_s=0.0,
                  skip_probability=0.0, spatial_jitter_m=0.0)
    plan = _core.motion.perform_plan(notes, 0, habits, 3, 60.0, -1, 0.5)
    takes = [_core.motion.perform(notes, 0, habits, s, 60.0, -1, 0.5) for s in (1, 2)]
    res = _core.motion.analyse([dict(takes=takes, offset_s=[0.5, 0.5], trim_start_s=[0, 0],
                                     trim_end_s=[0, 0], hands=["both", "left"], frames=12 * 60)])
    assert res.window_frames == 30  # peaks every 0.5 s at 60 fps
    found = res.pieces[0].left.peak_times_s[0]
    assert np.allclose(found, plan["called_s"], atol=1 / 60 + 1e-9)
    assert res.pieces[0].right.peak_times_s[1].size == 0  # the second take gave only its left hand
    left = res.pieces[0].left
    assert left.valid.dtype == bool and left.valid.all()
    assert left.peak[int(4.0 * 60)] == 1.0
    assert res.left.v_max > 0.5 and res.left.arm_length == pytest.approx(0.6)
    with pytest.raises(_core.MidiMotionError):
        _core.motion.perform(notes, 0, {"no_such_habit": 1.0})


def _write_midi(path, notes):
    """A one-track type-0 SMF at 120 bpm (0.5 s a beat), 480 ticks a beat."""
    events = []
    for on, off, pitch, vel in notes:
        events.append((int(on * 960), 1, bytes((0x90, pitch, vel))))
        events.append((int(off * 960), 0, bytes((0x80, pitch, 0))))
    data = track([(0, tempo_event(120))] + [(tick, payload) for tick, _o, payload in sorted(events)])
    with open(path, "wb") as f:
        f.write(smf(0, 480, data))


def test_features_command(cli, tmp_path):
    midi = tmp_path / "song.mid"
    _write_midi(midi, [(0.5, 1.0, 60, 100), (1.0, 1.5, 67, 100), (1.5, 2.0, 62, 100)])
    out = tmp_path / "features.csv"
    proc = cli("features", midi, "--track", 0, "--fps", 10, "--contour-smoothing-s", 0, "-o", out)
    assert "frames at 10 fps" in proc.stdout
    with open(out) as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["time"] + list(_core.music.SPATIAL_NAMES) + list(_core.music.TEMPORAL_NAMES)
    assert len(rows) == 1 + 21  # ceil(2.0 * 10) + 1 frames
    row12 = dict(zip(rows[0], map(float, rows[13])))  # t = 1.2 s
    assert row12["time"] == pytest.approx(1.2)
    assert row12["pitch_w9"] == 67.0
    assert row12["density_3"] == pytest.approx(2.0)  # W3 = [0.7, 1.2] holds the onset at 1.0
    bad = cli("features", midi, "--track", 5, "-o", out, check=False)
    assert bad.returncode == 2 and "track 5" in bad.stderr


def test_synthetic_example_set_reproduces(tmp_path):
    """The committed SYNTHETIC set is what examples/make_synthetic.py makes."""
    build = os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build"))
    proc = subprocess.run([sys.executable, os.path.join(REPO, "examples", "make_synthetic.py"),
                           "--out", str(tmp_path)], capture_output=True, text=True,
                          env=dict(os.environ, MIDIMOTION_BUILD_DIR=build))
    assert proc.returncode == 0, proc.stderr
    committed = os.path.join(REPO, "examples", "synthetic")
    made = sorted(os.path.relpath(os.path.join(d, f), tmp_path)
                  for d, _, files in os.walk(tmp_path) for f in files)
    assert "examples.json" in made and len([m for m in made if m.endswith(".csv")]) >= 9
    for rel in made:
        assert filecmp.cmp(os.path.join(tmp_path, rel), os.path.join(committed, rel), shallow=False), \
            "%s differs from the committed file: rerun examples/make_synthetic.py" % rel


def test_hump_windows_follow_each_peaks_reach_on_real_dance_mocap(shared_data):
    # MotionParams.hump_windows 1 measures m and v over each peak's own
    # oscillation; the generator puts a peak at m + sqrt(v). On real dance
    # (CMU subjects 5 and 60, and a BVH clip of another capture) that
    # follows the height of each peak (its distance from the mean
    # position) closely for every clip and hand; the window S mixes
    # neighbouring peaks where they come faster than S (r down to 0.65).
    d = os.path.join(shared_data, "mocap")
    clips = {amc: _core.io.read_amc(os.path.join(d, amc), os.path.join(d, asf)) for asf, amc in (
        ("cmu_05.asf", "cmu_05_02.amc"), ("cmu_05.asf", "cmu_05_11.amc"), ("cmu_60.asf", "cmu_60_10.amc"))}
    clips["bvh11_131_03.bvh"] = _core.io.read_bvh(os.path.join(d, "bvh11_131_03.bvh"))
    worst = {0: 1.0, 1: 1.0}
    for name, clip in clips.items():
        take = _core.io.extract_take(clip, None, 60.0)
        n = int(take.frames)
        targets = {mode: _core.motion.analyse([{"takes": [take], "frames": n}],
                                              _core.MotionParams(hump_windows=mode), 60.0).pieces[0]
                   for mode in (0, 1)}
        for hand in ("left", "right"):
            pos = np.asarray(getattr(take, hand))
            height = np.linalg.norm(pos - pos.mean(axis=0), axis=1)
            frames = np.round(np.asarray(getattr(targets[0], hand).peak_times_s[0]) * 60.0).astype(int)
            assert len(frames) >= 4, (name, hand)
            for mode, t in targets.items():
                h = getattr(t, hand)
                reach = np.asarray(h.mu_m)[frames] + np.sqrt(np.asarray(h.mu_v)[frames])
                worst[mode] = min(worst[mode], float(np.corrcoef(reach, height[frames])[0, 1]))
    assert worst[1] > 0.85 and worst[1] > worst[0] + 0.1, worst
