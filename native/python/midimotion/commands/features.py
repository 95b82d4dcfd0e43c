"""``midimotion features SONG.mid --track N -o FEATURES.csv``: the music inputs.

Writes, for every frame (frame i at i / fps seconds), the 41 spatial and 22
temporal inputs of SPEC 3 as CSV with the header ``time`` + the names in
``_core.music.SPATIAL_NAMES`` + ``_core.music.TEMPORAL_NAMES`` (with
``--note-cues 1`` each followed by the 13 ``CUE_NAMES``, with
``--metric-cues 1`` then by the 4 ``METRIC_CUE_NAMES``; with ``--pedal-cues
1`` the temporal ones end with the 2 ``PEDAL_CUE_NAMES``), and prints a
short summary (frames, extrema, phrases, sustain). Every ``MusicParams``
field is an option (``--window-s 4``...), generated from
``MusicParams.fields()`` so a new parameter needs no edit here.
"""

import io
import sys


def _option(field):
    return "--" + field.replace("_", "-")


def register(subparsers):
    from .. import _core

    parser = subparsers.add_parser(
        "features", help="write the music features (SPEC 3) of a MIDI track as CSV",
        description="Compute the 41 spatial and 22 temporal network inputs of one MIDI track, per frame.")
    parser.add_argument("midi", metavar="SONG.mid")
    parser.add_argument("--track", type=int, required=True,
                        help="track index as 'midimotion midi' lists it (every MTrk chunk in file order)")
    parser.add_argument("--fps", type=float, default=60.0, help="frame rate (default 60)")
    parser.add_argument("--frames", type=int, default=-1,
                        help="number of frames (default: cover the track's notes)")
    parser.add_argument("--program", type=int, default=None,
                        help="General MIDI program for the sustain rule (default: the track's first)")
    parser.add_argument("-o", "--output", required=True, metavar="FEATURES.csv", help="'-' for stdout")
    defaults = _core.MusicParams()
    group = parser.add_argument_group("music analysis parameters (SPEC 3)")
    for field in _core.MusicParams.fields():
        value = getattr(defaults, field)
        kind = int if isinstance(value, int) and not isinstance(value, bool) else float
        group.add_argument(_option(field), dest="param_" + field, type=kind, default=None,
                           metavar=kind.__name__.upper(), help="default %r" % (value,))
    parser.set_defaults(func=run)


def run(args):
    import numpy as np

    from .. import _core
    from ..generation import song_track

    song = _core.io.read_midi(args.midi)
    if args.track < 0:
        raise ValueError("--track %d: a track index is 0 or more" % args.track)
    _, track = song_track(song, args.track, args.midi, need_notes=False)
    params = _core.MusicParams(**{f: getattr(args, "param_" + f) for f in _core.MusicParams.fields()
                                  if getattr(args, "param_" + f) is not None})
    program = int(track.program) if args.program is None else args.program
    f = _core.music.extract_features(track.notes, program, params, args.fps, args.frames)
    table = np.column_stack([f.times, f.spatial, f.temporal])
    cues = tuple(_core.music.CUE_NAMES) if params.note_cues else ()
    cues += tuple(_core.music.METRIC_CUE_NAMES) if params.metric_cues else ()
    pedal = tuple(_core.music.PEDAL_CUE_NAMES) if params.pedal_cues else ()  # temporal only
    header = ",".join(("time",) + tuple(_core.music.SPATIAL_NAMES) + cues + tuple(_core.music.TEMPORAL_NAMES) +
                      tuple("temporal_" + c for c in cues + pedal))
    if args.output == "-":
        np.savetxt(sys.stdout, table, delimiter=",", fmt="%.9g", header=header, comments="")
    else:
        text = io.StringIO()
        np.savetxt(text, table, delimiter=",", fmt="%.9g", header=header, comments="")
        _core.write_file(args.output, text.getvalue().encode("utf-8"))
        print("%s track %d (program %d, %d notes): %d frames at %g fps -> %s"
              % (args.midi, args.track, program, len(track.notes), f.frames, args.fps, args.output))
        print("  %d pitch maxima, %d loudness maxima, %d phrases, notes %s"
              % (len(f.pitch_maxima_s), len(f.loudness_maxima_s), len(f.phrases),
                 "sustained (non-decaying)" if f.sustained else "decaying"))
        for w in f.warnings:
            print("  warning: %s" % w["text"])
    return 0
