"""File > Import > MIDI: store a MIDI file in the .blend as a song, list its
tracks, set the frame range, optionally render its sound and add markers."""

import bpy
from bpy.props import BoolProperty, EnumProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from ..blender import songs as _songs
from ..blender.core import report_errors
from .poll import poll_message


def _report_sound(op, scene, song_pg):
    try:
        wav, note = _songs.render_sound(scene, song_pg)
    except RuntimeError as exc:
        op.report({"WARNING"}, "No sound: %s" % exc)
        return False
    if note:
        op.report({"INFO"}, "Sound: " + note)
    return True


class MIDIMOTION_OT_import_midi(bpy.types.Operator, ImportHelper):
    """Import a MIDI file as a song to dance to (kept inside the .blend)"""

    bl_idname = "midimotion.import_midi"
    bl_label = "Import MIDI"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".mid"
    filter_glob: StringProperty(default="*.mid;*.midi;*.kar;*.rmi", options={"HIDDEN"})
    set_frame_range: BoolProperty(name="Set Frame Range", default=True,
                                  description="Make the scene's frame range cover the song (from the start frame)")
    add_sound: BoolProperty(name="Render Sound", default=True,
                            description="Render the song to a WAV with fluidsynth and add it to the sequencer")
    markers: EnumProperty(
        name="Markers", default="NONE",
        items=(("NONE", "None", "No timeline markers"),
               ("BARS", "Bars", "A marker on every bar line"),
               ("BEATS", "Beats", "A marker on every beat")))
    strict: BoolProperty(name="Strict", default=False,
                         description="Refuse files with recoverable damage instead of importing them with warnings")

    @report_errors
    def execute(self, context):
        scene = context.scene
        if self.strict:
            # Validates before anything is stored.
            from ..blender.core import midimotion
            midimotion._core.io.read_midi(self.filepath, strict=True)
        song_pg, song = _songs.import_song(scene, self.filepath)
        if self.set_frame_range:
            _songs.set_frame_range(scene, song)
        if self.markers != "NONE":
            _songs.add_markers(scene, song, self.markers)
        for w in song.warnings[:5]:
            self.report({"WARNING"}, w["text"])
        if len(song.warnings) > 5:
            self.report({"WARNING"}, "... and %d more warnings" % (len(song.warnings) - 5))
        if self.add_sound:
            _report_sound(self, scene, song_pg)
        self.report({"INFO"}, "Imported '%s': %d tracks, %d notes, %.1f s" % (
            song_pg.name, len(song.tracks), song.note_count, song.duration_s))
        return {"FINISHED"}


class MIDIMOTION_OT_song_render_sound(bpy.types.Operator):
    """Render the active song to a WAV with fluidsynth and add it as a sound strip"""

    bl_idname = "midimotion.song_render_sound"
    bl_label = "Render Song Sound"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        if _songs.active_song(context.scene) is None:
            return poll_message(cls, "Import a MIDI file first")
        return True

    @report_errors
    def execute(self, context):
        song_pg = _songs.active_song(context.scene)
        try:
            wav, note = _songs.render_sound(context.scene, song_pg)
        except RuntimeError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        self.report({"INFO"}, note or "Sound: %s" % wav)
        return {"FINISHED"}


class MIDIMOTION_OT_song_setup_scene(bpy.types.Operator):
    """Set the frame range (and markers) of the scene to the active song"""

    bl_idname = "midimotion.song_setup_scene"
    bl_label = "Fit Scene to Song"
    bl_options = {"REGISTER", "UNDO"}

    markers: EnumProperty(
        name="Markers", default="NONE",
        items=(("NONE", "None", "Remove the song's markers"),
               ("BARS", "Bars", "A marker on every bar line"),
               ("BEATS", "Beats", "A marker on every beat")))

    @classmethod
    def poll(cls, context):
        return MIDIMOTION_OT_song_render_sound.poll(context)

    @report_errors
    def execute(self, context):
        scene = context.scene
        song = _songs.load_song(_songs.active_song(scene))
        _songs.set_frame_range(scene, song)
        n = _songs.add_markers(scene, song, self.markers)
        self.report({"INFO"}, "Frames %d-%d, %d markers" % (scene.frame_start, scene.frame_end, n))
        return {"FINISHED"}


class MIDIMOTION_OT_song_remove(bpy.types.Operator):
    """Remove the active song (and its sound strip) from the scene"""

    bl_idname = "midimotion.song_remove"
    bl_label = "Remove Song"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return MIDIMOTION_OT_song_render_sound.poll(context)

    def execute(self, context):
        _songs.remove_song(context.scene, context.scene.midimotion_song_index)
        return {"FINISHED"}


def _menu_import(self, context):
    self.layout.operator(MIDIMOTION_OT_import_midi.bl_idname, text="MIDI (.mid, .midi, .kar, .rmi)")


CLASSES = (MIDIMOTION_OT_import_midi, MIDIMOTION_OT_song_render_sound, MIDIMOTION_OT_song_setup_scene,
           MIDIMOTION_OT_song_remove)


def register():
    bpy.types.TOPBAR_MT_file_import.append(_menu_import)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(_menu_import)
