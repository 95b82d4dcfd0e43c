"""Example sets: pieces of music, each paired with the takes danced to it.

An example set is what the learner trains on (SPEC 1.2, 4). It holds

* ``ExampleSet``: the frame rate of the training examples (``fps``) and a list
  of pieces;
* ``Piece``: a name, a MIDI file (a path, or the file's bytes when the set
  lives in memory, e.g. in Blender), the index of the track danced to (the
  index that ``midimotion midi`` lists: every MTrk chunk in file order,
  conductor track included) and its takes;
* ``TakeRef``: one take of that piece, either a motion file (CSV take, BVH,
  or Acclaim AMC with its ASF ``skeleton``) or an in-memory ``core.Take``,
  with its sync offset and trims and which hands count.

Sync convention: ``music_time = take_time - offset_s``; ``offset_s`` is the
time in the take (seconds, on the take's own clock, which starts at the
take's ``start_s``) at which the music starts. Trims: the first
``trim_start_s`` and the last ``trim_end_s`` seconds of the take are excluded
from training (SPEC 4 defaults: 3 s and 2 s).

The JSON manifest, version 1::

    {"format": "midimotion-examples", "version": 1, "fps": 60,
     "pieces": [{"name": "Waltz", "midi": "songs/a.mid", "track": 1,
                 "takes": [{"motion": "takes/a1.csv", "offset_s": 0.0,
                            "trim_start_s": 3.0, "trim_end_s": 2.0,
                            "hands": "both"},
                           {"motion": "takes/a2.amc", "skeleton": "takes/a.asf",
                            "joints": {"left_hand": "lwrist", ...}}]}]}

File paths in the manifest are relative to the manifest's folder (absolute
paths are accepted when reading). Keys this version does not know are KEPT:
they are read into the ``extra`` dict of the set, piece or take they belong
to and written back unchanged by ``save``, so a manifest written by a newer
tool survives a round trip through this one. Wrong types, a wrong ``format``
or ``version``, and missing files are refused with a ``MidiMotionError``
naming the piece and take concerned.
"""

import json
import math
import os

import numpy as np

from . import _core
from ._core import MidiMotionError
from .errors import make_error  # also examples.make_error, as callers had it
from .roles import JOINT_MAP_ROLES

FORMAT = "midimotion-examples"
VERSION = 1
HANDS = ("both", "left", "right")
DEFAULT_TRIM_START_S = 3.0  # SPEC 4 / LearnParams.trim_start_s
DEFAULT_TRIM_END_S = 2.0    # SPEC 4 / LearnParams.trim_end_s
MOTION_EXTENSIONS = (".csv", ".bvh", ".amc")

_SET_KEYS = ("format", "version", "fps", "pieces")
_PIECE_KEYS = ("name", "midi", "track", "takes")
_TAKE_KEYS = ("name", "motion", "offset_s", "trim_start_s", "trim_end_s", "hands", "skeleton", "joints")


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _posix_rel(path, base_dir):
    """``path`` relative to ``base_dir`` with '/' separators (absolute if that fails)."""
    path = os.path.abspath(path)
    try:
        rel = os.path.relpath(path, base_dir)
    except ValueError:  # another drive
        return path.replace(os.sep, "/")
    return rel.replace(os.sep, "/")


def _resolve(path, base_dir):
    if os.path.isabs(path) or not base_dir:
        return os.path.normpath(path)
    return os.path.normpath(os.path.join(base_dir, path.replace("/", os.sep)))


def _safe_file_name(text, fallback):
    keep = "".join(c if (c.isalnum() or c in "-_.") else "_" for c in (text or ""))
    keep = keep.strip("._")
    return keep or fallback


