"""The example set of a scene (``scene.midimotion_examples``) to and from
``midimotion.examples``: what training, capture and the panel call.

Contract (used by the learn and capture parts):
``example_set_from_scene(scene) -> ExampleSet`` (in memory, ready to train),
``add_take(scene, piece_index, take, source, offset_s, hands="both") -> take PG``,
``export_manifest(scene, path)``, ``import_manifest(scene, path)``.
Helpers: ``add_piece``, ``store_take`` / ``take_from_pg`` (a ``core.Take`` to
and from a take's stored samples), ``take_overlap_s`` (for the panel).
"""

import base64
import hashlib
import json
import os

import bpy
import numpy as np

from . import songs
from .core import midimotion, unique_name
from ..midimotion import examples as mm_examples
from ..midimotion.errors import make_error

_SAMPLE_DTYPE = np.dtype("<f8")


def _extra(pg):
    try:
        value = json.loads(pg.extra_json or "{}")
    except ValueError:
        return {}
    return value if isinstance(value, dict) else {}


def _set_extra(pg, extra):
    pg.extra_json = json.dumps(extra or {}, ensure_ascii=False)


# ---- takes <-> stored samples ---------------------------------------------

_HEADER = 4  # fps, start_s, left_arm_length, right_arm_length (float64, exact; the props are float32)


def store_take(take_pg, take):
    """Writes ``take`` (a ``core.Take``) into ``take_pg``: samples, frame rate,
    frame count, start time and arm lengths. One bulk conversion."""
    header = np.array([take.fps, take.start_s, take.left_arm_length, take.right_arm_length],
                      dtype=_SAMPLE_DTYPE)
    left = np.ascontiguousarray(take.left, dtype=_SAMPLE_DTYPE)
    right = np.ascontiguousarray(take.right, dtype=_SAMPLE_DTYPE)
    take_pg.samples = base64.b64encode(header.tobytes() + left.tobytes() + right.tobytes()).decode("ascii")
    take_pg.fps = float(take.fps)
    take_pg.frames = int(take.frames)
    take_pg.start_s = float(take.start_s)
    take_pg.left_arm_length = max(0.0, float(take.left_arm_length))
    take_pg.right_arm_length = max(0.0, float(take.right_arm_length))


def take_from_pg(take_pg):
    """The ``core.Take`` stored in ``take_pg`` (exactly the one stored)."""
    n = int(take_pg.frames)
    raw = base64.b64decode(take_pg.samples.encode("ascii")) if take_pg.samples else b""
    expected = (_HEADER + n * 6) * _SAMPLE_DTYPE.itemsize
    if len(raw) != expected:
        raise make_error(
            "take '%s': its stored samples hold %d bytes, %d frames need %d"
            % (take_pg.name, len(raw), n, expected), field="samples")
    values = np.frombuffer(raw, dtype=_SAMPLE_DTYPE)
    fps, start_s, left_arm, right_arm = (float(v) for v in values[:_HEADER])
    left = values[_HEADER:_HEADER + 3 * n].reshape(n, 3)
    right = values[_HEADER + 3 * n:].reshape(n, 3)
    return midimotion._core.Take(fps=fps, left=left, right=right, left_arm_length=left_arm,
                                 right_arm_length=right_arm, source=take_pg.source, start_s=start_s)


# ---- building the set -------------------------------------------------------

def add_piece(scene, name, song_name, track):
    """Appends a piece (song by name, track index) and makes it active."""
    ex = scene.midimotion_examples
    piece = ex.pieces.add()
    piece.name = unique_name([p.name for p in ex.pieces if p != piece], name or "Piece")
    piece.song = song_name or ""
    piece.track = max(0, int(track))
    ex.piece_index = len(ex.pieces) - 1
    return piece


def add_take(scene, piece_index, take, source, offset_s, hands="both", name=None,
             trim_start_s=None, trim_end_s=None):
    """Appends ``take`` (a ``core.Take``) to piece ``piece_index`` and makes it
    the active take; returns the new take PropertyGroup. ``source`` says where
    it came from (file path, 'action:<name>', 'capture:<device>'...). Trims
    default to the SPEC's 3 s and 2 s."""
    ex = scene.midimotion_examples
    if not 0 <= piece_index < len(ex.pieces):
        raise make_error("there is no piece %d (the set has %d)" % (piece_index, len(ex.pieces)),
                         kind="invalid_argument", field="piece_index")
    if hands not in mm_examples.HANDS:
        raise make_error("hands must be one of %s, got %r" % (", ".join(mm_examples.HANDS), hands),
                         kind="invalid_argument", field="hands")
    take.validate()
    piece = ex.pieces[piece_index]
    pg = piece.takes.add()
    if not name:
        # 'a/b/take3.csv' -> 'take3'; 'capture:hydra' -> 'hydra'.
        base = os.path.splitext(os.path.basename(source or ""))[0]
        if ":" in base and not os.path.isabs(source or ""):
            base = base.split(":", 1)[1]
        name = base or "Take %d" % len(piece.takes)
    pg.name = unique_name([t.name for t in piece.takes if t != pg], name)
    pg.source = source or take.source or ""
    pg.offset_s = float(offset_s)
    pg.trim_start_s = mm_examples.DEFAULT_TRIM_START_S if trim_start_s is None else float(trim_start_s)
    pg.trim_end_s = mm_examples.DEFAULT_TRIM_END_S if trim_end_s is None else float(trim_end_s)
    pg.hands = hands
    store_take(pg, take)
    piece.take_index = len(piece.takes) - 1
    return pg


