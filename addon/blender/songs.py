"""Songs in the .blend: store a MIDI file's bytes in the scene, parse them on
demand through the native reader (cached), and set the scene up to play the
song (frame range, a rendered sound strip, bar or beat markers).

The contract other parts of the add-on use:
``find_song(scene, name)``, ``song_bytes(song_pg)``, ``load_song(song_pg)``,
``active_song(scene)``, ``song_sound_path(song_pg)``.
Music time 0 is at ``scene.frame_start``.
"""

import base64
import hashlib
import os
import tempfile

import bpy

from . import compat
from .core import midimotion, scene_fps, unique_name
from ..midimotion import midi as _midi

ORDER = 10

# Parsed songs by the SHA-1 of their bytes: parsing is fast, but panels draw
# often. Bounded so that a long session does not hold every song ever seen.
_CACHE = {}
_CACHE_LIMIT = 16
SOUND_STRIP_PREFIX = "MIDI "


def find_song(scene, name):
    """The song PropertyGroup called `name` in the scene, or None."""
    songs = getattr(scene, "midimotion_songs", None)
    if songs is None or not name:
        return None
    return songs.get(name)


def active_song(scene):
    """The song selected in the panel's list, or None when there is none."""
    songs = getattr(scene, "midimotion_songs", None)
    if not songs:
        return None
    i = scene.midimotion_song_index
    return songs[i] if 0 <= i < len(songs) else None


def song_bytes(song_pg):
    """The MIDI file's bytes as stored in the .blend."""
    return base64.b64decode(song_pg.data_b64.encode("ascii")) if song_pg.data_b64 else b""


def load_song(song_pg):
    """The song parsed by the native reader (`midimotion._core.io.Song`),
    cached by the bytes' checksum. Raises MidiMotionError if they are corrupt."""
    data = song_bytes(song_pg)
    key = song_pg.data_sha1 or hashlib.sha1(data).hexdigest()
    song = _CACHE.get(key)
    if song is None:
        song = midimotion._core.io.parse_midi(data, name=song_pg.filepath or song_pg.name)
        if len(_CACHE) >= _CACHE_LIMIT:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = song
    return song


def song_sound_path(song_pg):
    """Absolute path of the WAV rendered for the song, or None if there is none."""
    if not song_pg.sound_path:
        return None
    path = bpy.path.abspath(song_pg.sound_path)
    return path if os.path.isfile(path) else None


def used_tracks(song_pg):
    """Indices (into Song.tracks) of the tracks the user picked to dance to."""
    return [t.index for t in song_pg.tracks if t.use]


def find_song_by_data(scene, key):
    """The scene's song holding the MIDI bytes with SHA-1 ``key``, or None."""
    for pg in scene.midimotion_songs:
        if pg.data_sha1 == key:
            return pg
    return None


def store_song(scene, data, filepath="", name=None):
    """Parses MIDI bytes and stores them as a new song of the scene (the
    active one). The same bytes imported again reuse the song already there
    (its name, track ticks and sound kept) instead of adding 'name.002'; a
    different file of the same name is added under a new name. Nothing is
    added when parsing fails (MidiMotionError). Returns (song_pg, native
    Song)."""
    data = bytes(data)
    song = midimotion._core.io.parse_midi(data, name=filepath or name or "<memory>")
    key = hashlib.sha1(data).hexdigest()
    if len(_CACHE) >= _CACHE_LIMIT:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = song
    existing = find_song_by_data(scene, key)
    if existing is not None:
        scene.midimotion_song_index = list(scene.midimotion_songs).index(existing)
        if filepath:
            existing.filepath = filepath
        return existing, song

    base = name or os.path.splitext(os.path.basename(filepath))[0] or "Song"
    pg = scene.midimotion_songs.add()
    pg.name = unique_name([s.name for s in scene.midimotion_songs], base)
    pg.filepath = filepath
    pg.data_b64 = base64.b64encode(data).decode("ascii")
    pg.data_sha1 = key
    pg.size = len(data)
    pg.format = song.format
    pg.duration_s = song.duration_s
    pg.note_count = song.note_count
    pg.tempo_count = len(song.tempo_map)
    pg.warnings = "\n".join(w["text"] for w in song.warnings)
    summary = song.summary(notes=False)
    best, best_count = -1, 0
    for t, info in zip(song.tracks, summary["tracks"]):
        item = pg.tracks.add()
        item.name = info["name"] or "Track %d" % info["index"]
        item.index = info["index"]
        item.program = info["program"]
        item.instrument = _midi.track_instrument(t) if info["note_count"] else ""
        item.channels = ", ".join(str(c + 1) for c in info["channels"])
        item.note_count = info["note_count"]
        if info["note_count"]:
            item.pitch_min = info["pitch_min"]
            item.pitch_max = info["pitch_max"]
            if info["note_count"] > best_count:
                best, best_count = len(pg.tracks) - 1, info["note_count"]
    if best >= 0:  # a sensible default: the track with most notes
        pg.tracks[best].use = True
        pg.track_index = best
    scene.midimotion_song_index = len(scene.midimotion_songs) - 1
    return pg, song


