"""Sub-commands of the ``midimotion`` command line, one module each (see cli.py)."""


def pick_track(song, index, path, need_notes=True):
    """(index, track) of the MIDI track a command works on: ``index`` as
    ``midimotion midi`` lists it, or -1 for the first with notes. Raises
    ValueError naming ``path`` and the track when it does not exist, has no
    notes (with ``need_notes``) or its notes end past the duration limit
    (core/limits.h: the frame grid covers every note)."""
    from .. import _core

    tracks = song.tracks
    if index < 0:
        index = next((i for i, t in enumerate(tracks) if len(t.notes)), -1)
        if index < 0:
            raise ValueError("%s has no track with notes" % path)
    if index >= len(tracks):
        raise ValueError("%s has %d track(s) (0..%d); --track %d does not exist"
                         % (path, len(tracks), len(tracks) - 1, index))
    track = tracks[index]
    if need_notes and not len(track.notes):
        raise ValueError("%s: track %d has no notes" % (path, index))
    end_s = float(track.notes.offset_s.max()) if len(track.notes) else 0.0
    if end_s > _core.MAX_DURATION_S:
        raise ValueError("%s: track %d: its notes end at %.1f s, above the limit of %g s (%g hours)"
                         % (path, index, end_s, _core.MAX_DURATION_S, _core.MAX_DURATION_S / 3600.0))
    return index, track
