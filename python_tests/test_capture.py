"""Capture from Python and the command line, with the fake performer (no hardware)."""

import numpy as np
import pytest

from midimotion import _core
from midimotion import capture as mm_capture

cap = _core.capture


def _calibrated_recorder(seconds, **fake):
    clock = cap.SimulatedClock(5.0)
    rec = cap.Recorder(cap.fake_device(duration_s=seconds, clock=clock, **fake))
    rec.start()
    assert rec.wait(30.0)
    s = rec.samples()
    t, sensor, pos = s["time_s"] - 5.0, s["sensor"], s["position"]
    mean = lambda lo, hi: np.array([pos[(sensor == k) & (t >= lo) & (t < hi)].mean(axis=0) for k in (0, 1)])
    rec.calibration = cap.calibrate(mean(0.25, 0.75), mean(1.25, 1.75))
    return rec


def test_recorder_take_matches_the_fake_performer():
    rec = _calibrated_recorder(12.0)
    st = rec.status()
    assert st["state"] == "ended"
    assert st["samples_per_sensor"] == [12 * 240, 12 * 240]
    assert st["dropped"] == 0
    info = rec.take_info(60.0, 7.0)
    take = info["take"]
    assert take.frames == 12 * 60
    assert info["offset_s"] == pytest.approx(2.0)
    assert take.left_arm_length == pytest.approx(0.6, abs=1e-3)
    times = np.arange(take.frames) / 60.0
    truth = cap.to_body(rec.calibration, cap.fake_truth(sensor=0, times=times))
    assert np.abs(take.left - truth).max() < 0.002  # Hydra positions are whole millimetres
    # Samples arrive as numpy arrays of one row per record.
    s = rec.samples()
    assert s["position"].shape == (2 * 12 * 240, 3) and s["quat_wxyz"].shape[1] == 4


def test_raw_recording_round_trip_gives_the_same_take(tmp_path):
    rec = _calibrated_recorder(6.0, layout="fastrak", rate_hz=60.0, chunk_bytes=5, skip_frames=[100])
    assert rec.status()["dropped"] == 2
    live = rec.take(60.0, 7.0)
    path = str(tmp_path / "take.mmraw")
    _core.io.write_raw_recording(rec.raw_recording(), path)
    back = _core.io.read_raw_recording(path)
    assert back.device_kind == "fastrak" and back.calibration.valid
    info = cap.take_from_raw(back, 60.0, 7.0)
    assert np.array_equal(info["take"].left, live.left)
    assert np.array_equal(info["take"].right, live.right)


def test_disconnection_keeps_the_take():
    clock = cap.SimulatedClock(0.0)
    rec = cap.Recorder(cap.fake_device(disconnect_at_s=3.0, clock=clock))
    rec.start()
    assert rec.wait(30.0)
    st = rec.status()
    assert st["state"] == "disconnected"
    assert any("kept" in w["message"] for w in st["warnings"])
    assert rec.take(60.0, 0.0).frames == 180


def test_errors_are_midimotion_errors(tmp_path):
    bad = tmp_path / "bad.mmraw"
    bad.write_bytes(b"not a recording at all")
    with pytest.raises(_core.MidiMotionError) as info:
        _core.io.read_raw_recording(str(bad))
    assert info.value.kind == "not_format"
    with pytest.raises(_core.MidiMotionError) as info:
        cap.open_device("fastrak", str(tmp_path / "no-such-tty"))
    assert info.value.kind == "device"
    with pytest.raises(_core.MidiMotionError):
        cap.fake_device(layout="liberty")
    found = cap.enumerate()
    assert isinstance(found["devices"], list) and found["message"]


def test_session_steps_with_the_fake():
    s = mm_capture.CaptureSession.open("fake", rate_hz=240.0, shoulders_s=0.3, rest_s=0.3)
    s.start()
    try:
        import time

        deadline = time.monotonic() + 5
        while s.status()["last_time_s"] - s.status()["first_time_s"] < 0.25 and time.monotonic() < deadline:
            time.sleep(0.01)
        s.capture_pose("shoulders", 0.2)
        while s.status()["last_time_s"] - s.status()["first_time_s"] < 0.55 and time.monotonic() < deadline:
            time.sleep(0.01)
        s.capture_pose("rest", 0.2)
        cal = s.calibrate()
        assert cal.right_arm_length == pytest.approx(0.6, abs=0.005)
        s.begin_take(duration_s=0.5, count_in_s=0.2)
        phases = []
        while s.tick() in ("count_in", "recording") and time.monotonic() < deadline + 5:
            phases.append(s.phase)
            s.latest()
            time.sleep(0.01)
        assert "count_in" in phases and "recording" in phases
        info = s.end_take(fps=60.0)
        assert abs(info["take"].frames - 42) <= 2
        assert info["offset_s"] == pytest.approx(0.2, abs=0.02)
        assert info["raw"].metadata["music_start_s"]
    finally:
        s.stop()


def test_cli_fake_then_replay(cli, tmp_path):
    raw = tmp_path / "demo.mmraw"
    out = cli("capture", "fake", "-o", raw, "--seconds", "6")
    assert "calibrated" in out.stdout
    if not hasattr(_core.io, "write_take_csv"):
        pytest.skip("the CSV take writer has not landed yet")
    csv = tmp_path / "take.csv"
    out = cli("capture", "replay", raw, "-o", csv)
    assert "360 frames" in out.stdout  # 6 s at 60 fps
    take, meta = _core.io.read_take_csv(str(csv))
    assert take.frames == 360
    assert float(meta["offset_s"]) == pytest.approx(2.0)
    listing = cli("capture", "list")
    assert "fake" in listing.stdout


def test_body_to_blender_axes():
    p = mm_capture.body_to_blender([[0.1, 0.2, 0.3]], shoulder_height=1.5)
    assert p.tolist() == [[0.1, -0.3, 1.7]]
