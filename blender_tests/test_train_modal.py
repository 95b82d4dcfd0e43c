"""The modal Train path as a user meets it, in a windowed Blender.

Headless ``blender -b`` (this suite) has no window, so the operator's
timer, its progress, Esc and its clean-up only run in a second Blender that
has one: ``train_modal_driver.py`` runs in Blender under Xvfb (a virtual X
display), with its own throw-away user profile and the add-on zip installed
and enabled. It clicks Train in the 3D View (INVOKE_DEFAULT), presses Esc
through ``Window.event_simulate`` (hence ``--enable-event-simulate``), lets
a second training finish, and closes the window of a third, loads a file
during a fourth and quits during a fifth; it records what it saw and the
tests below assert on that record. Blender starts once for the whole module
(about 20 s).

Xvfb's OpenGL is Mesa's software rasteriser (llvmpipe, OpenGL 4.5; Blender
3.4 needs 3.3), so neither a GPU nor extra environment is needed:
LIBGL_ALWAYS_SOFTWARE=1 gives the same renderer. Skipped, with the reason,
where xvfb-run is missing (Debian's package ``xvfb``; tools/setup.sh
installs it, so it runs in CI).

Alone: ``blender -b --factory-startup --python-exit-code 1 --python
blender_tests/run.py -- -q blender_tests/test_train_modal.py`` (with the
throw-away profile tools/test.sh sets up).
"""

import os

import pytest

from windowed import require_window, run_driver, scenario, tail

HERE = os.path.dirname(os.path.abspath(__file__))
DRIVER = os.path.join(HERE, "train_modal_driver.py")
MANIFEST = os.path.join(os.path.dirname(HERE), "examples", "synthetic", "examples.json")
TIMEOUT_S = 150.0  # the driver's own watchdog stops it at 90 s
# Longest pause of the 20 Hz app timer while training (0.2-0.5 s seen, the
# software redraws). Each training lasts seconds, so a UI thread blocked by
# it would pause for seconds.
MAX_GAP_S = 1.5


@pytest.fixture(scope="module")
def run(tmp_path_factory, build_dir):
    """Runs the driver once; returns a windowed.Run (results, exit status, output, seconds)."""
    xvfb_run = require_window("Train")
    if not os.path.isfile(MANIFEST):
        pytest.fail("the bundled synthetic example set is missing: %s" % MANIFEST)
    return run_driver(xvfb_run, tmp_path_factory.mktemp("windowed"), build_dir, DRIVER, [MANIFEST], TIMEOUT_S)


def _between(times, t0, t1):
    return [t for t in times if t0 <= t <= t1]


def _training_samples(rec):
    return [s for s in rec["samples"] if s[1]]


def _assert_progress_rises(rec, below=1.0):
    samples = _training_samples(rec)
    values = [s[2] for s in samples]
    assert values == sorted(values), "progress went down: %s" % values
    inside = sorted({v for v in values if 0.0 < v < below})
    assert len(inside) >= 3, "progress did not pass through intermediate values: %s" % values
    assert all(s[3] in ("Training...", "Cancelling...") for s in samples), samples


def _assert_responsive(run, rec, t0, t1):
    """A separate app timer kept its rate and the 3D View kept redrawing while training."""
    data = run[0]
    times = [t0] + _between(data["ticks"], t0, t1) + [t1]
    gap = max(b - a for a, b in zip(times, times[1:]))
    assert gap < MAX_GAP_S, "the UI thread stalled: the app timer paused %.2f s (of %.1f s training)" % (gap, t1 - t0)
    draws = _between(data["draws"], t0, t1)
    assert len(draws) >= 3, "the 3D View was drawn %d times in %.1f s of training" % (len(draws), t1 - t0)
    assert rec["timer_events"] >= 3, "the operator saw %d timer events" % rec["timer_events"]


def _status_bar(run, t0, t1):
    return [text for t, text in run[0]["status_bar"] if t0 <= t <= t1]


def _assert_cleaned_up(rec, after):
    done = rec["after_modal"]
    assert done["timer_removed"], "the operator's timer was not removed"
    assert not done["running"] and not after["running"]
    assert done["job"]["done"], "the training thread was still running after the operator ended"


def test_the_windowed_run_ends_cleanly_within_a_minute(run):
    data, rc, output, seconds = run
    assert data["gpu"], "no OpenGL renderer"
    assert data["ran"] == ["cancel", "complete", "close_window", "reload", "quit"]
    assert rc == 0, "the windowed Blender exited with %d:\n%s" % (rc, tail(output))
    assert seconds < 60.0, "the windowed run took %.0f s" % seconds