def _piece_song(scene, i, piece):
    song = songs.find_song(scene, piece.song) if piece.song else None
    if song is None:
        raise make_error(
            "piece %d '%s': %s" % (i + 1, piece.name, ("the song '%s' is not in the scene" % piece.song)
                                   if piece.song else "no song is chosen"),
            field="pieces[%d].song" % i)
    return song


def _f32(value):
    """A float property's value with the digits it really holds (float32:
    7 significant), so 0.1 s typed in the panel stays 0.1 in a manifest."""
    return float("%.7g" % value)


def example_set_from_scene(scene):
    """The scene's example set as a ``midimotion.examples.ExampleSet`` in
    memory: each piece's MIDI as the song's bytes, each take as its stored
    ``core.Take``. Raises naming the piece when its song is missing."""
    ex = scene.midimotion_examples
    pieces = []
    for i, p in enumerate(ex.pieces):
        song = _piece_song(scene, i, p)
        takes = [mm_examples.TakeRef(take=take_from_pg(t), offset_s=_f32(t.offset_s),
                                     trim_start_s=_f32(t.trim_start_s), trim_end_s=_f32(t.trim_end_s),
                                     hands=t.hands, name=t.name, extra=_extra(t))
                 for t in p.takes]
        piece = mm_examples.Piece(name=p.name, midi=songs.song_bytes(song), track=p.track, takes=takes,
                                  extra=_extra(p), midi_name=song.name)
        try:
            piece._song = songs.load_song(song)  # parsed once by the songs part, cached there
        except AttributeError:
            pass
        pieces.append(piece)
    return mm_examples.ExampleSet(fps=ex.fps, pieces=pieces, extra=_extra(ex))


def export_manifest(scene, path):
    """Writes the scene's set as a JSON manifest at ``path``, the takes as CSV
    files under ``takes/`` and the songs as MIDI files under ``songs/``
    beside it (relative paths). Returns the written ``ExampleSet``."""
    return example_set_from_scene(scene).save(path)


def _song_for_file(scene, midi_path):
    """The scene's song holding the bytes of ``midi_path``, imported when none does."""
    with open(midi_path, "rb") as f:
        data = f.read()
    digest = hashlib.sha1(data).hexdigest()
    for song in scene.midimotion_songs:
        if getattr(song, "data_sha1", "") == digest or songs.song_bytes(song) == data:
            return song
    song, _parsed = songs.store_song(scene, data, filepath=midi_path)
    return song


def import_manifest(scene, path, replace=True):
    """Loads a JSON manifest into the scene: songs are imported (or reused
    when the scene already holds the same MIDI file), every take is read at
    its own frame rate and stored in the .blend. ``replace`` clears the
    scene's pieces first. Returns the loaded ``ExampleSet``. Nothing is
    changed when the manifest or one of its files is bad."""
    loaded = mm_examples.ExampleSet.load(path)
    # Read everything first so that an error leaves the scene as it was.
    takes = [[mm_examples.load_take_ref(piece, k, None) for k in range(len(piece.takes))]
             for piece in loaded.pieces]
    for piece in loaded.pieces:
        piece.load_notes()  # refuses a bad MIDI file or track index now
    ex = scene.midimotion_examples
    if replace:
        ex.pieces.clear()
        ex.piece_index = 0
        _set_extra(ex, loaded.extra)
    ex.fps = loaded.fps
    for piece, piece_takes in zip(loaded.pieces, takes):
        song = _song_for_file(scene, piece.midi)
        pg = add_piece(scene, piece.name, song.name, piece.track)
        _set_extra(pg, piece.extra)
        for ref, take in zip(piece.takes, piece_takes):
            t = add_take(scene, len(ex.pieces) - 1, take, source=ref.motion, offset_s=ref.offset_s,
                         hands=ref.hands, name=ref.name or None, trim_start_s=ref.trim_start_s,
                         trim_end_s=ref.trim_end_s)
            # A skeletal take becomes its samples (exported again as CSV); its
            # source keeps the file it came from.
            _set_extra(t, ref.extra)
        pg.take_index = 0
    return loaded


# ---- panel helpers ----------------------------------------------------------

def song_duration_s(scene, piece):
    """Duration of the piece's song in seconds, or None when it is missing."""
    song = songs.find_song(scene, piece.song) if piece.song else None
    if song is None:
        return None
    return float(songs.load_song(song).duration_s)


