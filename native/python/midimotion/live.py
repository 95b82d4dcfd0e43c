"""Live Dance (issue 15): a model dances to MIDI while it is played.

A :class:`LiveSession` is a MIDI input with its recorder thread (a
:class:`~midimotion.midi_record.MidiRecordSession`: the ALSA sequencer, the
fake keyboard or the replay of a raw MIDI recording) whose notes drive the
native causal generator (``_core.generate.LiveDance``, generate/live.h) one
frame at a time. It is driven through small non-blocking steps, so a timer
can call them without ever freezing the UI::

    s = LiveSession.open("fake")              # or "alsa" (port=...), "replay" (path=...)
    s.start(model, params, rig=rig)           # timeline 0 is now: the input starts, the dance with it
    while s.phase == "recording":
        frame = s.tick()                      # the newest frame: {'frame', 'time_s', 'left', 'right', 'bones'}
    out = s.stop(bpm=120.0)                   # {'song', 'motion', 'late', 'warnings', 'raw', 'status', 'end_s'}

Timeline: seconds since start() on the recorder's clock (the recorder is
anchored at timeline 0 when the dance starts); it is also the music time of
the dance and of the song kept. Each tick() reads the timeline's now, then
takes the messages that arrived (clock times, put on the timeline), feeds
those due by now to the dance in arrival order and computes every frame up
to now; ``tick(timeline_s)`` steps to a given time instead (a caller with a
clock of its own, the tests). stop() gives the notes as a song (the
recorder's take, at the tempo the user picked) and the motion history
(``LiveDance.result()``).

[D] Messages due after the tick's now wait for the tick that reaches them
(a message can arrive between reading the clock and polling), so each is fed
before the frame at its time is computed: a session stepped frame by frame
computes what ``_core.generate.causal_run`` computes over the same notes.
[D] A message that still comes too late (its frame was computed already) is
moved just after that frame by the dance and counted (``late``, warned).
[D] The take ends after MAX_S (then phase 'done') or when the input vanishes
('disconnected'); a finite source that has ended is a silent keyboard and
the dance goes on.
Nothing here imports Blender.
"""

from . import _core
from .errors import argument_error
from .midi_record import SOURCES, MidiRecordSession  # noqa: F401  (SOURCES re-exported for callers)

# The longest live take, seconds (the song's and the Action's length).
MAX_S = 4 * 3600.0


class LiveSession(MidiRecordSession):
    """One MIDI input dancing a model; see the module docstring."""

    def __init__(self, device):
        super().__init__(device)
        self.dance = None
        self.late = 0
        self._pending = []  # (timeline s, status, data1, data2) arrived, not yet due

    def start(self, model, params=None, program=0, meter=None, rig=None, max_s=MAX_S):
        """Starts the input and the dance of `model` (``_core.learn.Model``)
        with `params` (``GenerateParams``; its fps is the dance's), the
        General MIDI `program` (0-based), an optional ``core.Meter`` for the
        metric cues and an optional ``_core.generate.RigAtRest`` (then every
        frame also has the rig's bone rotations). Timeline 0 is now."""
        if self.dance is not None:
            raise argument_error("the dance has started already", field="dance")
        if not max_s > 0:
            raise argument_error("the longest take must be positive, not %g s" % max_s, field="max_s")
        # The dance first: a model it cannot dance fails before the input starts.
        dance = _core.generate.LiveDance(model, params if params is not None else _core.GenerateParams(),
                                         program=int(program), meter=meter, rig=rig)
        # Anchored before the input starts (a fake on a simulated clock plays at once).
        self.recorder.anchor(0.0)
        super().start()
        self.dance = dance
        # The record session's take, from timeline 0 without a count-in.
        self.start_s, self.end_s, self.music_due = 0.0, float(max_s), self.now()
        self.phase = "recording"
        return self.phase

    def tick(self, timeline_s=None):
        """Feeds what arrived and computes the frames up to the timeline's now
        (or `timeline_s`); returns the newest frame (see :meth:`latest`).
        ``phase`` says whether the take goes on ('recording')."""
        dance = self._require_dance()
        now = self.timeline_now() if timeline_s is None else float(timeline_s)
        super().tick()
        self._take_arrived()
        due = 0
        while due < len(self._pending) and self._pending[due][0] <= now:
            due += 1
        if due:
            batch, self._pending = self._pending[:due], self._pending[due:]
            self.late += int(dance.feed(batch))
        dance.advance(now)
        return self.latest()

    def _take_arrived(self):
        got = self.recorder.poll()
        timeline = self.recorder.timeline_time
        self._pending += [(timeline(float(t)), int(s), int(a), int(b))
                          for t, s, a, b in zip(got["time_s"], got["status"], got["data1"], got["data2"])]

    def latest(self):
        """The newest computed frame ``{'frame', 'time_s', 'left', 'right'
        (body frame, metres), 'bones' ({role: rotation in the bone's mode},
        with a rig)}``, or None before the first."""
        dance = self._require_dance()
        return dance.current() if dance.frames > 0 else None

    def stop(self, bpm=120.0, ticks_per_quarter=960, numerator=4, denominator=4, name="Live Dance"):
        """Ends the take and the input: {'song' (io.Song of the notes played,
        music time 0 at timeline 0, at tempo `bpm`), 'motion' (the dance's
        history, ``LiveDance.result()``), 'late' (messages that came after
        their frame), 'warnings', 'raw', 'status', 'end_s'}. Without a
        started dance, only stops the input (returns None)."""
        if self.dance is None:
            MidiRecordSession.stop(self)
            return None
        lost = self.phase == "disconnected"
        out = self.end_take(bpm=bpm, ticks_per_quarter=ticks_per_quarter, numerator=numerator,
                            denominator=denominator, name=name)
        MidiRecordSession.stop(self)
        out["motion"] = self.dance.result()
        out["late"] = self.late
        if self.late:
            out["warnings"].append("%d MIDI messages arrived after the frame at their time was computed (the UI "
                                   "was busy); the dance heard them a frame late" % self.late)
        self.dance = None
        self.phase = "disconnected" if lost else "done"
        return out

    def _require_dance(self):
        if self.dance is None:
            raise argument_error("start the dance first", field="dance")
        return self.dance