def resample_take(take, fps):
    """A copy of ``take`` at ``fps`` frames per second by linear interpolation
    of each coordinate (same start time; the last output frame is at or
    before the last input frame). Returns ``take`` itself when the rate
    already matches."""
    if not _is_number(fps) or fps <= 0:
        raise make_error("fps must be a positive number, got %r" % (fps,), kind="invalid_argument",
                         field="fps")
    _core.check_frame_rate(float(fps))
    if abs(take.fps - fps) <= 1e-9 * fps:
        return take
    n = int(take.frames)
    left = np.asarray(take.left, dtype=np.float64)
    right = np.asarray(take.right, dtype=np.float64)
    if n < 2:
        out_n, t_out, t_in = n, np.zeros(n), np.zeros(n)
    else:
        span = (n - 1) / take.fps
        _core.check_duration(span, "take")  # before the output is allocated
        out_n = int(math.floor(span * fps + 1e-9)) + 1
        if out_n > _core.MAX_FRAMES:
            raise make_error("%d frames at %g fps is above the limit of %d frames" % (out_n, fps, _core.MAX_FRAMES),
                             kind="invalid_argument", field="fps")
        t_in = np.arange(n, dtype=np.float64) / take.fps
        t_out = np.arange(out_n, dtype=np.float64) / fps
    new_left = np.empty((out_n, 3))
    new_right = np.empty((out_n, 3))
    for axis in range(3):
        if n >= 2:
            new_left[:, axis] = np.interp(t_out, t_in, left[:, axis])
            new_right[:, axis] = np.interp(t_out, t_in, right[:, axis])
        else:
            new_left[:, axis] = left[:, axis]
            new_right[:, axis] = right[:, axis]
    return _core.Take(fps=float(fps), left=new_left, right=new_right,
                      left_arm_length=take.left_arm_length, right_arm_length=take.right_arm_length,
                      source=take.source, start_s=take.start_s)


def music_overlap_s(take_start_s, take_duration_s, offset_s, music_duration_s,
                    trim_start_s=0.0, trim_end_s=0.0):
    """Seconds during which the (trimmed) take and its music both run.

    The take spans ``[take_start_s, take_start_s + take_duration_s]`` on its
    own clock; the music spans ``[offset_s, offset_s + music_duration_s]`` on
    that clock (sync convention of this module). 0 when they do not meet."""
    lo = max(take_start_s + trim_start_s, offset_s)
    hi = min(take_start_s + take_duration_s - trim_end_s, offset_s + music_duration_s)
    return max(0.0, hi - lo)


class TakeRef:
    """One take of a piece (see the module docstring for the sync and trim
    conventions).

    Exactly one of ``motion`` (path of a .csv, .bvh or .amc file) and
    ``take`` (an in-memory ``core.Take``) is set. ``skeleton`` is the ASF path
    an AMC needs; ``joints`` optionally names the joints (roles of
    ``roles.ROLES``) for skeletal files, otherwise they are auto-detected.
    ``extra`` keeps the manifest keys this version does not know."""

    def __init__(self, motion=None, take=None, offset_s=0.0, trim_start_s=DEFAULT_TRIM_START_S,
                 trim_end_s=DEFAULT_TRIM_END_S, hands="both", skeleton=None, joints=None,
                 name="", extra=None):
        self.motion = motion
        self.take = take
        self.offset_s = float(offset_s)
        self.trim_start_s = float(trim_start_s)
        self.trim_end_s = float(trim_end_s)
        self.hands = hands
        self.skeleton = skeleton
        self.joints = dict(joints) if joints else None
        self.name = name or ""
        self.extra = dict(extra or {})

    def label(self, index=None):
        """How errors and listings name this take: 'take 2 ('takes/a1.csv')'."""
        what = self.name or (os.path.basename(self.motion) if self.motion else
                             (self.take.source if self.take is not None and self.take.source else "in memory"))
        return ("take %d (%s)" % (index + 1, what)) if index is not None else "take (%s)" % what

    @property
    def hands_code(self):
        """0 both, 1 left, 2 right (the motion analysis' convention)."""
        return HANDS.index(self.hands)

    def load(self, fps=60.0):
        """The take as a ``core.Take`` at ``fps`` frames per second (``None``:
        at its own rate; a skeletal clip's is its frame rate)."""
        if self.take is not None:
            return self.take if fps is None else resample_take(self.take, fps)
        if not self.motion:
            raise make_error("the take has neither a motion file nor an in-memory take", field="motion")
        io = _core.io
        ext = os.path.splitext(self.motion)[1].lower()
        if ext == ".csv":
            take, _meta = io.read_take_csv(self.motion)
            return take if fps is None else resample_take(take, fps)
        if ext == ".bvh":
            clip = io.read_bvh(self.motion)
        elif ext == ".amc":
            if not self.skeleton:
                raise make_error("an AMC take needs its ASF 'skeleton'", path=self.motion, field="skeleton")
            clip = io.read_amc(self.motion, io.read_asf(self.skeleton))
        else:
            raise make_error("unknown motion file type '%s' (expected one of %s)"
                             % (ext, ", ".join(MOTION_EXTENSIONS)), kind="unsupported", path=self.motion,
                             field="motion")
        if fps is None:
            fps = clip.fps() if callable(getattr(clip, "fps", None)) else getattr(clip, "fps", 60.0)
        return io.extract_take(clip, joints=self.joints, fps=float(fps))

    def to_dict(self, base_dir):
        d = {}
        if self.name:
            d["name"] = self.name
        d["motion"] = _posix_rel(self.motion, base_dir)
        d["offset_s"] = self.offset_s
        d["trim_start_s"] = self.trim_start_s
        d["trim_end_s"] = self.trim_end_s
        d["hands"] = self.hands
        if self.skeleton:
            d["skeleton"] = _posix_rel(self.skeleton, base_dir)
        if self.joints:
            d["joints"] = dict(self.joints)
        for key, value in self.extra.items():
            d.setdefault(key, value)
        return d

    def __repr__(self):
        return "<TakeRef %s offset %.3f s trims %.3f/%.3f s hands %s>" % (
            self.motion if self.motion else "in memory", self.offset_s, self.trim_start_s,
            self.trim_end_s, self.hands)


