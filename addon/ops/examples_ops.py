"""Operators that edit the scene's example set (``scene.midimotion_examples``):
pieces and takes added, removed and moved; takes from CSV/BVH files or from
an armature's Action (its bones from the armature's bone mapping, detected
by ``bone_map_ops.py``); hand paths in the viewport;
JSON manifests exported and loaded. Each is thin: the work is in
``blender/examples.py`` and ``blender/armature_io.py``."""

import os

import bpy
from bpy.props import CollectionProperty, EnumProperty, FloatProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from ..blender import examples as bl_examples
from ..blender.core import report_errors
from ..props.examples import HAND_ITEMS
from .poll import poll_message


def _examples(context):
    return context.scene.midimotion_examples


def _active_piece(context):
    ex = _examples(context)
    if 0 <= ex.piece_index < len(ex.pieces):
        return ex.pieces[ex.piece_index]
    return None


def _active_take(context):
    piece = _active_piece(context)
    if piece is not None and 0 <= piece.take_index < len(piece.takes):
        return piece.takes[piece.take_index]
    return None


def _remove(collection, index):
    """Removes item ``index``; returns the index of the item then active."""
    collection.remove(index)
    return min(index, max(0, len(collection) - 1))


def _move(collection, index, direction):
    target = index + (-1 if direction == "UP" else 1)
    if 0 <= index < len(collection) and 0 <= target < len(collection):
        collection.move(index, target)
        return target
    return index


_DIRECTIONS = (("UP", "Up", ""), ("DOWN", "Down", ""))


class MIDIMOTION_OT_example_piece_add(bpy.types.Operator):
    """Add a piece: the active song and its active track"""
    bl_idname = "midimotion.example_piece_add"
    bl_label = "Add Piece"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        songs = getattr(context.scene, "midimotion_songs", None)
        if songs is None or not len(songs):
            return poll_message(cls, "Import a MIDI song first (File > Import > MIDI)")
        return True

    @report_errors
    def execute(self, context):
        song, track = bl_examples.active_song_track(context.scene)
        piece = bl_examples.add_piece(context.scene, "%s track %d" % (song.name, track), song.name, track)
        self.report({"INFO"}, "Added piece '%s'" % piece.name)
        return {"FINISHED"}


class MIDIMOTION_OT_example_piece_remove(bpy.types.Operator):
    """Remove the active piece and its takes"""
    bl_idname = "midimotion.example_piece_remove"
    bl_label = "Remove Piece"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return _active_piece(context) is not None or poll_message(cls, "No piece is selected")

    def execute(self, context):
        ex = _examples(context)
        ex.piece_index = _remove(ex.pieces, ex.piece_index)
        return {"FINISHED"}


class MIDIMOTION_OT_example_piece_move(bpy.types.Operator):
    """Move the active piece up or down the list"""
    bl_idname = "midimotion.example_piece_move"
    bl_label = "Move Piece"
    bl_options = {"REGISTER", "UNDO"}

    direction: EnumProperty(items=_DIRECTIONS)

    @classmethod
    def poll(cls, context):
        return _active_piece(context) is not None or poll_message(cls, "No piece is selected")

    def execute(self, context):
        ex = _examples(context)
        ex.piece_index = _move(ex.pieces, ex.piece_index, self.direction)
        return {"FINISHED"}


class MIDIMOTION_OT_example_take_add_file(bpy.types.Operator, ImportHelper):
    """Add takes to the active piece from CSV take files (or BVH clips, joints auto-detected)"""
    bl_idname = "midimotion.example_take_add_file"
    bl_label = "Add Take from File"
    bl_options = {"REGISTER", "UNDO"}

    filter_glob: StringProperty(default="*.csv;*.bvh", options={"HIDDEN"})
    files: CollectionProperty(type=bpy.types.OperatorFileListElement, options={"HIDDEN", "SKIP_SAVE"})
    directory: StringProperty(subtype="DIR_PATH", options={"HIDDEN", "SKIP_SAVE"})
    offset_s: FloatProperty(name="Sync Offset (s)", default=0.0,
                            description="Time in the take at which the music starts")
    hands: EnumProperty(name="Hands", items=HAND_ITEMS, default="both")

    @classmethod
    def poll(cls, context):
        return _active_piece(context) is not None or poll_message(cls, "Add a piece first")

    @report_errors
    def execute(self, context):
        paths = bl_examples.selected_paths(self.filepath, self.directory, self.files)
        added = bl_examples.add_takes_from_files(context.scene, _examples(context).piece_index, paths,
                                                 self.offset_s, self.hands)
        self.report({"INFO"}, "Added %d take(s): %s" % (len(added), ", ".join(t.name for t in added)))
        return {"FINISHED"}


