"""Live capture sessions: a device, its recorder thread, calibration and takes.

The Blender panel (and the command line) drive a :class:`CaptureSession`
through small non-blocking steps, so a timer can call them without ever
freezing the UI::

    s = CaptureSession.open("fake")          # or "hydra", "isotrak2", "fastrak", "replay"
    s.start()                                # the recorder thread starts reading
    s.latest()                               # newest hand positions (2 x 3), for the live view
    s.capture_pose("shoulders"); s.capture_pose("rest"); s.calibrate()
    s.begin_take(duration_s=song_length, count_in_s=3.0)
    while s.tick() in ("count_in", "recording"): ...   # the music starts at s.music_start_time
    result = s.end_take(fps=60.0)            # {'take', 'offset_s', 'warnings', 'raw'}

Sync: every time is on the recorder's monotonic clock; the take's offset is
the music's start in take time (music_time = take_time - offset_s).
Nothing here imports Blender.
"""

import numpy as np

from . import _core
from ._core import MidiMotionError  # noqa: F401  (re-exported for callers)
from .errors import argument_error

capture = _core.capture

SOURCES = ("fake", "hydra", "isotrak2", "fastrak", "replay")


def body_to_blender(points, shoulder_height=1.45):
    """Body-frame points (N x 3: x left, y up, z forward, metres) to Blender
    world coordinates for a performer standing at the origin facing -Y with Z
    up: (x, -z, y + shoulder_height)."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    return np.column_stack((p[:, 0], -p[:, 2], p[:, 1] + shoulder_height))


class RecorderSession:
    """What a session forwards to its native recorder (``self.recorder``,
    a capture.Recorder or capture.MidiRecorder): whether its thread runs,
    its status and its clock (seconds, monotonic)."""

    @property
    def running(self):
        return self.recorder.running

    def status(self):
        return self.recorder.status()

    def now(self):
        return self.recorder.now()


class CaptureSession(RecorderSession):
    """One device with its recorder; see the module docstring for the steps."""

    def __init__(self, device):
        self.device_info = device.info
        self.recorder = capture.Recorder(device)
        self.poses = {}
        self.phase = "idle"
        self.take_start_time = None
        self.music_start_time = None
        self.duration_s = 0.0
        self._latest = np.zeros((2, 3))
        self._have = [False, False]
        self._since_trim = 0

    @classmethod
    def open(cls, source, path="", layout="hydra", rate_hz=240.0, baud=115200, sensors=2, speed=1.0,
             **fake_options):
        """Opens a source: 'fake' (options as capture.fake_device), 'replay'
        (path of a raw recording), or a real 'hydra' / 'isotrak2' / 'fastrak'
        (path: hidraw or tty; empty = first Hydra found)."""
        if source == "fake":
            dev = capture.fake_device(layout=layout, rate_hz=rate_hz, **fake_options)
        elif source == "replay":
            if not path:
                raise argument_error("choose a raw recording to replay", field="path")
            dev = capture.replay_device(path, speed=speed)
        elif source in ("hydra", "isotrak2", "fastrak"):
            dev = capture.open_device(source, path, baud=baud, sensors=sensors)
        else:
            raise argument_error("unknown capture source %r (expected one of %s)" % (source, ", ".join(SOURCES)),
                         field="source")
        return cls(dev)

    # ---- live ---------------------------------------------------------------

    def start(self):
        self.recorder.start()
        self.phase = "live"

    def stop(self):
        self.recorder.stop()
        if self.phase in ("count_in", "recording"):
            self.phase = "done"
        elif self.phase == "live":
            self.phase = "idle"

    def latest(self, body_frame=True):
        """Newest position of each hand (row 0 left, row 1 right), in the body
        frame once calibrated (else the tracker's frame); drains the live ring."""
        s = self.recorder.poll()
        if self.phase == "live":
            # Between takes only the last moments matter (calibration poses).
            self._since_trim += len(s["sensor"])
            if self._since_trim > 20000:
                self.recorder.forget_older_than(10.0)
                self._since_trim = 0
        sensors = s["sensor"]
        cal = self.recorder.calibration
        left_sensor = cal.left_sensor if cal.valid else 0
        for hand, sensor in ((0, left_sensor), (1, 1 - left_sensor)):
            idx = np.flatnonzero(sensors == sensor)
            if idx.size:
                self._latest[hand] = s["position"][idx[-1]]
                self._have[hand] = True
        out = self._latest.copy()
        if body_frame and cal.valid:
            out = capture.to_body(cal, out)
        return out

    # ---- calibration ------------------------------------------------------

    def capture_pose(self, which, seconds=0.5):
        """Stores the mean sensor positions of the last `seconds` as the
        'shoulders' or 'rest' pose."""
        if which not in ("shoulders", "rest"):
            raise argument_error("the calibration poses are 'shoulders' and 'rest', not %r" % which, field="pose")
        self.poses[which] = np.asarray(self.recorder.recent_mean(seconds))[:2]
        return self.poses[which]

    def calibrate(self, left_sensor=0):
        missing = [p for p in ("shoulders", "rest") if p not in self.poses]
        if missing:
            raise argument_error("capture the %s pose first" % " and ".join(missing), field="pose")
        cal = capture.calibrate(self.poses["shoulders"], self.poses["rest"], left_sensor)
        self.recorder.calibration = cal
        return cal

    @property
    def calibration(self):
        return self.recorder.calibration

    # ---- takes ------------------------------------------------------------

    def begin_take(self, duration_s, count_in_s=3.0):
        """Starts a take now: the history is cleared, the music is due after
        the count-in and the take ends `duration_s` after the music starts."""
        if not self.recorder.running:
            raise argument_error("the device is not running: start the live view first", field="device",
                         kind="device")
        if not duration_s > 0:
            raise argument_error("the take needs a song of positive length", field="duration_s")
        self.recorder.clear()
        self.take_start_time = self.now()
        self.music_start_time = self.take_start_time + max(0.0, float(count_in_s))
        self.duration_s = float(duration_s)
        self.phase = "count_in" if count_in_s > 0 else "recording"
        return self.music_start_time

    def tick(self):
        """Advances the take's phase from the clock: 'count_in' -> 'recording'
        -> 'done' (or 'disconnected' when the device vanished)."""
        if self.phase not in ("count_in", "recording"):
            return self.phase
        if not self.recorder.running:
            self.phase = "disconnected" if self.recorder.status()["state"] in ("disconnected", "failed") else "done"
            return self.phase
        now = self.now()
        if now >= self.music_start_time + self.duration_s:
            self.phase = "done"
        elif now >= self.music_start_time:
            self.phase = "recording"
        return self.phase

    def count_in_left(self):
        return max(0.0, (self.music_start_time or 0.0) - self.now())

    def end_take(self, fps=60.0):
        """The take so far (also after Esc or a disconnection): {'take',
        'offset_s', 'first_time_s', 'warnings', 'raw', 'status'}. The raw
        recording carries the calibration and the music start."""
        if self.take_start_time is None:
            raise argument_error("no take was started", field="take")
        end = (self.music_start_time or 0.0) + self.duration_s
        # One snapshot for both, so that the raw recording replays to this take.
        info = self.recorder.take_info(fps, self.music_start_time, self.take_start_time, end, with_raw=True)
        raw = info["raw"]
        meta = dict(raw.metadata)
        meta["music_start_s"] = repr(float(self.music_start_time))
        meta["take_start_s"] = repr(float(self.take_start_time))
        meta["take_end_s"] = repr(float(end))
        raw.metadata = meta
        info["raw"] = raw
        info["status"] = self.recorder.status()
        if self.phase in ("count_in", "recording"):
            self.phase = "done"
        self.take_start_time = None
        if self.recorder.running:
            self.phase = "live"
        return info


def replay_to_take(path, fps=60.0, music_start_time=None):
    """Decodes a raw recording file into a take: {'take', 'offset_s', 'warnings', ...}."""
    rec = _core.io.read_raw_recording(path)
    return _core.capture.take_from_raw(rec, fps, music_start_time)