class Piece:
    """One MIDI track and the takes danced to it. ``midi`` is a file path or
    the bytes of a Standard MIDI File; ``extra`` keeps unknown manifest keys."""

    def __init__(self, name, midi, track=0, takes=None, extra=None, midi_name=""):
        self.name = name
        self.midi = midi
        self.track = int(track)
        self.takes = list(takes or [])
        self.extra = dict(extra or {})
        # File name (without folder) to write in-memory MIDI to; the piece's name when empty.
        self.midi_name = midi_name
        self._song = None

    def load_song(self):
        """The parsed song (``_core.io.Song``), read once and kept."""
        if self._song is None:
            if isinstance(self.midi, (bytes, bytearray, memoryview)):
                self._song = _core.io.parse_midi(bytes(self.midi), name=self.name or "<memory>")
            else:
                self._song = _core.io.read_midi(self.midi)
        return self._song

    def load_notes(self):
        """``(core.NoteArrays, program, duration_s)`` of the piece's track;
        ``duration_s`` is the whole song's duration in seconds."""
        song = self.load_song()
        tracks = song.tracks
        if not 0 <= self.track < len(tracks):
            raise make_error("piece '%s': track %d does not exist (the file has %d tracks, 0..%d)"
                             % (self.name, self.track, len(tracks), len(tracks) - 1),
                             kind="invalid_argument", path=self._midi_path(), field="track")
        t = tracks[self.track]
        return t.notes, int(t.program), float(song.duration_s)

    def _midi_path(self):
        return "" if isinstance(self.midi, (bytes, bytearray, memoryview)) else (self.midi or "")

    def __repr__(self):
        return "<Piece '%s' track %d, %d takes>" % (self.name, self.track, len(self.takes))


