"""Recording MIDI against an animation (SPEC 6, thesis B.4).

A :class:`MidiRecordSession` holds a MIDI input (the ALSA sequencer, the fake
keyboard or the replay of a raw MIDI recording) and its recorder thread, and
is driven through small non-blocking steps, so a timer can call them without
ever freezing the UI::

    s = MidiRecordSession.open("fake")        # or "alsa" (port=...), "replay" (path=...)
    s.start()
    s.begin_take(start_s, end_s, count_in_s=2.0)   # timeline seconds of the take's start and end
    while s.tick() in ("count_in", "recording"):    # at 'recording' the caller starts playback
        ...
    result = s.end_take(bpm=120.0)            # {'song', 'warnings', 'raw', 'status', 'end_s'}

Timeline: the scene's playback time in seconds. When the count-in is over,
tick() ties the recorder's clock to the timeline (timeline ``start_s`` is
now), the moment the caller starts playback; every note's timeline time is
its arrival on the clock from there. The take's song has music time 0 at
``start_s``. Nothing here imports Blender.
"""

from . import _core
from ._core import MidiMotionError  # noqa: F401  (re-exported for callers)
from .capture import RecorderSession
from .errors import argument_error

SOURCES = ("fake", "alsa", "replay")


class MidiRecordSession(RecorderSession):
    """One MIDI input and its recorder; see the module docstring."""

    def __init__(self, device):
        self.recorder = _core.capture.MidiRecorder(device)
        self.device_info = self.recorder.device_info
        self.phase = "idle"  # idle, live, count_in, recording, done, disconnected
        self.start_s = self.end_s = None
        self.music_due = None

    @classmethod
    def open(cls, source, port="", path="", clock=None, script=None, jitter_s=0.0, seed=1,
             disconnect_at_s=-1.0, speed=1.0):
        """The input `source` ('alsa' on `port`, 'fake' playing `script`,
        'replay' of the raw recording at `path`); not started yet."""
        cap = _core.capture
        if source == "alsa":
            return cls(cap.open_midi(port))
        if source == "fake":
            return cls(cap.midi_fake_device(script=script, jitter_s=jitter_s, seed=seed,
                                            disconnect_at_s=disconnect_at_s, clock=clock))
        if source == "replay":
            if not path:
                raise argument_error("choose a raw MIDI recording to replay", field="path")
            return cls(cap.midi_replay_device(path, speed=speed, clock=clock))
        raise argument_error("unknown MIDI source %r (expected %s)" % (source, ", ".join(SOURCES)), field="source")

    def start(self):
        self.recorder.start()
        self.phase = "live"

    def stop(self):
        self.recorder.stop()

    def begin_take(self, start_s, end_s, count_in_s=2.0):
        """Starts a take: after `count_in_s` seconds tick() says 'recording'
        (start playback at timeline `start_s` then); it ends at `end_s`."""
        if not self.recorder.running:
            raise argument_error("the MIDI input is not running (%s)" % (self.status()["message"] or "not started"),
                         field="device", kind="device")
        if not end_s > start_s:
            raise argument_error("the take must end after it starts (%g s to %g s)" % (start_s, end_s), field="end_s")
        self.recorder.clear()
        self.start_s, self.end_s = float(start_s), float(end_s)
        self.music_due = self.now() + max(0.0, float(count_in_s))
        self.phase = "count_in"
        return self.tick()

    def count_in_left(self):
        return max(0.0, (self.music_due or 0.0) - self.now()) if self.phase == "count_in" else 0.0

    def timeline_now(self):
        """Where the take is on the timeline (seconds), or None before it starts."""
        if self.phase not in ("recording", "done", "disconnected") or self.music_due is None:
            return None
        return self.recorder.timeline_time(self.now())

    def tick(self):
        """Advances the phase from the clock: 'count_in' -> 'recording' ->
        'done' at the end (or 'disconnected' when the input vanished)."""
        if self.phase == "count_in" and self.now() >= self.music_due:
            self.recorder.anchor(self.start_s)
            self.phase = "recording"
        if self.phase not in ("count_in", "recording"):
            return self.phase
        # A finite source (fake, replay) that has ended is a silent keyboard:
        # the take runs on to its end. Only a vanished input ends it early.
        if not self.recorder.running and self.status()["state"] in ("disconnected", "failed"):
            if self.phase == "count_in":
                self.recorder.anchor(self.start_s)  # vanished during the count-in: an empty take
            self.phase = "disconnected"
        elif self.phase == "recording" and self.timeline_now() >= self.end_s:
            self.phase = "done"
        return self.phase

    def end_take(self, bpm=120.0, ticks_per_quarter=960, numerator=4, denominator=4, name="Recorded MIDI"):
        """The take so far (also after Esc or a disconnection) as a song at
        tempo `bpm`: {'song' (io.Song), 'warnings' (texts), 'raw'
        (io.RawRecording), 'status', 'end_s' (timeline end)}."""
        if self.start_s is None:
            raise argument_error("no take was started", field="take")
        if self.phase == "count_in":
            self.recorder.anchor(self.start_s)
        end = min(self.end_s, max(self.start_s, self.recorder.timeline_time(self.now())))
        song = self.recorder.take(begin_s=self.start_s, end_s=end, bpm=bpm, ticks_per_quarter=ticks_per_quarter,
                                  numerator=numerator, denominator=denominator, name=name)
        status = self.status()
        raw = self.recorder.raw_recording()
        meta = dict(raw.metadata)
        meta["take_start_timeline_s"] = repr(self.start_s)
        meta["take_end_timeline_s"] = repr(end)
        raw.metadata = meta
        warnings = [w["message"] for w in status["warnings"]] + [w["text"] for w in song.warnings]
        self.start_s = None
        self.phase = "live" if self.recorder.running else self.phase
        return {"song": song, "warnings": warnings, "raw": raw, "status": status, "end_s": end}
