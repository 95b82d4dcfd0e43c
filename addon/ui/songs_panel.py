"""Sidebar panel: the scene's songs and their tracks (tick the track(s) to dance to)."""

import bpy

from .main_panel import SidebarPanel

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
        # Two short labels fit the default sidebar; the active track's
        # instrument and range are shown below the list.
        row.label(text="%d %s" % (item.index, item.name))
        row.label(text="%d notes" % item.note_count if item.note_count else "no notes")


class MIDIMOTION_PT_songs(SidebarPanel, bpy.types.Panel):
    bl_label = "Songs"
    bl_idname = "MIDIMOTION_PT_songs"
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
        from .main_panel import draw_wrapped

        draw_wrapped(layout, context, "%s: %d tracks, %d notes, %.1f s, %d tempo changes" % (
            song.name, len(song.tracks), song.note_count, song.duration_s, song.tempo_count))
        layout.template_list("MIDIMOTION_UL_song_tracks", "", song, "tracks", song, "track_index", rows=4)
        if 0 <= song.track_index < len(song.tracks):
            t = song.tracks[song.track_index]
            if t.note_count:
                draw_wrapped(layout, context, "Track %d %s: %s, pitches %d-%d, channels %s" % (
                    t.index, t.name, t.instrument, t.pitch_min, t.pitch_max, t.channels))
        draw_wrapped(layout, context, "Ticked: the track Generate dances to when its Track is Auto (-1)", "INFO")
        row = layout.row(align=True)
        row.operator("midimotion.song_setup_scene", text="Fit Frames", icon="TIME")
        row.operator("midimotion.song_render_sound", text="Render Sound", icon="SPEAKER")
        if song.sound_path:
            layout.label(text="Sound: " + bpy.path.basename(song.sound_path), icon="SOUND")
        if song.warnings:
            col = layout.column(align=True)
            lines = song.warnings.split("\n")
            for line in lines[:3]:
                draw_wrapped(col, context, line, "ERROR")
            if len(lines) > 3:
                col.label(text="... %d more" % (len(lines) - 3))


CLASSES = (MIDIMOTION_UL_songs, MIDIMOTION_UL_song_tracks, MIDIMOTION_PT_songs)