class ExampleSet:
    """Pieces with their takes, and the frame rate the learner samples them at."""

    def __init__(self, fps=60.0, pieces=None, extra=None):
        self.fps = float(fps)
        self.pieces = list(pieces or [])
        self.extra = dict(extra or {})
        self.path = None  # the manifest it was loaded from or last saved to

    # ---- reading -------------------------------------------------------
    @classmethod
    def load(cls, path, check_files=True):
        """Reads a version 1 manifest. Paths become absolute (resolved against
        the manifest's folder). With ``check_files`` every referenced file must
        exist; the error names the piece and take."""
        path = os.fspath(path)
        try:
            with open(path, "rb") as f:
                raw = f.read()
        except OSError as exc:
            raise make_error("cannot read the example set: %s" % (exc.strerror or exc), kind="io", path=path)
        try:
            data = json.loads(raw.decode("utf-8"))
        except UnicodeDecodeError as exc:
            raise make_error("not UTF-8 text: %s" % exc, kind="not_format", path=path)
        except json.JSONDecodeError as exc:
            raise make_error("not valid JSON: %s (column %d)" % (exc.msg, exc.colno), kind="not_format",
                             path=path, line=exc.lineno)
        result = cls.from_dict(data, base_dir=os.path.dirname(os.path.abspath(path)), source=path)
        result.path = os.path.abspath(path)
        if check_files:
            result.check_files(source=path)
        return result

    @classmethod
    def from_dict(cls, data, base_dir="", source=""):
        """Builds a set from a parsed manifest, refusing wrong types with an
        error that names the field, piece and take."""

        def fail(message, field):
            return make_error(message, path=source, field=field)

        if not isinstance(data, dict):
            raise make_error("the manifest must be a JSON object, got %s" % type(data).__name__,
                             kind="not_format", path=source)
        if data.get("format") != FORMAT:
            raise make_error("not a MIDI Motion example set: 'format' is %r, expected %r"
                             % (data.get("format"), FORMAT), kind="not_format", path=source, field="format")
        version = data.get("version")
        if not isinstance(version, int) or isinstance(version, bool):
            raise fail("'version' must be an integer, got %r" % (version,), "version")
        if version != VERSION:
            raise make_error("version %d is not supported (this reader knows version %d)" % (version, VERSION),
                             kind="unsupported", path=source, field="version")
        fps = data.get("fps", 60.0)
        if not _is_number(fps) or not 0 < fps <= _core.MAX_FRAME_RATE:
            raise fail("'fps' must be a positive number up to %g (the frame-rate limit), got %r"
                       % (_core.MAX_FRAME_RATE, fps), "fps")
        pieces_data = data.get("pieces")
        if not isinstance(pieces_data, list):
            raise fail("'pieces' must be a list, got %s" % type(pieces_data).__name__, "pieces")
        pieces = [cls._piece_from_dict(p, i, base_dir, source) for i, p in enumerate(pieces_data)]
        extra = {k: v for k, v in data.items() if k not in _SET_KEYS}
        return cls(fps=float(fps), pieces=pieces, extra=extra)

    @staticmethod
    def _piece_from_dict(p, i, base_dir, source):
        where = "pieces[%d]" % i
        if not isinstance(p, dict):
            raise make_error("piece %d must be an object, got %s" % (i + 1, type(p).__name__),
                             path=source, field=where)
        name = p.get("name")
        if not isinstance(name, str) or not name:
            raise make_error("piece %d: 'name' must be a non-empty string, got %r" % (i + 1, name),
                             path=source, field=where + ".name")
        label = "piece %d '%s'" % (i + 1, name)

        def fail(message, field):
            return make_error(label + ": " + message, path=source, field=where + "." + field)

        midi = p.get("midi")
        if not isinstance(midi, str) or not midi:
            raise fail("'midi' must be the path of a MIDI file, got %r" % (midi,), "midi")
        track = p.get("track")
        if not isinstance(track, int) or isinstance(track, bool) or track < 0:
            raise fail("'track' must be a track index >= 0 (as 'midimotion midi' lists them), got %r"
                       % (track,), "track")
        takes_data = p.get("takes", [])
        if not isinstance(takes_data, list):
            raise fail("'takes' must be a list, got %s" % type(takes_data).__name__, "takes")
        takes = []
        for k, t in enumerate(takes_data):
            takes.append(ExampleSet._take_from_dict(t, k, label, where + ".takes[%d]" % k, base_dir, source))
        extra = {key: v for key, v in p.items() if key not in _PIECE_KEYS}
        return Piece(name=name, midi=_resolve(midi, base_dir), track=track, takes=takes, extra=extra)

    @staticmethod
    def _take_from_dict(t, k, piece_label, where, base_dir, source):
        if not isinstance(t, dict):
            raise make_error("%s, take %d must be an object, got %s" % (piece_label, k + 1, type(t).__name__),
                             path=source, field=where)
        motion = t.get("motion")
        label = "%s, take %d" % (piece_label, k + 1)
        if isinstance(motion, str) and motion:
            label += " ('%s')" % motion

        def fail(message, field):
            return make_error(label + ": " + message, path=source, field=where + "." + field)

        if not isinstance(motion, str) or not motion:
            raise fail("'motion' must be the path of a motion file, got %r" % (motion,), "motion")
        ext = os.path.splitext(motion)[1].lower()
        if ext not in MOTION_EXTENSIONS:
            raise fail("'motion' must be a %s file, got '%s'" % ("/".join(MOTION_EXTENSIONS), motion), "motion")
        name = t.get("name", "")
        if not isinstance(name, str):
            raise fail("'name' must be a string, got %r" % (name,), "name")
        values = {}
        for key, default in (("offset_s", 0.0), ("trim_start_s", DEFAULT_TRIM_START_S),
                             ("trim_end_s", DEFAULT_TRIM_END_S)):
            v = t.get(key, default)
            if not _is_number(v):
                raise fail("'%s' must be a number of seconds, got %r" % (key, v), key)
            if key != "offset_s" and v < 0:
                raise fail("'%s' must be >= 0, got %r" % (key, v), key)
            values[key] = float(v)
        hands = t.get("hands", "both")
        if hands not in HANDS:
            raise fail("'hands' must be one of %s, got %r" % (", ".join(HANDS), hands), "hands")
        skeleton = t.get("skeleton")
        if skeleton is not None and (not isinstance(skeleton, str) or not skeleton):
            raise fail("'skeleton' must be the path of an ASF file, got %r" % (skeleton,), "skeleton")
        if ext == ".amc" and not skeleton:
            raise fail("an AMC take needs 'skeleton', the path of its ASF file", "skeleton")
        joints = t.get("joints")
        if joints is not None:
            if not isinstance(joints, dict):
                raise fail("'joints' must be an object mapping roles to joint names, got %s"
                           % type(joints).__name__, "joints")
            for role, joint in joints.items():
                if role not in JOINT_MAP_ROLES:
                    raise fail("'joints' has unknown role %r (known: %s)" % (role, ", ".join(JOINT_MAP_ROLES)),
                               "joints")
                if not isinstance(joint, str) or not joint:
                    raise fail("'joints.%s' must be a joint name, got %r" % (role, joint), "joints")
        extra = {key: v for key, v in t.items() if key not in _TAKE_KEYS}
        return TakeRef(motion=_resolve(motion, base_dir), offset_s=values["offset_s"],
                       trim_start_s=values["trim_start_s"], trim_end_s=values["trim_end_s"], hands=hands,
                       skeleton=_resolve(skeleton, base_dir) if skeleton else None, joints=joints,
                       name=name, extra=extra)

    def check_files(self, source=""):
        """Raises naming the piece and take when a referenced file is missing."""
        for i, piece in enumerate(self.pieces):
            label = "piece %d '%s'" % (i + 1, piece.name)
            if isinstance(piece.midi, str) and not os.path.isfile(piece.midi):
                raise make_error("%s: the MIDI file '%s' does not exist" % (label, piece.midi), kind="io",
                                 path=source or piece.midi, field="pieces[%d].midi" % i)
            for k, take in enumerate(piece.takes):
                for key in ("motion", "skeleton"):
                    p = getattr(take, key) if take.take is None or key == "skeleton" else None
                    if p and not os.path.isfile(p):
                        raise make_error("%s, %s: the %s file '%s' does not exist"
                                         % (label, take.label(k), key, p), kind="io", path=source or p,
                                         field="pieces[%d].takes[%d].%s" % (i, k, key))

    # ---- writing -------------------------------------------------------
    def to_dict(self, base_dir):
        """The manifest as a dict, file paths relative to ``base_dir``. Every
        piece's ``midi`` and every take's ``motion`` must be paths here (see
        ``save``, which writes in-memory data to files first)."""
        pieces = []
        for piece in self.pieces:
            d = {"name": piece.name, "midi": _posix_rel(piece.midi, base_dir), "track": piece.track,
                 "takes": [t.to_dict(base_dir) for t in piece.takes]}
            for key, value in piece.extra.items():
                d.setdefault(key, value)
            pieces.append(d)
        out = {"format": FORMAT, "version": VERSION,
               "fps": int(self.fps) if float(self.fps).is_integer() else self.fps, "pieces": pieces}
        for key, value in self.extra.items():
            out.setdefault(key, value)
        return out

    def save(self, path, songs_dir="songs", takes_dir="takes"):
        """Writes the manifest at ``path``. In-memory MIDI (bytes) is written
        to ``<songs_dir>/<piece>.mid`` and in-memory takes as CSV takes to
        ``<takes_dir>/<piece>_<n>.csv`` beside it (folders relative to the
        manifest; existing files of the same name are replaced). The objects
        are not changed; the returned set is the one the manifest describes
        (all paths). The manifest is written to a temporary file and renamed,
        so a failure never leaves half a file."""
        path = os.path.abspath(os.fspath(path))
        base = os.path.dirname(path)
        written = ExampleSet(fps=self.fps, extra=self.extra)
        used = set()

        def unique(folder, stem, ext):
            candidate = os.path.join(base, folder, stem + ext)
            n = 2
            while candidate in used:
                candidate = os.path.join(base, folder, "%s_%d%s" % (stem, n, ext))
                n += 1
            used.add(candidate)
            return candidate

        midi_files = {}  # bytes -> path: pieces sharing a song share its file
        for i, piece in enumerate(self.pieces):
            stem = _safe_file_name(piece.name, "piece%d" % (i + 1))
            midi = piece.midi
            if isinstance(midi, (bytes, bytearray, memoryview)):
                data = bytes(midi)
                if data not in midi_files:
                    midi_stem = _safe_file_name(os.path.splitext(piece.midi_name)[0], stem) \
                        if piece.midi_name else stem
                    midi_files[data] = unique(songs_dir, midi_stem, ".mid")
                    _write_bytes_atomic(midi_files[data], data)
                midi = midi_files[data]
            takes = []
            for k, t in enumerate(piece.takes):
                motion = t.motion
                if t.take is not None:
                    take_stem = _safe_file_name(t.name, "") if t.name else ""
                    motion = unique(takes_dir, "%s_%s" % (stem, take_stem or str(k + 1)), ".csv")
                    os.makedirs(os.path.dirname(motion), exist_ok=True)
                    meta = {"source": t.take.source} if t.take.source else None
                    _core.io.write_take_csv(motion, t.take, meta)
                takes.append(TakeRef(motion=motion, offset_s=t.offset_s, trim_start_s=t.trim_start_s,
                                     trim_end_s=t.trim_end_s, hands=t.hands, skeleton=t.skeleton,
                                     joints=t.joints, name=t.name, extra=t.extra))
            written.pieces.append(Piece(name=piece.name, midi=midi, track=piece.track, takes=takes,
                                        extra=piece.extra))
        text = json.dumps(written.to_dict(base), indent=2, ensure_ascii=False) + "\n"
        _write_bytes_atomic(path, text.encode("utf-8"))
        written.path = path
        self.path = path
        return written

    # ---- training inputs ----------------------------------------------
    def piece_takes(self, piece):
        """The takes of ``piece`` loaded at the set's fps, as the dict
        ``_core.motion.analyse`` takes (takes, offset_s, trim_start_s,
        trim_end_s, hands, frames), ``frames`` covering the song."""
        takes = [load_take_ref(piece, k, self.fps) for k, t in enumerate(piece.takes)]
        _notes, _program, duration_s = piece.load_notes()
        return {"takes": takes,
                "offset_s": [t.offset_s for t in piece.takes],
                "trim_start_s": [t.trim_start_s for t in piece.takes],
                "trim_end_s": [t.trim_end_s for t in piece.takes],
                "hands": [t.hands_code for t in piece.takes],
                "frames": int(math.ceil(duration_s * self.fps - 1e-9))}

    def summary(self):
        """One dict per piece: name, track, program, notes, music duration, and
        per take its frames, fps, duration, the seconds it overlaps its music
        raw and after trims (takes loaded at the set's fps)."""
        out = []
        for piece in self.pieces:
            notes, program, duration_s = piece.load_notes()
            rows = []
            for k, ref in enumerate(piece.takes):
                take = load_take_ref(piece, k, self.fps)
                rows.append({
                    "label": ref.label(k), "motion": ref.motion, "frames": int(take.frames),
                    "fps": float(take.fps), "duration_s": float(take.duration_s),
                    "offset_s": ref.offset_s, "trim_start_s": ref.trim_start_s, "trim_end_s": ref.trim_end_s,
                    "hands": ref.hands,
                    "overlap_s": music_overlap_s(take.start_s, take.duration_s, ref.offset_s, duration_s),
                    "trimmed_overlap_s": music_overlap_s(take.start_s, take.duration_s, ref.offset_s,
                                                         duration_s, ref.trim_start_s, ref.trim_end_s),
                })
            out.append({"name": piece.name, "midi": piece._midi_path() or "<memory>", "track": piece.track,
                        "program": program, "notes": len(notes),
                        "duration_s": duration_s, "takes": rows})
        return out

    def __repr__(self):
        return "<ExampleSet %d pieces, %d takes at %g fps>" % (
            len(self.pieces), sum(len(p.takes) for p in self.pieces), self.fps)


def load_take_ref(piece, k, fps):
    """``piece.takes[k].load(fps)`` with errors naming the piece and take (the
    native error's kind, path, line and field are kept)."""
    ref = piece.takes[k]
    try:
        return ref.load(fps)
    except MidiMotionError as exc:
        message = "piece '%s', %s: %s" % (piece.name, ref.label(k), getattr(exc, "message", None) or exc)
        err = make_error(message, kind=getattr(exc, "kind", "invalid_data"), path=getattr(exc, "path", ""),
                         field=getattr(exc, "field", ""), line=getattr(exc, "line", -1))
        err.byte_offset = getattr(exc, "byte_offset", -1)
        raise err from exc


def _write_bytes_atomic(path, data):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    _core.write_file(path, data)


def load(path, check_files=True):
    """``ExampleSet.load(path)``."""
    return ExampleSet.load(path, check_files=check_files)
