"""The example set panel: pieces and their takes in UI lists, per take its
duration, frame count and overlap with its music, the armature whose Action
becomes a take with its bone mapping (the one Generate uses), and manifest
export/load."""

import bpy

from ..midimotion import MidiMotionError
from .bone_map import draw_bone_map
from .main_panel import SidebarPanel

ORDER = 20


def _song_duration(context, piece):
    from ..blender import examples as bl_examples

    try:
        return bl_examples.song_duration_s(context.scene, piece)
    except MidiMotionError:  # a song that does not parse: shown as unknown
        return None


class MIDIMOTION_UL_example_pieces(bpy.types.UIList):
    bl_idname = "MIDIMOTION_UL_example_pieces"

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index=0):
        row = layout.row(align=True)
        row.prop(item, "name", text="", emboss=False, icon="SOUND")
        sub = row.row()
        sub.alignment = "RIGHT"
        sub.label(text="%d take%s" % (len(item.takes), "" if len(item.takes) == 1 else "s"))


class MIDIMOTION_UL_example_takes(bpy.types.UIList):
    bl_idname = "MIDIMOTION_UL_example_takes"

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index=0):
        from ..blender import examples as bl_examples

        row = layout.row(align=True)
        duration = _song_duration(context, data)
        overlaps = duration is not None and bl_examples.take_overlap_s(item, duration, trimmed=True) > 0
        row.prop(item, "name", text="", emboss=False, icon="ARMATURE_DATA" if overlaps else "ERROR")
        sub = row.row()
        sub.alignment = "RIGHT"
        sub.label(text="%.1f s" % item.duration_s)


class MIDIMOTION_PT_examples(SidebarPanel, bpy.types.Panel):
    bl_label = "Example Set"
    bl_idname = "MIDIMOTION_PT_examples"
    bl_parent_id = "MIDIMOTION_PT_main"
    bl_order = 20

    def draw(self, context):
        scene = context.scene
        ex = scene.midimotion_examples
        layout = self.layout
        layout.prop(ex, "fps")

        row = layout.row()
        row.template_list("MIDIMOTION_UL_example_pieces", "", ex, "pieces", ex, "piece_index", rows=3)
        col = row.column(align=True)
        col.operator("midimotion.example_piece_add", icon="ADD", text="")
        col.operator("midimotion.example_piece_remove", icon="REMOVE", text="")
        col.separator()
        col.operator("midimotion.example_piece_move", icon="TRIA_UP", text="").direction = "UP"
        col.operator("midimotion.example_piece_move", icon="TRIA_DOWN", text="").direction = "DOWN"

        if 0 <= ex.piece_index < len(ex.pieces):
            piece = ex.pieces[ex.piece_index]
            box = layout.box()
            box.prop(piece, "name")
            if hasattr(scene, "midimotion_songs"):
                box.prop_search(piece, "song", scene, "midimotion_songs", icon="FILE_SOUND")
            else:
                box.prop(piece, "song")
            box.prop(piece, "track")
            duration = _song_duration(context, piece)
            box.label(text="Music: %.2f s" % duration if duration is not None else "Music: song missing",
                      icon="NONE" if duration is not None else "ERROR")
            self._draw_takes(box, piece, duration)

        row = layout.row(align=True)
        row.operator("midimotion.examples_export", icon="EXPORT", text="Export JSON")
        row.operator("midimotion.examples_import", icon="IMPORT", text="Load JSON")

    @staticmethod
    def _draw_takes(layout, piece, duration):
        from ..blender import examples as bl_examples

        row = layout.row()
        row.template_list("MIDIMOTION_UL_example_takes", "", piece, "takes", piece, "take_index", rows=3)
        col = row.column(align=True)
        col.operator("midimotion.example_take_add_file", icon="FILE", text="")
        col.operator("midimotion.example_take_add_action", icon="ACTION", text="")
        col.operator("midimotion.example_take_remove", icon="REMOVE", text="")
        col.separator()
        col.operator("midimotion.example_take_move", icon="TRIA_UP", text="").direction = "UP"
        col.operator("midimotion.example_take_move", icon="TRIA_DOWN", text="").direction = "DOWN"
        if not 0 <= piece.take_index < len(piece.takes):
            return
        take = piece.takes[piece.take_index]
        col = layout.column(align=True)
        col.prop(take, "offset_s")
        col.prop(take, "trim_start_s")
        col.prop(take, "trim_end_s")
        layout.row().prop(take, "hands", expand=True)
        info = layout.column(align=True)
        info.label(text="%d frames at %g fps, %.2f s" % (take.frames, take.fps, take.duration_s))
        if duration is not None:
            raw = bl_examples.take_overlap_s(take, duration)
            trimmed = bl_examples.take_overlap_s(take, duration, trimmed=True)
            info.label(text="Overlaps music %.2f s (%.2f s after trims)" % (raw, trimmed),
                       icon="CHECKMARK" if trimmed > 0 else "ERROR")
        if take.source:
            info.label(text="From %s" % take.source)
        layout.operator("midimotion.example_take_show_paths", icon="CURVE_PATH")


class MIDIMOTION_PT_example_bones(SidebarPanel, bpy.types.Panel):
    bl_label = "Bone Mapping"
    bl_idname = "MIDIMOTION_PT_example_bones"
    bl_parent_id = "MIDIMOTION_PT_examples"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        from ..blender import examples as bl_examples

        self.layout.prop(context.scene.midimotion_examples, "armature")
        draw_bone_map(self.layout, bl_examples.take_armature(context), units=True)


CLASSES = (MIDIMOTION_UL_example_pieces, MIDIMOTION_UL_example_takes, MIDIMOTION_PT_examples,
           MIDIMOTION_PT_example_bones)