def import_song(scene, filepath):
    """Reads a MIDI file from disk and stores it (see store_song)."""
    with open(filepath, "rb") as f:
        data = f.read()
    return store_song(scene, data, filepath=filepath)


def set_frame_range(scene, song):
    """Frame range from scene.frame_start (music time 0) to the song's end."""
    frames = max(1, int(round(song.duration_s * scene_fps(scene))))
    scene.frame_end = scene.frame_start + frames
    return scene.frame_start, scene.frame_end


def add_markers(scene, song, mode="BARS", prefix=None):
    """Timeline markers on the song's bar lines ("BARS") or beats ("BEATS");
    earlier markers of this song are replaced. Returns the marker count."""
    prefix = prefix or "bar "
    for m in [m for m in scene.timeline_markers if m.name.startswith(("bar ", "beat "))]:
        scene.timeline_markers.remove(m)
    if mode == "NONE":
        return 0
    beats = mode == "BEATS"
    times = _midi.bar_times(song, beats=beats)
    fps = scene_fps(scene)
    label = "beat " if beats else "bar "
    for i, t in enumerate(times):
        scene.timeline_markers.new("%s%d" % (label, i + 1), frame=scene.frame_start + int(round(t * fps)))
    return len(times)


def _sequences(editor):
    """The strip collection of a sequence editor (see compat)."""
    return compat.sequencer_strips(editor)


def render_sound(scene, song_pg):
    """Renders the song to a WAV with fluidsynth beside the .blend (in a
    temporary folder when the .blend is not saved yet) and adds it as a sound
    strip starting at scene.frame_start. Returns (wav path, note for the user).
    Raises RuntimeError saying how to install fluidsynth when it is missing."""
    if bpy.data.filepath:
        folder = os.path.join(os.path.dirname(bpy.data.filepath), "midi_sound")
        note = ""
    else:
        folder = os.path.join(tempfile.gettempdir(), "midimotion_sound")
        note = ("the .blend is not saved, so the sound was rendered to a temporary folder (%s); "
                "save the file and render it again to keep it beside the .blend" % folder)
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in song_pg.name) or "song"
    wav = os.path.join(folder, "%s_%s.wav" % (safe, (song_pg.data_sha1 or "x")[:8]))
    _midi.render_wav(song_bytes(song_pg), wav)
    song_pg.sound_path = bpy.path.relpath(wav) if bpy.data.filepath else wav
    add_sound_strip(scene, song_pg, wav)
    return wav, note


def add_sound_strip(scene, song_pg, wav):
    """A sound strip of the song's WAV at scene.frame_start (replacing an
    earlier one of the same song); playback syncs to audio."""
    if scene.sequence_editor is None:
        scene.sequence_editor_create()
    strips = _sequences(scene.sequence_editor)
    name = SOUND_STRIP_PREFIX + song_pg.name
    old = strips.get(name)
    if old is not None:
        strips.remove(old)
    used = {s.channel for s in strips}
    channel = next(c for c in range(1, 129) if c not in used)
    strip = strips.new_sound(name, wav, channel, scene.frame_start)
    # The synthesiser's release tail runs past the music: the strip ends
    # with the song (and so with the frame range set from it).
    end = scene.frame_start + max(1, int(round(song_pg.duration_s * scene_fps(scene))))
    if strip.frame_final_end > end:
        strip.frame_final_end = end
    scene.sync_mode = "AUDIO_SYNC"
    return strip


def sound_strip(scene, song_pg):
    """The song's sound strip, or None."""
    if scene.sequence_editor is None:
        return None
    return _sequences(scene.sequence_editor).get(SOUND_STRIP_PREFIX + song_pg.name)


def remove_song(scene, index):
    songs = scene.midimotion_songs
    if not 0 <= index < len(songs):
        return
    strip = sound_strip(scene, songs[index])
    if strip is not None:
        _sequences(scene.sequence_editor).remove(strip)
    songs.remove(index)
    scene.midimotion_song_index = min(scene.midimotion_song_index, max(0, len(songs) - 1))
