#!/usr/bin/python3
"""Makes the bundled SYNTHETIC example set in examples/synthetic/.

Everything here is made up by code: the pieces are composed below from a
seeded generator, written as Standard MIDI Files (type 1: a conductor track
with tempo and metre, then the music track), read back through the native MIDI
reader, and danced to by the reference performer of the native core
(``_core.motion.perform``, rules documented in
native/include/midimotion/motion/reference_performer.h), which writes one CSV
take per seed. No recorded motion of any person is involved.

Run with the built package on the path, from the repository's root:

    MIDIMOTION_BUILD_DIR=build /usr/bin/python3 examples/make_synthetic.py [--out DIR]

The output is byte-for-byte reproducible (a test reruns it and compares). The
files are written by the small writers in this script rather than by the
native io writers, so their bytes do not change when those writers' number
formatting does; the script reads every file back through the native readers
where they exist to check that they parse.
"""

import argparse
import json
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(os.environ.get("MIDIMOTION_BUILD_DIR", os.path.join(REPO, "build")), "python"))

from midimotion import _core  # noqa: E402

DIVISION = 480          # ticks per quarter note
FPS = 60.0              # frame rate of the takes and of the example set
TAKE_SEEDS = (1, 2, 3, 4)
SOURCE = "SYNTHETIC: MIDI composed by code, motion by the MIDI Motion reference performer"


# ---- composition -----------------------------------------------------------

class Gen:
    """The core's seeded generator (identical on every platform)."""

    def __init__(self, seed):
        self.rng = _core.Rng(seed)

    def uniform(self, lo=0.0, hi=1.0):
        return lo + (hi - lo) * self.rng.uniform()

    def below(self, n):
        return min(n - 1, int(self.rng.uniform() * n))

    def choice(self, items):
        return items[self.below(len(items))]


C_MAJOR = (0, 2, 4, 5, 7, 9, 11)


def scale_pitch(degree, root=60, scale=C_MAJOR):
    octave, step = divmod(degree, len(scale))
    return root + 12 * octave + scale[step]


def melody_with_phrases(seed):
    """A piano melody in four phrases separated by rests, moving by steps and
    leaps up to high points, louder in the middle of the phrase with an
    accent on every third note; a ritardando (tempo change) in the last
    phrase."""
    g = Gen(seed)
    notes, beat, degree = [], 0.0, 2
    for phrase in range(4):
        lengths = [0.5, 0.5, 1.0, 0.5, 0.5, 1.0, 0.5, 0.5, 0.5, 0.5, 2.0]
        for k, length in enumerate(lengths):
            if g.uniform() < 0.3:
                degree += 4 + g.below(2)          # a leap up
            else:
                degree += g.choice((-1, -1, 1, 1, 2, -2))
            degree = max(-3, min(11, degree))
            arch = 1.0 - abs(k - len(lengths) / 2) / (len(lengths) / 2)
            vel = int(50 + 30 * arch + g.uniform(-6, 6)) + (28 if k % 3 == 0 else 0)  # accents
            notes.append((beat, length * 0.9, scale_pitch(degree), vel))
            beat += length
        beat += 3.0                                 # the rest that ends the phrase
        degree = 2 + g.below(3)
    tempo = [(0.0, 100.0), (35.0, 76.0)]  # each phrase is 8 beats + 3 of rest
    return notes, tempo, 0, "SYNTHETIC melody with phrase gaps"


