#!/usr/bin/python3
"""Times music feature extraction (SPEC 3) and motion analysis (SPEC 2).

    MIDIMOTION_BUILD_DIR=build /usr/bin/python3 bench/features/bench_features.py

Music: a dense made-up 3-minute track (a melody of 16 notes a second plus a
3-note chord every half second, 3960 notes) at 60 fps, best of 5 wall and
process CPU times. Motion: 3 pieces x 4 SYNTHETIC reference-performer takes of
3.5 minutes at 60 fps (about 150k frames), best of 3.
"""

import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build")), "python"))
from midimotion import _core  # noqa: E402


def best(fn, reps):
    wall, cpu, out = 1e9, 1e9, None
    for _ in range(reps):
        w, c = time.perf_counter(), time.process_time()
        out = fn()
        wall, cpu = min(wall, time.perf_counter() - w), min(cpu, time.process_time() - c)
    return wall, cpu, out


def main():
    rng = np.random.default_rng(1)
    on = np.sort(np.concatenate([np.arange(0, 180, 1 / 16), np.repeat(np.arange(0, 180, 0.5), 3)]))
    notes = _core.NoteArrays(on, on + rng.uniform(0.05, 1.5, on.size), rng.integers(40, 90, on.size),
                             rng.integers(20, 127, on.size))
    wall, cpu, f = best(lambda: _core.music.extract_features(notes, 0, None, 60.0, 180 * 60), 5)
    print("music features: %d notes, %d frames x (41 + 22): best wall %.1f ms, cpu %.1f ms"
          % (len(notes), f.frames, wall * 1e3, cpu * 1e3))
    frames = 210 * 60
    on2 = np.arange(1.0, 209.0, 0.25)
    melody = _core.NoteArrays(on2, on2 + 0.2, 60 + (np.arange(on2.size) * 7) % 13, np.full(on2.size, 90))
    takes = [_core.motion.perform(melody, 0, {"onset_weight": 0.3}, s, 60.0, frames + 60, 0.5) for s in range(4)]
    pieces = [dict(takes=takes, offset_s=[0.5] * 4, trim_start_s=[3.0] * 4, trim_end_s=[2.0] * 4,
                   frames=frames)] * 3
    wall, cpu, a = best(lambda: _core.motion.analyse(pieces), 3)
    print("motion analysis: 3 pieces x 4 takes x %d frames: best wall %.1f ms, cpu %.1f ms (S = %d)"
          % (frames, wall * 1e3, cpu * 1e3, a.window_frames))


if __name__ == "__main__":
    main()
