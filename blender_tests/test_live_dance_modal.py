"""The modal Live Dance operator as a user meets it, in a windowed Blender.

``live_dance_modal_driver.py`` runs in Debian's Blender under Xvfb (as
test_midi_record_modal.py does, with its own throw-away profile and the
add-on zip installed): it clicks Live Dance on the metarig with a tiny model
and the fake keyboard, stops one dance with a simulated Esc (notes and
motion kept) and another with a right-click (nothing kept), and records what
it saw. The tests assert that the timer kept the dance at the timeline's
now, that the arms moved in the viewport while it ran and came back to their
pose after, that the UI never stalled, and what was kept. Skipped, with the
reason, where there is no windowed Blender or xvfb-run.
"""

import os

import pytest

from windowed import require_window, run_driver, scenario, tail

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DRIVER = os.path.join(HERE, "live_dance_modal_driver.py")
TIMEOUT_S = 120.0
FPS = 30.0
MAX_GAP_S = 0.5


@pytest.fixture(scope="module")
def run(tmp_path_factory, build_dir):
    xvfb_run = require_window("Live Dance")
    return run_driver(xvfb_run, tmp_path_factory.mktemp("windowed_live"), build_dir, DRIVER, [REPO], TIMEOUT_S)


def _dancing(rec):
    return [s for s in rec["samples"] if s[1] is not None and s[2] is not None]


def _assert_the_dance_keeps_up_and_moves(run, rec):
    samples = _dancing(rec)
    assert len(samples) >= 4, rec["samples"]  # (software drawing may take 0.2 s a loop)
    # Each sample's newest frame is at most a frame before the timeline's now
    # at the last timer tick, which a loaded machine may delay.
    lag = [s[1] - s[2] for s in samples]
    print("Live Dance: newest frame behind the timeline by", ["%.3f" % x for x in lag[::5]])
    assert min(lag) >= -1e-6 and max(lag) < MAX_GAP_S, lag
    moving = [s for s in samples if s[2] >= 2.5]  # the tiny model's first peak (see the driver)
    assert len({tuple(round(v, 5) for v in s[3] + s[4]) for s in moving}) >= 2, "the arm did not move"
    last, before = samples[-1][3] + samples[-1][4], rec["before"][1] + rec["before"][2]
    assert any(abs(a - b) > 1e-3 for a, b in zip(last, before)), "the arm kept its pose from before"
    # The viewport drew the dance: several different hand poses.
    draws = rec["draws"]
    assert len(draws) >= 2 and len({tuple(round(v, 5) for v in d[1]) for d in draws}) >= 2, draws
    ticks = [t for t in run.data["ticks"] if rec["t_invoke"] <= t <= rec["t_end"]]
    times = [rec["t_invoke"]] + ticks + [rec["t_end"]]
    assert max(b - a for a, b in zip(times, times[1:])) < MAX_GAP_S, "the UI thread stalled during the dance"


def test_the_windowed_run_ends_cleanly(run):
    assert run.data["ran"] == ["esc", "right_click"]
    assert run.returncode == 0, "the windowed Blender exited with %d:\n%s" % (run.returncode, tail(run.output))


def test_esc_stops_the_dance_and_keeps_the_notes_and_the_motion(run):
    rec = scenario(run, "esc")
    assert rec["invoke_returned"] == ["RUNNING_MODAL"]
    assert rec["esc_returned"][0] == ["PRESS", "FINISHED"]
    assert rec["modal_returned"] == ["FINISHED"] and rec["timer_removed"] and rec["session_closed"]
    _assert_the_dance_keeps_up_and_moves(run, rec)
    (song,) = rec["songs"]
    assert song["notes"] >= 4  # the fake's default script: a note every 0.25 s from 0.5 s
    # The take ends where the operator saw the Esc.
    assert rec["timeline_at_stop"] <= song["duration_s"] + 1e-3 < rec["timeline_at_stop"] + MAX_GAP_S, song
    assert rec["action"] is not None and rec["action"].startswith("Live Dance")
    assert "kept song" in rec["status"]


def test_a_right_click_stops_the_dance_and_the_arms_return_to_their_pose(run):
    rec = scenario(run, "right_click")
    assert rec["right_click_returned"][0] == ["PRESS", "FINISHED"]
    assert rec["modal_returned"] == ["FINISHED"] and rec["timer_removed"] and rec["session_closed"]
    _assert_the_dance_keeps_up_and_moves(run, rec)
    flat = [[v for q in rec[k] for v in q] for k in ("after", "before")]
    assert flat[0] == pytest.approx(flat[1], abs=1e-6)
    # Nothing kept: the song and the Action are still only the first dance's.
    assert len(rec["songs"]) == 1 and rec["actions"] == scenario(run, "esc")["actions"]
    assert "kept" not in rec["status"]
