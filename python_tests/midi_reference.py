"""An independent reference for the MIDI tests: notes built from the messages
python3-mido parses, with the pairing rules of SPEC 1.1 (note-on velocity 0
is a note-off; same channel+pitch pairs first in, first out; notes still on
at the End of Track end there) and seconds computed here, exactly, from
mido's ticks and every track's tempo events (Fractions, no float drift).
mido's own timing is not used: it merges tracks and accumulates floats.
"""

import collections
import fractions

import mido


def read_division(path):
    """(smpte, ticks_per_quarter or (fps, ticks_per_frame)) from the header
    bytes themselves (mido keeps only a raw number for SMPTE divisions)."""
    with open(path, "rb") as f:
        data = f.read()
    start = data.find(b"MThd")
    raw = int.from_bytes(data[start + 12:start + 14], "big")
    if raw & 0x8000:
        fps = 256 - (raw >> 8)
        return True, (fractions.Fraction(30000, 1001) if fps == 29 else fractions.Fraction(fps), raw & 0xFF)
    return False, raw


class Timeline:
    """Exact tick -> seconds for one tempo list [(tick, us_per_quarter)]."""

    def __init__(self, smpte, division, tempos):
        self.smpte = smpte
        self.division = division
        self.points = [(0, 500000, fractions.Fraction(0))]
        for tick, us in tempos:
            last_tick, last_us, last_time = self.points[-1]
            if tick == last_tick:
                self.points[-1] = (tick, us, last_time)
                continue
            self.points.append((tick, us, last_time + fractions.Fraction((tick - last_tick) * last_us, 1)))

    def seconds(self, tick):
        if self.smpte:
            fps, tpf = self.division
            return float(fractions.Fraction(tick) / (fps * tpf))
        lo, hi = 0, len(self.points) - 1
        while lo < hi:  # last point at or before tick
            mid = (lo + hi + 1) // 2
            if self.points[mid][0] <= tick:
                lo = mid
            else:
                hi = mid - 1
        t0, us, base = self.points[lo]
        return float((base + (tick - t0) * us) / (self.division * 1000000))


def reference_song(path):
    """Per track: list of notes (onset_s, offset_s, pitch, velocity, channel),
    sorted by onset tick, pitch, channel (stable); plus the tempo list.
    Raises whatever mido raises for files it cannot read."""
    mf = mido.MidiFile(path)
    smpte, division = read_division(path)
    tracks = []  # per track: list of (tick, message) up to End of Track
    for track in mf.tracks:
        tick, events = 0, []
        for msg in track:
            tick += msg.time
            events.append((tick, msg))
            if msg.type == "end_of_track":
                break
        tracks.append(events)
    tempo_events = [(tick, i, k, msg.tempo) for i, events in enumerate(tracks)
                    for k, (tick, msg) in enumerate(events) if msg.type == "set_tempo" and msg.tempo > 0]
    tempo_events.sort(key=lambda e: (e[0], e[1], e[2]))
    if mf.type != 2:
        shared = Timeline(smpte, division, [(t, us) for t, _, _, us in tempo_events])
        timelines = [shared] * len(tracks)
    else:
        timelines = [Timeline(smpte, division, [(t, us) for t, i, _, us in tempo_events if i == n])
                     for n in range(len(tracks))]
    result = []
    for n, events in enumerate(tracks):
        sounding = collections.defaultdict(collections.deque)
        notes = []  # [on_tick, off_tick, pitch, velocity, channel]
        end_tick = events[-1][0] if events else 0
        for tick, msg in events:
            if msg.type == "note_on" and msg.velocity > 0:
                note = [tick, None, msg.note, msg.velocity, msg.channel]
                notes.append(note)
                sounding[(msg.channel, msg.note)].append(note)
            elif msg.type in ("note_off", "note_on"):
                queue = sounding[(msg.channel, msg.note)]
                if queue:
                    queue.popleft()[1] = tick
        for note in notes:
            if note[1] is None:
                note[1] = end_tick
        order = sorted(range(len(notes)), key=lambda i: (notes[i][0], notes[i][2], notes[i][4], i))
        timeline = timelines[n]
        result.append([(timeline.seconds(notes[i][0]), timeline.seconds(notes[i][1]), notes[i][2], notes[i][3],
                        notes[i][4]) for i in order])
    return result, [(t, us) for t, _, _, us in tempo_events]