def rhythmic_loud_soft(seed):
    """Eighth notes on a two-note figure, soft and loud sections of four bars
    alternating, with syncopated accents: a piece for loudness."""
    g = Gen(seed)
    notes = []
    figure = (0, 0, 2, 0, 0, 2, 0, 1)  # steps only: no pitch leaps
    for bar in range(14):
        loud = (bar // 4) % 2 == 1
        for e in range(8):
            beat = bar * 4 + e * 0.5
            accent = e in (0, 3, 6) if loud else e == 0
            base = 92 if loud else 52
            vel = min(127, base + (30 if accent else 0) + int(g.uniform(-5, 5)))
            notes.append((beat, 0.4, 48 + figure[e] + (2 if bar % 2 else 0), vel))
    return notes, [(0.0, 126.0)], 33, "SYNTHETIC rhythmic loud and soft"


def chords_with_leaps(seed):
    """Sustained string chords, one per beat, whose top voice leaps up to a
    high note now and then and falls back, with a swell every eighth chord;
    a piece mostly for pitch."""
    g = Gen(seed)
    notes = []
    roots = (0, 5, 7, 3, 8, 5, 7, 0)
    for k in range(52):
        root = 48 + roots[(k // 2) % len(roots)]
        top = 81 + g.below(4) if g.uniform() < 0.45 else 70 + g.below(5)
        vel = 58 + int(g.uniform(-5, 5)) + (22 if k % 8 == 0 else 0)
        for p in (root, root + 7, root + 12, top):
            notes.append((float(k), 0.95, p, vel))
    return notes, [(0.0, 120.0)], 48, "SYNTHETIC sustained chords with leaps"


def held_out_mixture(seed):
    """Not in the manifest: a piano piece mixing a melody with leaps, loud
    accents and chords, for trying generation on music the model never saw."""
    g = Gen(seed)
    notes, beat, degree = [], 0.0, 4
    for bar in range(16):
        for e in range(4):
            if g.uniform() < 0.15:
                degree += 5
            else:
                degree += g.choice((-1, 1, -2, 1))
            degree = max(0, min(12, degree))
            vel = 100 if e == 0 and bar % 2 == 0 else 62 + int(g.uniform(-6, 6))
            notes.append((beat, 0.45, scale_pitch(degree), vel))
            if e == 0:
                notes.append((beat, 0.9, scale_pitch(degree) - 12, vel - 10))
            beat += 0.5 if bar % 4 != 3 else 1.0
        if bar % 4 == 3:
            beat += 1.5
    return notes, [(0.0, 110.0)], 0, "SYNTHETIC held-out mixture"


PIECES = (
    ("synthetic_melody", melody_with_phrases, 11),
    ("synthetic_rhythm", rhythmic_loud_soft, 12),
    ("synthetic_chords", chords_with_leaps, 13),
)
HELD_OUT = ("synthetic_heldout", held_out_mixture, 14)


# ---- a tiny Standard MIDI File writer (type 1) -----------------------------

def _vlq(n):
    out = [n & 0x7F]
    n >>= 7
    while n:
        out.append(0x80 | (n & 0x7F))
        n >>= 7
    return bytes(reversed(out))


def _track_chunk(events):
    """events: (tick, order, bytes); written sorted, with an end of track."""
    data, last = bytearray(), 0
    for tick, _order, payload in sorted(events, key=lambda e: (e[0], e[1])):
        data += _vlq(tick - last) + payload
        last = tick
    data += _vlq(0) + b"\xff\x2f\x00"
    return b"MTrk" + struct.pack(">I", len(data)) + bytes(data)


def _ticks(beat):
    return int(round(beat * DIVISION))


def smf_bytes(notes, tempo, program, title):
    conductor = [(0, 0, b"\xff\x03" + _vlq(len(title)) + title.encode("ascii")),
                 (0, 1, b"\xff\x58\x04\x04\x02\x18\x08")]
    for beat, bpm in tempo:
        us = int(round(60e6 / bpm))
        conductor.append((_ticks(beat), 2, b"\xff\x51\x03" + us.to_bytes(3, "big")))
    name = title + " (music)"
    music = [(0, 0, b"\xff\x03" + _vlq(len(name)) + name.encode("ascii")),
             (0, 1, bytes((0xC0, program)))]
    for beat, length, pitch, vel in notes:
        music.append((_ticks(beat), 3, bytes((0x90, pitch, vel))))
        music.append((_ticks(beat + length), 2, bytes((0x80, pitch, 64))))  # offs before ons
    header = b"MThd" + struct.pack(">IHHH", 6, 1, 2, DIVISION)
    return header + _track_chunk(conductor) + _track_chunk(music)


# ---- CSV takes (the issue 3 format) ----------------------------------------

def take_csv_text(take, extra):
    lines = ["# fps: %g" % take.fps,
             "# left_arm_length: %g" % take.left_arm_length,
             "# right_arm_length: %g" % take.right_arm_length,
             "# source: %s" % take.source]
    lines += ["# %s: %s" % (k, v) for k, v in extra]
    lines.append("time,left_x,left_y,left_z,right_x,right_y,right_z")
    left, right = take.left, take.right
    for i in range(take.frames):
        row = (i / take.fps,) + tuple(left[i]) + tuple(right[i])
        lines.append(",".join("%.5f" % (0.0 if abs(v) < 5e-6 else v) for v in row))
    return "\n".join(lines) + "\n"


def write_bytes(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


# ---- the set -----------------------------------------------------------------

def make(out_dir):
    songs = os.path.join(out_dir, "songs")
    takes_dir = os.path.join(out_dir, "takes")
    manifest = {"format": "midimotion-examples", "version": 1, "fps": FPS, "pieces": [],
                "synthetic": True, "source": SOURCE,
                "held_out_midi": ["songs/%s.mid" % HELD_OUT[0]]}
    for name, compose, seed in PIECES + (HELD_OUT,):
        notes, tempo, program, title = compose(seed)
        midi_path = os.path.join(songs, name + ".mid")
        write_bytes(midi_path, smf_bytes(notes, tempo, program, title))
        song = _core.io.read_midi(midi_path)  # the notes in seconds, as every tool will see them
        track = song.tracks[1]
        if name == HELD_OUT[0]:
            continue
        piece = {"name": name, "midi": "songs/%s.mid" % name, "track": 1, "takes": [],
                 "synthetic": True}
        for k, take_seed in enumerate(TAKE_SEEDS):
            offset = 1.0 + 0.25 * k  # the performer starts before the music
            take = _core.motion.perform(track.notes, int(track.program), None, seed * 100 + take_seed,
                                        FPS, -1, offset)
            take.source = "SYNTHETIC reference performer, %s take %d" % (name, k + 1)
            rel = "takes/%s_take%d.csv" % (name, k + 1)
            write_bytes(os.path.join(out_dir, rel),
                        take_csv_text(take, [("synthetic", "true"), ("offset_s", "%g" % offset)]).encode("ascii"))
            piece["takes"].append({"name": "%s take %d (SYNTHETIC)" % (name, k + 1), "motion": rel,
                                   "offset_s": offset, "trim_start_s": 3.0, "trim_end_s": 2.0,
                                   "hands": "both"})
        manifest["pieces"].append(piece)
    text = json.dumps(manifest, indent=2, sort_keys=False) + "\n"
    write_bytes(os.path.join(out_dir, "examples.json"), text.encode("ascii"))
    check(out_dir, manifest)
    return manifest


def check(out_dir, manifest):
    """Reads everything back through the native readers that exist."""
    for piece in manifest["pieces"]:
        song = _core.io.read_midi(os.path.join(out_dir, piece["midi"]))
        assert len(song.tracks[piece["track"]].notes) > 0
        if hasattr(_core.io, "read_take_csv"):
            for t in piece["takes"]:
                take, meta = _core.io.read_take_csv(os.path.join(out_dir, t["motion"]))
                assert take.frames > 0 and abs(take.fps - FPS) < 1e-9, t["motion"]


def main(argv=None):
    parser = argparse.ArgumentParser(description="Make the SYNTHETIC example set.")
    parser.add_argument("--out", default=os.path.join(HERE, "synthetic"), help="output folder")
    args = parser.parse_args(argv)
    manifest = make(args.out)
    takes = sum(len(p["takes"]) for p in manifest["pieces"])
    print("wrote %d pieces, %d takes and 1 held-out piece to %s" % (len(manifest["pieces"]), takes, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
