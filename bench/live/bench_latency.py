#!/usr/bin/python3
"""Live Dance latency (issue 15): the compute time from feeding a note-on to
the computed frame that reflects it, against the frame budget.

    MIDIMOTION_BUILD_DIR=build /usr/bin/python3 bench/live/bench_latency.py [--file NAME] [--fps 60]

A real MIDI file of ``../shared/data/midi`` (``MIDIMOTION_SHARED_MIDI``;
skipped with a message when it is missing), its track with most notes,
played into one ``_core.generate.LiveDance`` as Live Dance plays a keyboard
into it: in time order, the frames before each note computed first
(untimed), then, timed, ``note_on`` of every note-on that the same next
frame reflects (a chord, or notes closer than a frame) and ``advance`` to
that frame. Measured through the binding, as the add-on calls it, with the
rig's IK (the BVH writer's arm skeleton) and without. The model is a small
one trained with the causal preset on the bundled synthetic example set:
the cost does not depend on what it learned, only on its size (the default
6 hidden units). Reported: median, 99th percentile and worst over the note
groups, the same for a frame alone (frames without a note), and the ratio
budget / measured (above 1: within the frame budget of 1/fps). The worst
case on a shared machine is mostly the scheduler's (a preempted call).
"""

import argparse
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build")), "python"))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "fidelity"))

from fidelity import data_dir  # noqa: E402
from midimotion import _core  # noqa: E402
from midimotion.examples import ExampleSet  # noqa: E402
from midimotion.training import preset_params, train_example_set  # noqa: E402

DEFAULT_FILE = "miditok_Maestro_1.mid"


def small_causal_model(fps):
    music, motion, learn = preset_params("causal")
    learn.fps, learn.max_iterations, learn.threads = float(fps), 30, 1
    example_set = ExampleSet.load(os.path.join(REPO, "examples", "synthetic", "examples.json"))
    return train_example_set(example_set, music, motion, learn)


def densest_track(path):
    """(index, track) of the file's track with most notes."""
    tracks = list(enumerate(_core.io.read_midi(path).tracks))
    return max(tracks, key=lambda it: np.asarray(it[1].notes.onset_s).size)


def note_groups(notes, fps):
    """[(frame index, [(onset, pitch, velocity)], [(offset, pitch)] before those onsets)]:
    each group the note-ons the same next frame reflects, in time order."""
    on = np.asarray(notes.onset_s)
    order = np.argsort(on, kind="stable")
    offs = sorted(zip(np.asarray(notes.offset_s), np.asarray(notes.pitch).astype(int)))
    groups, k = [], 0
    for i in order:
        frame = int(math.ceil(on[i] * fps - 1e-9))
        if not groups or groups[-1][0] != frame:
            groups.append((frame, [], []))
        while k < len(offs) and offs[k][0] < on[i]:
            groups[-1][2].append(offs[k])
            k += 1
        groups[-1][1].append((float(on[i]), int(notes.pitch[i]), int(notes.velocity[i])))
    return groups


def _off(dance, t, pitch):
    """A note-off, after the last computed frame (one at that frame's time belongs to it)."""
    dance.note_off(max(t, dance.time_s + 1e-9), pitch)


def measure(model, notes, fps, rig):
    """Seconds per note group (feed + advance to its frame) and per frame without notes."""
    dance = _core.generate.LiveDance(model, _core.GenerateParams(fps=float(fps)), rig=rig)
    group_s, plain_s = [], []
    for frame, ons, offs in note_groups(notes, fps):
        first = ons[0][0]
        while dance.frames < frame and dance.frames / fps < first:  # the frames before the note, one at a time
            due = dance.frames / fps
            while offs and offs[0][0] <= due:
                _off(dance, *offs.pop(0))
            t0 = time.perf_counter()
            dance.advance(due)
            plain_s.append(time.perf_counter() - t0)
        for t, pitch in offs:
            _off(dance, t, pitch)
        t0 = time.perf_counter()
        for t, pitch, velocity in ons:
            dance.note_on(t, pitch, velocity)
        dance.advance(frame / fps)
        group_s.append(time.perf_counter() - t0)
    return np.asarray(group_s), np.asarray(plain_s), dance


def line(what, seconds, budget):
    """A table row: median, 99th percentile and worst, each with budget / measured."""
    cells = []
    for value in (np.median(seconds), np.percentile(seconds, 99), np.max(seconds)):
        cells.append("%.3f ms | %.0fx" % (value * 1e3, budget / value))
    return "| %s | %s |" % (what, " | ".join(cells))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--file", default=DEFAULT_FILE, help="a file of the shared MIDI folder (default %s)" % DEFAULT_FILE)
    ap.add_argument("--fps", type=float, default=60.0, help="frame rate of the dance (default 60)")
    args = ap.parse_args()
    folder = data_dir()
    path = os.path.join(folder, args.file) if folder else None
    if path is None or not os.path.isfile(path):
        print("skipped: the shared MIDI file %s is not there (../shared/data/midi beside the checkout, or "
              "MIDIMOTION_SHARED_MIDI)" % args.file)
        return
    index, track = densest_track(path)
    budget = 1.0 / args.fps
    model = small_causal_model(args.fps)
    rig = _core.generate.RigAtRest.bvh_arms((0.6, 0.6))
    rows = ["| path | median | budget / median | 99th percentile | budget / p99 | worst | budget / worst |",
            "|---|---:|---:|---:|---:|---:|---:|"]
    for name, r in (("with the rig's IK", rig), ("hands only", None)):
        groups, plain, dance = measure(model, track.notes, args.fps, r)
        rows.append(line("%s: a note-on to its frame" % name, groups, budget))
        rows.append(line("%s: a frame without notes" % name, plain, budget))
    print("%s, track %d: %d notes in %d groups over %.1f s; %d frames at %g fps (budget %.2f ms)"
          % (args.file, index, np.asarray(track.notes.onset_s).size, len(groups), dance.time_s, dance.frames,
             args.fps, budget * 1e3))
    print("\n".join(rows))


if __name__ == "__main__":
    main()
