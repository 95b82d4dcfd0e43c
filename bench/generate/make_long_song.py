"""Writes a MIDI file of at least --seconds by playing a piece again and again.

    python3 bench/generate/make_long_song.py IN.mid OUT.mid --seconds 180

Every track (the conductor's tempo and metre too) is repeated back to back
in ticks, each repetition padded to the longest track, so the benchmark
gets a three-minute piece with the source piece's texture and tempo map.
A benchmark helper only (mido), not part of the add-on or the core.
"""

import argparse
import math

import mido


def main():
    p = argparse.ArgumentParser()
    p.add_argument("source")
    p.add_argument("output")
    p.add_argument("--seconds", type=float, default=180.0)
    args = p.parse_args()
    src = mido.MidiFile(args.source)
    repeats = max(1, int(math.ceil(args.seconds / src.length)))
    bodies = [[m for m in track if m.type != "end_of_track"] for track in src.tracks]
    lengths = [sum(m.time for m in track) for track in src.tracks]
    period = max(lengths)
    out = mido.MidiFile(type=src.type, ticks_per_beat=src.ticks_per_beat)
    for body, length in zip(bodies, lengths):
        track = mido.MidiTrack()
        carry = 0
        for _ in range(repeats):
            for i, m in enumerate(body):
                track.append(m.copy(time=m.time + (carry if i == 0 else 0)))
            tail = length - sum(m.time for m in body)  # delta of the original end_of_track
            carry = tail + (period - length) if body else carry + period
        track.append(mido.MetaMessage("end_of_track", time=carry))
        out.tracks.append(track)
    out.save(args.output)
    print("%s: %d repetitions of %.1f s = %.1f s" % (args.output, repeats, src.length, out.length))


if __name__ == "__main__":
    main()
