"""Standard MIDI File bytes built inside a test, byte by byte, for the
package tests (python_tests/) and the Blender tests (blender_tests/ load
this file by its path, see blender_tests/conftest.py).

Independent of the core's MIDI writer on purpose: the tests that use it
check the core's reader against bytes the core did not make, and may build
files the writer never would (a track without notes, events in any order).

* ``vlq(n)``: a variable-length quantity (delta times), big-endian 7-bit groups.
* ``smf(fmt, division, *tracks)``: the header chunk and one MTrk chunk per
  track body (bytes as they go inside the chunk, End of Track included).
* ``track(events)``: a track body from ``[(tick, event bytes)]`` in the order
  given (ticks never decrease), delta-coded, with its End of Track.
* ``notes_smf(notes, bpm, division)``: type 1, a conductor track (tempo) and
  one track of ``notes`` [(start_beat, length_beats, pitch, velocity)].
* ``legato_smf(pitches, velocities)``: type 0 at 120 bpm, 480 ticks a beat,
  a piano (program 0) playing legato eighths.
"""

import struct

END_OF_TRACK = b"\xff\x2f\x00"


def vlq(n):
    """``n`` >= 0 as a MIDI variable-length quantity."""
    out = [n & 0x7F]
    n >>= 7
    while n:
        out.append(0x80 | (n & 0x7F))
        n >>= 7
    return bytes(reversed(out))


def smf(fmt, division, *tracks):
    """A whole file: MThd (format ``fmt``, one track per body, ``division``
    ticks per quarter note) and an MTrk chunk per track body."""
    body = b"".join(b"MTrk" + struct.pack(">I", len(t)) + t for t in tracks)
    return b"MThd" + struct.pack(">IHHH", 6, fmt, len(tracks), division) + body


def track(events):
    """A track body: each (tick, event bytes) delta-coded from the one
    before (the first from tick 0), then End of Track at the last tick."""
    body, now = b"", 0
    for tick, data in events:
        body += vlq(tick - now) + data
        now = tick
    return body + vlq(0) + END_OF_TRACK


def tempo_event(bpm):
    """The Set Tempo meta event for ``bpm`` quarter notes a minute."""
    return b"\xff\x51\x03" + int(round(60e6 / bpm)).to_bytes(3, "big")


def notes_smf(notes, bpm=120, division=480):
    """Type 1: a conductor track with the tempo and one track of ``notes``
    [(start_beat, length_beats, pitch, velocity)]; at the same tick note-offs
    come before note-ons."""
    events = []
    for start, length, pitch, velocity in notes:
        events.append((int(start * division), 1, bytes([0x90, pitch, velocity])))
        events.append((int((start + length) * division), 0, bytes([0x80, pitch, 0])))
    events.sort(key=lambda e: (e[0], e[1]))
    return smf(1, division, track([(0, tempo_event(bpm))]), track([(tick, data) for tick, _order, data in events]))


def legato_smf(pitches, velocities):
    """Type 0 at 120 bpm (480 ticks a beat), program 0: a note a 240-tick
    eighth, each held until the next starts (note-off velocity 64)."""
    events = [(0, tempo_event(120)), (0, b"\xc0\x00")]
    for k, (p, v) in enumerate(zip(pitches, velocities)):
        events += [(240 * k, bytes((0x90, int(p), int(v)))), (240 * (k + 1), bytes((0x80, int(p), 0x40)))]
    return smf(0, 480, track(events))
