"""Songs stored in the .blend: the MIDI file's bytes (so the song survives
save and reload without the original file) and its tracks, one of which the
user picks to dance to.

``scene.midimotion_songs`` (collection of MIDIMOTION_PG_song) and
``scene.midimotion_song_index``; helpers in ``blender/songs.py``.
"""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, FloatProperty, IntProperty, PointerProperty,
                       StringProperty)

from ..blender import compat
from . import properties_on

ORDER = 10


class MIDIMOTION_PG_song_track(bpy.types.PropertyGroup):
    """One track of a song as listed by `midimotion midi` (its index into Song.tracks)."""

    # `name` (the track name) comes with PropertyGroup.
    index: IntProperty(name="Index", description="Index of the track in the MIDI file (every MTrk chunk)")
    program: IntProperty(name="Program", description="First General MIDI program of the track (0..127)",
                         min=0, max=127)
    instrument: StringProperty(name="Instrument", description="General MIDI instrument name")
    channels: StringProperty(name="Channels", description="MIDI channels used, 1-based")
    note_count: IntProperty(name="Notes", min=0)
    pitch_min: IntProperty(name="Lowest pitch", min=0, max=127)
    pitch_max: IntProperty(name="Highest pitch", min=0, max=127)
    use: BoolProperty(name="Use", default=False,
                      description="Dance to this track: Generate takes the first ticked track when its Track is "
                                  "-1 (Auto)")


class MIDIMOTION_PG_song(bpy.types.PropertyGroup):
    """A MIDI file kept inside the .blend."""

    # `name` comes with PropertyGroup.
    filepath: StringProperty(name="File", description="Where the MIDI file was imported from",
                             subtype="FILE_PATH")
    data_b64: StringProperty(name="MIDI data", description="The MIDI file's bytes, base64 encoded",
                             options={"HIDDEN"})
    data_sha1: StringProperty(name="Checksum", description="SHA-1 of the MIDI bytes (cache key)",
                              options={"HIDDEN"})
    size: IntProperty(name="Size", description="Size of the MIDI file in bytes", min=0)
    format: IntProperty(name="Format", description="SMF format 0, 1 or 2", min=0, max=2)
    duration_s: FloatProperty(name="Duration (s)", description="Length of the song in seconds", min=0.0)
    note_count: IntProperty(name="Notes", min=0)
    tempo_count: IntProperty(name="Tempo changes", min=0)
    warnings: StringProperty(name="Warnings", description="What the reader recovered from, one per line")
    sound_path: StringProperty(name="Sound", description="WAV rendered from the song (empty when none)",
                               subtype="FILE_PATH", options=compat.BLEND_RELATIVE_PATH_OPTIONS)
    tracks: CollectionProperty(type=MIDIMOTION_PG_song_track)
    track_index: IntProperty(name="Active track", default=0, min=0)


class MIDIMOTION_PG_song_settings(bpy.types.PropertyGroup):
    """Scene-wide options of song import."""

    markers: bpy.props.EnumProperty(
        name="Markers", description="Timeline markers added for the song",
        items=(("NONE", "None", "No markers"),
               ("BARS", "Bars", "A marker on every bar line (time signatures and tempo map)"),
               ("BEATS", "Beats", "A marker on every beat")),
        default="NONE")


CLASSES = (MIDIMOTION_PG_song_track, MIDIMOTION_PG_song, MIDIMOTION_PG_song_settings)


register, unregister = properties_on(
    bpy.types.Scene,
    midimotion_songs=CollectionProperty(type=MIDIMOTION_PG_song),
    midimotion_song_index=IntProperty(name="Active song", default=0, min=0),
    midimotion_song_settings=PointerProperty(type=MIDIMOTION_PG_song_settings))