def test_esc_cancels_while_the_ui_stays_responsive(run):
    rec = scenario(run, "cancel")
    after = rec["after"]
    assert rec["invoke_returned"] == ["RUNNING_MODAL"] and rec["invoke_timer_added"]
    assert _training_samples(rec), "running never became True"
    _assert_progress_rises(rec)
    _assert_responsive(run, rec, rec["t_invoke"], rec["t_esc"])
    texts = _status_bar(run, rec["t_invoke"], rec["t_esc"])
    assert any(t and t.startswith("MIDI Motion: training") and "Esc to cancel" in t for t in texts), texts
    # Esc: the job is cancelled, the operator ends within a timer tick or two, cleaned up.
    assert rec["esc_returned"][0] == ["PRESS", "RUNNING_MODAL"], \
        "the Esc that cancels was passed on to Blender's own Esc keys: %s" % rec["esc_returned"]
    assert rec["modal_returned"] == ["CANCELLED"]
    assert after["t"] - rec["t_esc"] < 3.0
    assert rec["job"]["failure"] == "cancelled" and rec["job"]["step"] < rec["job"]["total"]
    _assert_cleaned_up(rec, after)
    assert after["status"] == "Training cancelled"
    assert after["models"] == [] and after["helper"] is None, "a cancelled training stored something"
    assert _status_bar(run, rec["t_esc"], after["t"])[-1] is None, "the status bar text was not cleared"
    assert "cancel_calls" not in rec


def test_a_finished_training_stores_the_model_and_shows_curves(run):
    rec = scenario(run, "complete")
    after = rec["after"]
    assert rec["invoke_returned"] == ["RUNNING_MODAL"]
    _assert_progress_rises(rec)
    training = _training_samples(rec)
    _assert_responsive(run, rec, rec["t_invoke"], training[-1][0])
    assert rec["modal_returned"] == ["FINISHED"]
    assert rec["job"]["failure"] is None and rec["job"]["step"] == rec["job"]["total"]
    _assert_cleaned_up(rec, after)
    assert after["progress"] == 1.0
    assert after["models"] == ["Modal"]
    assert after["status"].startswith("Trained 'Modal' in "), after["status"]
    assert rec["same_as_direct"], "the modal training learned other networks than a direct one"
    assert after["helper"] is not None, "the learned curves were not shown"
    assert after["helper"]["fcurves"] >= 20 and after["helper"]["keys"] == [rec["piece_frames"]]
    assert _status_bar(run, training[-1][0], after["t"])[-1] is None, "the status bar text was not cleared"
    assert "cancel_calls" not in rec


def _assert_cancelled_by_blender(run, name, why):
    """Blender ended the operator itself: cancel() ran once, without error,
    stopped the training, dropped it and cleaned up."""
    rec = scenario(run, name)
    assert rec["invoke_returned"] == ["RUNNING_MODAL"] and _training_samples(rec)
    assert rec.get("cancel_calls") == 1, "Blender did not cancel the operator when %s" % why
    assert "cancel_error" not in rec, rec.get("cancel_error")
    assert "modal_returned" not in rec
    done = rec["after_cancel"]
    assert done["timer_removed"], "the operator's timer was not removed"
    assert not done["running"]
    assert done["job"]["done"] and done["job"]["failure"] == "cancelled", done["job"]
    return rec


def _assert_runs_on(run, rec, t_event, t_after):
    """The event loop went on after the event and the status bar text was cleared."""
    assert _between(run[0]["ticks"], t_after, rec["after"]["t"]), "the event loop stopped"
    assert _status_bar(run, t_event, t_after)[-1] is None, "the status bar text was not cleared"


def test_closing_its_window_cancels_the_training(run):
    rec = _assert_cancelled_by_blender(run, "close_window", "its window closed")
    assert rec["windows_after"] == 1
    assert "Closed" not in rec["after"]["models"] and not rec["after"]["running"]
    assert rec["after"]["status"] == "Training cancelled", "the panel still says %r" % rec["after"]["status"]
    _assert_runs_on(run, rec, rec["t_close"], rec["t_closed"])


def test_loading_a_file_cancels_the_training(run):
    rec = _assert_cancelled_by_blender(run, "reload", "a file was loaded")
    # The loaded file's scene: nothing of the training.
    assert rec["after"] == dict(rec["after"], models=[], status="", running=False)
    _assert_runs_on(run, rec, rec["t_load"], rec["t_loaded"])


def test_quitting_cancels_the_training(run):
    _assert_cancelled_by_blender(run, "quit", "Blender quit")