class MIDIMOTION_OT_example_take_add_action(bpy.types.Operator):
    """Add a take to the active piece from the armature's Action (hands read from the evaluated poses, bones from the armature's bone mapping below)"""
    bl_idname = "midimotion.example_take_add_action"
    bl_label = "Add Take from Action"
    bl_options = {"REGISTER", "UNDO"}

    offset_s: FloatProperty(name="Sync Offset (s)", default=0.0,
                            description="Time in the take at which the music starts")
    hands: EnumProperty(name="Hands", items=HAND_ITEMS, default="both")

    @classmethod
    def poll(cls, context):
        if _active_piece(context) is None:
            return poll_message(cls, "Add a piece first")
        obj = bl_examples.take_armature(context)
        if obj is None:
            return poll_message(cls, "Choose the Example Set's armature (Bone Mapping) or make one active")
        if obj.animation_data is None or obj.animation_data.action is None:
            return poll_message(cls, "The armature has no Action")
        return True

    @report_errors
    def execute(self, context):
        from ..blender import armature_io

        obj = bl_examples.take_armature(context)
        take = armature_io.take_from_action(context.scene, obj)
        action = obj.animation_data.action
        pg = bl_examples.add_take(context.scene, _examples(context).piece_index, take,
                                  source="action:%s/%s" % (obj.name, action.name), offset_s=self.offset_s,
                                  hands=self.hands, name=action.name)
        self.report({"INFO"}, "Added take '%s': %d frames at %g fps" % (pg.name, pg.frames, pg.fps))
        return {"FINISHED"}


class MIDIMOTION_OT_example_take_remove(bpy.types.Operator):
    """Remove the active take"""
    bl_idname = "midimotion.example_take_remove"
    bl_label = "Remove Take"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return _active_take(context) is not None or poll_message(cls, "No take is selected")

    def execute(self, context):
        piece = _active_piece(context)
        piece.take_index = _remove(piece.takes, piece.take_index)
        return {"FINISHED"}


class MIDIMOTION_OT_example_take_move(bpy.types.Operator):
    """Move the active take up or down the list"""
    bl_idname = "midimotion.example_take_move"
    bl_label = "Move Take"
    bl_options = {"REGISTER", "UNDO"}

    direction: EnumProperty(items=_DIRECTIONS)

    @classmethod
    def poll(cls, context):
        return _active_take(context) is not None or poll_message(cls, "No take is selected")

    def execute(self, context):
        piece = _active_piece(context)
        piece.take_index = _move(piece.takes, piece.take_index, self.direction)
        return {"FINISHED"}


class MIDIMOTION_OT_example_take_show_paths(bpy.types.Operator):
    """Show the active take's two hand paths as curves in the viewport (at the 3D cursor, body frame y-up turned to Blender's z-up)"""
    bl_idname = "midimotion.example_take_show_paths"
    bl_label = "Show Hand Paths"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return _active_take(context) is not None or poll_message(cls, "No take is selected")

    @report_errors
    def execute(self, context):
        piece = _active_piece(context)
        root = bl_examples.show_hand_paths(context.scene, piece, _active_take(context),
                                           location=tuple(context.scene.cursor.location))
        self.report({"INFO"}, "Hand paths in '%s'" % root.name)
        return {"FINISHED"}


class MIDIMOTION_OT_examples_export(bpy.types.Operator, ExportHelper):
    """Export the example set as a JSON manifest, with its takes as CSV files and its songs as MIDI files beside it"""
    bl_idname = "midimotion.examples_export"
    bl_label = "Export Example Set"
    bl_options = {"REGISTER"}

    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        return len(_examples(context).pieces) > 0 or poll_message(cls, "The example set has no pieces")

    @report_errors
    def execute(self, context):
        written = bl_examples.export_manifest(context.scene, self.filepath)
        self.report({"INFO"}, "Wrote %s: %d pieces, %d takes" % (
            os.path.basename(self.filepath), len(written.pieces), sum(len(p.takes) for p in written.pieces)))
        return {"FINISHED"}


class MIDIMOTION_OT_examples_import(bpy.types.Operator, ImportHelper):
    """Load an example set from a JSON manifest (its songs are imported, its takes stored in the .blend)"""
    bl_idname = "midimotion.examples_import"
    bl_label = "Load Example Set"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={"HIDDEN"})
    mode: EnumProperty(name="Mode", items=(("REPLACE", "Replace", "Replace the scene's example set"),
                                           ("APPEND", "Append", "Add the pieces to the scene's set")),
                       default="REPLACE")

    @report_errors
    def execute(self, context):
        loaded = bl_examples.import_manifest(context.scene, self.filepath, replace=self.mode == "REPLACE")
        self.report({"INFO"}, "Loaded %d pieces, %d takes" % (len(loaded.pieces),
                                                            sum(len(p.takes) for p in loaded.pieces)))
        return {"FINISHED"}


CLASSES = (
    MIDIMOTION_OT_example_piece_add, MIDIMOTION_OT_example_piece_remove, MIDIMOTION_OT_example_piece_move,
    MIDIMOTION_OT_example_take_add_file, MIDIMOTION_OT_example_take_add_action,
    MIDIMOTION_OT_example_take_remove, MIDIMOTION_OT_example_take_move,
    MIDIMOTION_OT_example_take_show_paths, MIDIMOTION_OT_examples_export, MIDIMOTION_OT_examples_import,
)