def take_overlap_s(take_pg, music_duration_s, trimmed=False):
    """Seconds the take overlaps its music (after trims when ``trimmed``)."""
    return mm_examples.music_overlap_s(
        take_pg.start_s, take_pg.duration_s, take_pg.offset_s, music_duration_s,
        take_pg.trim_start_s if trimmed else 0.0, take_pg.trim_end_s if trimmed else 0.0)


# ---- operator helpers ---------------------------------------------------------

def active_song_track(scene):
    """(song PG, track index) for a new piece: the active song and its active
    track, or its first track with notes."""
    song = songs.active_song(scene)
    if song is None:
        raise make_error("no song is active: import a MIDI file first", kind="invalid_argument")
    tracks = getattr(song, "tracks", None)
    index = getattr(song, "track_index", None)
    if tracks is not None and index is not None and 0 <= index < len(tracks):
        return song, _track_number(tracks[index], index)
    if tracks is not None:
        for i, t in enumerate(tracks):
            if getattr(t, "note_count", 0) > 0:
                return song, _track_number(t, i)
    return song, 0


def _track_number(track_pg, position):
    # The songs part may list only some tracks; each knows its file index.
    return int(getattr(track_pg, "index", position))


def selected_paths(filepath, directory, files):
    """The files an import dialog chose (several with ``files``), absolute."""
    names = [f.name for f in files if f.name] if files else []
    if names and directory:
        return [os.path.join(directory, n) for n in names]
    return [filepath] if filepath else []


def add_takes_from_files(scene, piece_index, paths, offset_s=0.0, hands="both"):
    """Reads CSV takes (or BVH clips, joints auto-detected, at their own frame
    rate) and adds them to the piece. All files are read before any is added."""
    takes = []
    for path in paths:
        ext = os.path.splitext(path)[1].lower()
        if ext not in (".csv", ".bvh"):
            raise make_error("'%s' is not a CSV take or a BVH clip" % os.path.basename(path),
                             kind="unsupported", path=path)
        takes.append(mm_examples.TakeRef(motion=path).load(None))
    return [add_take(scene, piece_index, take, source=path, offset_s=offset_s, hands=hands)
            for path, take in zip(paths, takes)]


def take_armature(context):
    """The armature whose Action becomes a take: the Example Set's, else the
    active object if it is one."""
    chosen = context.scene.midimotion_examples.armature
    if chosen is not None and chosen.type == "ARMATURE":
        return chosen
    obj = context.active_object
    return obj if obj is not None and obj.type == "ARMATURE" else None


# ---- hand paths in the viewport ---------------------------------------------

PATHS_COLLECTION = "MIDI Motion Hand Paths"


def _poly_curve(name, points):
    """A curve object with one poly spline through ``points`` (N x 3), set in bulk."""
    curve = bpy.data.curves.get(name)
    if curve is None:
        curve = bpy.data.curves.new(name, "CURVE")
    curve.splines.clear()
    curve.dimensions = "3D"
    n = len(points)
    spline = curve.splines.new("POLY")
    if n > 1:
        spline.points.add(n - 1)
    co = np.ones((n, 4), dtype=np.float32)  # x, y, z, weight
    co[:, :3] = points
    spline.points.foreach_set("co", co.ravel())
    return curve


def show_hand_paths(scene, piece, take_pg, location=(0.0, 0.0, 0.0)):
    """Curve objects for the take's left and right hand paths under an empty
    named after the take. The empty is turned +90 degrees about x so that the
    body frame (x left, y up, z forward, metres) stands in Blender's z-up
    world facing -y; placed at ``location``. Shown again, they are replaced.
    Returns the empty."""
    take = take_from_pg(take_pg)
    coll = bpy.data.collections.get(PATHS_COLLECTION)
    if coll is None:
        coll = bpy.data.collections.new(PATHS_COLLECTION)
    if coll.name not in scene.collection.children:
        scene.collection.children.link(coll)
    base = "%s / %s" % (piece.name, take_pg.name)
    root = bpy.data.objects.get(base + " paths")
    if root is None:
        root = bpy.data.objects.new(base + " paths", None)
        root.empty_display_type = "ARROWS"
        root.empty_display_size = 0.2
    root.location = location
    root.rotation_euler = (np.pi / 2, 0.0, 0.0)
    if root.name not in coll.objects:
        coll.objects.link(root)
    for side, positions, colour in (("left", take.left, (0.1, 0.4, 1.0, 1.0)),
                                    ("right", take.right, (1.0, 0.25, 0.1, 1.0))):
        name = "%s %s hand" % (base, side)
        curve = _poly_curve(name, np.asarray(positions))
        obj = bpy.data.objects.get(name)
        if obj is None:
            obj = bpy.data.objects.new(name, curve)
        obj.data = curve
        obj.color = colour
        obj.parent = root
        if obj.name not in coll.objects:
            coll.objects.link(obj)
    return root
