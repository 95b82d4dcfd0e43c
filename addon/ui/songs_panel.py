"""Sidebar panel: the scene's songs and their tracks (tick the track(s) to dance to)."""

import bpy

from .main_panel import CATEGORY

ORDER = 10


class MIDIMOTION_UL_songs(bpy.types.UIList):
    bl_idname = "MIDIMOTION_UL_songs"

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.label(text=item.name, icon="FILE_SOUND")
        row.label(text="%.0f s" % item.duration_s)


class MIDIMOTION_UL_song_tracks(bpy.types.UIList):
    bl_idname = "MIDIMOTION_UL_song_tracks"

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.prop(item, "use", text="")
        row.label(text="%d %s" % (item.index, item.name))
        if item.note_count:
            row.label(text=item.instrument)
            row.label(text="%d notes, %d-%d" % (item.note_count, item.pitch_min, item.pitch_max))
        else:
            row.label(text="no notes")


class MIDIMOTION_PT_songs(bpy.types.Panel):
    bl_label = "Songs"
    bl_idname = "MIDIMOTION_PT_songs"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = CATEGORY
    bl_parent_id = "MIDIMOTION_PT_main"
    bl_order = 10

    def draw(self, context):
        scene = context.scene
        layout = self.layout
        row = layout.row()
        row.template_list("MIDIMOTION_UL_songs", "", scene, "midimotion_songs", scene, "midimotion_song_index",
                          rows=2)
        col = row.column(align=True)
        col.operator("midimotion.import_midi", text="", icon="ADD")
        col.operator("midimotion.song_remove", text="", icon="REMOVE")
        songs = scene.midimotion_songs
        i = scene.midimotion_song_index
        if not (0 <= i < len(songs)):
            layout.label(text="File > Import > MIDI to add a song")
            return
        song = songs[i]
        box = layout.column(align=True)
        box.label(text="%d tracks, %d notes, %.1f s, %d tempo changes" % (
            len(song.tracks), song.note_count, song.duration_s, song.tempo_count))
        layout.template_list("MIDIMOTION_UL_song_tracks", "", song, "tracks", song, "track_index", rows=4)
        row = layout.row(align=True)
        row.operator("midimotion.song_setup_scene", text="Fit Frames", icon="TIME")
        row.operator("midimotion.song_render_sound", text="Render Sound", icon="SPEAKER")
        if song.sound_path:
            layout.label(text="Sound: " + bpy.path.basename(song.sound_path), icon="SOUND")
        if song.warnings:
            col = layout.column(align=True)
            lines = song.warnings.split("\n")
            for line in lines[:3]:
                col.label(text=line, icon="ERROR")
            if len(lines) > 3:
                col.label(text="... %d more" % (len(lines) - 3))


CLASSES = (MIDIMOTION_UL_songs, MIDIMOTION_UL_song_tracks, MIDIMOTION_PT_songs)
