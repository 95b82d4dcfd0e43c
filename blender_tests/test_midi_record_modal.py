"""The modal Record MIDI path as a user meets it, in a windowed Blender.

``midi_record_modal_driver.py`` runs in Debian's Blender under Xvfb (as
test_train_modal.py does, with its own throw-away profile and the add-on zip
installed): it clicks Record MIDI with the fake keyboard against a 2 s
Action, lets one take run to the end frame, stops another with a
simulated Esc and a third by stopping playback, and records what it saw. The tests assert that playback ran
during the take, that the recorder's timeline stayed within one frame of
the frame Blender played, that the UI never stalled, and what was stored.
Skipped, with the reason, where there is no windowed Blender or xvfb-run.
"""

import os

import pytest

from windowed import require_window, run_driver, tail

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DRIVER = os.path.join(HERE, "midi_record_modal_driver.py")
TIMEOUT_S = 90.0
FPS = 30.0
MAX_GAP_S = 0.5


@pytest.fixture(scope="module")
def run(tmp_path_factory, build_dir):
    xvfb_run = require_window("Record MIDI")
    return run_driver(xvfb_run, tmp_path_factory.mktemp("windowed_midi"), build_dir, DRIVER, [REPO], TIMEOUT_S)


def _recording(rec):
    return [s for s in rec["samples"] if s[3] == "recording" and s[4] is not None]


def _assert_playback_follows_the_timeline(rec):
    """While recording, Blender played, and each frame it set (frame 1 = 0 s)
    was within one frame of where the recorder's clock put the timeline then."""
    samples = _recording(rec)
    assert len(samples) >= 2, rec["samples"]
    assert all(s[1] for s in samples[1:]), "playback was not running during the take: %s" % samples
    frames = rec["frames"]
    # (software drawing on a loaded machine may take half a second a frame)
    assert len({f[1] for f in frames}) >= 2, "Blender set %d frames during the take: %s" % (len(frames), rec["samples"])
    # Blender plays frame 1 + floor(seconds played * fps): the timeline is in
    # [0, 1) frames past the start of the frame shown, give or take the
    # moment between Blender setting the frame and the handler reading the clock.
    ahead = [f[2] * FPS - (f[1] - 1) for f in frames]
    print("MIDI record: timeline ahead of the played frame by", ["%.3f" % a for a in ahead])
    off = [f for f, a in zip(frames, ahead) if not -0.1 <= a <= 1.1]
    assert not off, "the played frame and the recorder's timeline differ by more than a frame: %s" % off


def _assert_responsive(run, rec):
    ticks = [t for t in run[0]["ticks"] if rec["t_invoke"] <= t <= rec["t_end"]]
    times = [rec["t_invoke"]] + ticks + [rec["t_end"]]
    gap = max(b - a for a, b in zip(times, times[1:]))
    assert gap < MAX_GAP_S, "the UI thread stalled %.2f s during the take" % gap


def test_the_windowed_run_ends_cleanly(run):
    data, rc, output, seconds = run
    assert data["ran"] == ["complete", "esc", "stop"]
    assert rc == 0, "the windowed Blender exited with %d:\n%s" % (rc, tail(output))
    assert seconds < 60.0


def test_a_take_runs_with_playback_to_the_end_frame(run):
    rec = run[0]["scenarios"]["complete"]
    assert rec["invoke_returned"] == ["RUNNING_MODAL"]
    phases = [s[3] for s in rec["samples"]]
    assert "count_in" in phases and "recording" in phases
    count_in = [s for s in rec["samples"] if s[3] == "count_in"]
    assert not any(s[1] for s in count_in[:-1]), "playback started during the count-in"
    _assert_playback_follows_the_timeline(rec)
    _assert_responsive(run, rec)
    assert rec["modal_returned"] == ["FINISHED"] and rec["timer_removed"] and not rec["playing_after"]
    (song,) = rec["songs"]
    assert song["duration_s"] == pytest.approx(60 / FPS, abs=1e-3)
    assert song["notes"] >= 4  # the default script: a note every 0.25 s
    (piece,) = rec["pieces"]
    assert piece["song"] == song["name"]
    assert [t[1:] for t in piece["takes"]] == [[61, 0.0]]


def test_esc_ends_the_take_early_and_keeps_it(run):
    rec = run[0]["scenarios"]["esc"]
    assert rec["esc_returned"][0] == ["PRESS", "FINISHED"]
    assert rec["modal_returned"] == ["FINISHED"] and rec["timer_removed"] and not rec["playing_after"]
    _assert_playback_follows_the_timeline(rec)
    song = rec["songs"][-1]
    # It ends where the operator saw the Esc: the next event after the press, once the UI is free.
    assert rec["timeline_at_esc"] <= song["duration_s"] + 1e-3 < rec["timeline_at_esc"] + MAX_GAP_S, song
    assert song["duration_s"] < 60 / FPS - 0.3
    assert len(rec["pieces"]) == 2 and rec["pieces"][-1]["song"] == song["name"]


def test_stopping_playback_ends_the_take_and_keeps_it(run):
    rec = run[0]["scenarios"]["stop"]
    assert rec["modal_returned"] == ["FINISHED"] and rec["timer_removed"] and not rec["playing_after"]
    song = rec["songs"][-1]
    assert rec["timeline_at_stop"] <= song["duration_s"] + 1e-3 < rec["timeline_at_stop"] + MAX_GAP_S, song
    assert len(rec["pieces"]) == 3 and rec["pieces"][-1]["song"] == song["name"]
