"""``midimotion midi SONG.mid``: what a MIDI file holds.

Lists every track (index as used everywhere else, name, program and
instrument, channels, note count, pitch range, time span) and the tempo map;
``--notes`` adds every note; ``--json`` prints the same machine-readably:
``{"tracks": [{"index", "name", "program", "channels", "notes": [{"onset_s",
"offset_s", "pitch", "velocity", "channel"}, ...]}, ...], "tempo_map": [...],
"warnings": [...]}`` (notes are listed in JSON unless ``--no-notes``).
"""

import json
import sys

from .. import midi as _midi
from .._core import io as _io

NOTE_NAMES = ("C", "C#", "D", "D#", "E", "F", "F#", "G", "G#", "A", "A#", "B")


def note_name(pitch):
    """Scientific pitch name, middle C (60) = C4."""
    return "%s%d" % (NOTE_NAMES[pitch % 12], pitch // 12 - 1)


def register(subparsers):
    p = subparsers.add_parser("midi", help="list the tracks, notes and tempo map of a MIDI file",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("path", metavar="SONG.mid", help="a Standard MIDI File (.mid, .midi, .kar, .rmi)")
    p.add_argument("--notes", action="store_true", help="list every note")
    p.add_argument("--json", action="store_true", help="print JSON (with every note)")
    p.add_argument("--no-notes", action="store_true", help="with --json: leave the notes out")
    p.add_argument("--strict", action="store_true",
                   help="refuse files with recoverable damage instead of reading them with warnings")
    p.add_argument("--track", type=int, action="append", metavar="INDEX",
                   help="only this track (repeatable)")
    p.set_defaults(func=run)


def _selected(args, n):
    if not args.track:
        return list(range(n))
    bad = [i for i in args.track if not 0 <= i < n]
    if bad:
        raise SystemExit("midimotion: error: no track %s (the file has %d tracks: 0..%d)" % (bad[0], n, n - 1))
    return args.track


def run(args, out=None):
    out = out or sys.stdout
    song = _io.read_midi(args.path, strict=args.strict)
    keep = _selected(args, len(song.tracks))
    if args.json:
        data = song.summary(notes=not args.no_notes)
        data["tracks"] = [data["tracks"][i] for i in keep]
        for t, i in zip(data["tracks"], keep):
            t["instrument"] = _midi.track_instrument(song.tracks[i]) if t["note_count"] else None
        json.dump(data, out, indent=1, ensure_ascii=False)
        out.write("\n")
        return 0
    w = out.write
    div = song.division
    if div["smpte"]:
        timing = "SMPTE %g fps x %d ticks" % (div["frames_per_second"], div["ticks_per_frame"])
    else:
        timing = "%d ticks per quarter" % div["ticks_per_quarter"]
    w("%s: format %d%s, %d tracks, %s, %d notes, %.3f s\n" % (
        args.path, song.format, " (RIFF RMID)" if song.rmid else "", len(song.tracks), timing,
        song.note_count, song.duration_s))
    w("%5s  %-24s %-28s %-9s %6s  %-9s %s\n" % ("track", "name", "program", "channels", "notes", "range",
                                              "time (s)"))
    for i in keep:
        t = song.tracks[i]
        n = t.notes
        channels = ",".join(str(c + 1) for c in t.channels) or "-"
        if len(n):
            rng = "%s-%s" % (note_name(int(n.pitch.min())), note_name(int(n.pitch.max())))
            span = "%.3f-%.3f" % (float(n.onset_s[0]), float(n.offset_s.max()))
            prog = "%3d %s" % (t.program, _midi.track_instrument(t))
        else:
            rng, span, prog = "-", "-", "-"
        w("%5d  %-24s %-28s %-9s %6d  %-9s %s\n" % (i, (t.name or "")[:24], prog[:28], channels, len(n), rng,
                                                   span))
    tempo = song.tempo_map
    w("tempo map: %d change%s%s\n" % (len(tempo), "" if len(tempo) == 1 else "s",
                                      "" if tempo else " (120 bpm throughout)"))
    for e in tempo[:20] if not args.notes else tempo:
        w("  tick %8d  %10.4f s  %8.3f bpm  (track %d)\n" % (e["tick"], e["time_s"], e["bpm"], e["track"]))
    if len(tempo) > 20 and not args.notes:
        w("  ... %d more (--notes lists all)\n" % (len(tempo) - 20))
    for s in song.time_signatures[:10]:
        w("time signature %d/%d at %.3f s\n" % (s["numerator"], s["denominator"], s["time_s"]))
    for wn in song.warnings:
        w("warning: %s\n" % wn["text"])
    if args.notes:
        for i in keep:
            t = song.tracks[i]
            n = t.notes
            if not len(n):
                continue
            w("track %d notes: onset_s offset_s pitch velocity channel\n" % i)
            on, off, p, v, c = n.onset_s, n.offset_s, n.pitch, n.velocity, n.channel
            lines = ["%.6f %.6f %d %s %d %d\n" % (on[j], off[j], p[j], note_name(int(p[j])), v[j], c[j] + 1)
                     for j in range(len(n))]
            w("".join(lines))
    return 0
