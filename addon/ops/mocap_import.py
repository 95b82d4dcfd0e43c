"""File > Import > Acclaim ASF/AMC and File > Import > BVH (MIDI Motion).

Both read the file with the native core, build an armature from its rest
pose and write each clip as an Action with bulk F-curve writes (Blender has
no ASF/AMC importer; its bundled BVH importer inserts keys one at a time).
The operators are thin; the work is in ``blender/armature_io.py``."""

import glob
import os

import bpy
from bpy.props import BoolProperty, CollectionProperty, FloatProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from ..blender import armature_io
from ..blender.core import midimotion, report_errors, scene_fps
from ..midimotion.errors import make_error


def find_asf(amc_path):
    """The ASF skeleton of an AMC clip in the same folder: CMU's naming
    subject_trial.amc -> subject.asf, with any common prefix ('05_02.amc' ->
    '05.asf', 'cmu_60_10.amc' -> 'cmu_60.asf'), the clip's own name, or the
    folder's only ASF."""
    folder, base = os.path.split(os.path.abspath(amc_path))
    stem = os.path.splitext(base)[0]
    candidates = [stem.rsplit("_", 1)[0] + ".asf", stem.split("_")[0] + ".asf", stem + ".asf"]
    for name in candidates:
        for found in (name, name.upper()):
            path = os.path.join(folder, found)
            if os.path.isfile(path):
                return path
    every = sorted(glob.glob(os.path.join(glob.escape(folder), "*.asf")) +
                   glob.glob(os.path.join(glob.escape(folder), "*.ASF")))
    if len(every) == 1:
        return every[0]
    raise make_error("no ASF skeleton found for '%s': select the .asf together with the .amc files"
                     % base, kind="invalid_argument", path=amc_path)


def _rate_note(scene, before, clip_fps):
    """What the import did to the scene's frame rate, for the report."""
    after = scene_fps(scene)
    if abs(after - before) > 1e-9:
        return ("the scene's frame rate was changed from %g to %g fps to match the clip (untick Set Scene Frame "
                "Rate to keep it)" % (before, after))
    if abs(after - clip_fps) > 1e-9:
        return "the scene stays at %g fps; the %g fps clip is spaced to play in real time" % (after, clip_fps)
    return "the scene and the clip both run at %g fps" % after


def _chosen(operator):
    names = [f.name for f in operator.files if f.name]
    if names:
        return [os.path.join(operator.directory, n) for n in names]
    return [operator.filepath] if operator.filepath else []


class MIDIMOTION_OT_import_asf_amc(bpy.types.Operator, ImportHelper):
    """Import an Acclaim skeleton (.asf) as an armature and its motions (.amc) as Actions"""
    bl_idname = "midimotion.import_asf_amc"
    bl_label = "Import Acclaim ASF/AMC"
    bl_options = {"REGISTER", "UNDO", "PRESET"}

    filename_ext = ".amc"
    filter_glob: StringProperty(default="*.asf;*.amc", options={"HIDDEN"})
    files: CollectionProperty(type=bpy.types.OperatorFileListElement, options={"HIDDEN", "SKIP_SAVE"})
    directory: StringProperty(subtype="DIR_PATH", options={"HIDDEN", "SKIP_SAVE"})
    fps: FloatProperty(name="Capture Rate", default=120.0, min=1.0, max=10000.0,
                       description="Frames per second the AMC files were captured at (CMU: 120)")
    set_scene_fps: BoolProperty(name="Set Scene Frame Rate", default=True,
                                description="Run the scene at the capture rate (one key per frame); otherwise "
                                            "keys are spaced to play in real time at the scene's rate")

    @report_errors
    def execute(self, context):
        paths = _chosen(self)
        asfs = [p for p in paths if p.lower().endswith(".asf")]
        amcs = [p for p in paths if p.lower().endswith(".amc")]
        if len(asfs) > 1:
            raise make_error("select one .asf skeleton (got %d)" % len(asfs), kind="invalid_argument")
        if not asfs and not amcs:
            raise make_error("select an .asf skeleton and/or .amc motions", kind="invalid_argument")
        asf_path = asfs[0] if asfs else find_asf(amcs[0])
        io = midimotion._core.io
        asf = io.read_asf(asf_path)
        clips = [io.read_amc(p, asf, fps=self.fps) for p in amcs]
        name = os.path.splitext(os.path.basename(asf_path))[0]
        if not clips:
            # A skeleton alone: an armature at rest (a clip of its rest pose would need frames).
            rest = io.armature_rest(asf.skeleton)
            armature_io.build_armature(context, name, rest)
            self.report({"INFO"}, "Imported skeleton '%s' (%d bones)" % (name, len(rest.names)))
            return {"FINISHED"}
        actions = [os.path.splitext(os.path.basename(p))[0] for p in amcs]
        before = scene_fps(context.scene)
        obj, _channels, keys, seconds = armature_io.import_clip(context, clips[0], name, actions, clips,
                                                                 set_scene_fps=self.set_scene_fps)
        self.report({"INFO"}, "Imported '%s': %d bones, %d clip(s), %d keys (%.2f M keys/s); %s" % (
            obj.name, len(obj.data.bones), len(clips), keys, keys / max(seconds, 1e-9) / 1e6,
            _rate_note(context.scene, before, clips[0].fps)))
        return {"FINISHED"}


class MIDIMOTION_OT_import_bvh(bpy.types.Operator, ImportHelper):
    """Import a BVH clip as an armature and an Action, with bulk key writes"""
    bl_idname = "midimotion.import_bvh"
    bl_label = "Import BVH (MIDI Motion)"
    bl_options = {"REGISTER", "UNDO", "PRESET"}

    filename_ext = ".bvh"
    filter_glob: StringProperty(default="*.bvh", options={"HIDDEN"})
    metres_per_unit: FloatProperty(name="Metres per Unit", default=0.0, min=0.0, precision=4,
                                   description="Length of one file unit in metres (0: detect from the figure's height)")
    set_scene_fps: BoolProperty(name="Set Scene Frame Rate", default=True,
                                description="Run the scene at the clip's rate (one key per frame)")

    @report_errors
    def execute(self, context):
        clip = midimotion._core.io.read_bvh(self.filepath, metres_per_unit=self.metres_per_unit)
        name = os.path.splitext(os.path.basename(self.filepath))[0]
        before = scene_fps(context.scene)
        obj, _channels, keys, seconds = armature_io.import_clip(context, clip, name, [name],
                                                                 set_scene_fps=self.set_scene_fps)
        self.report({"INFO"}, "Imported '%s': %d bones, %d frames, %d keys (%.2f M keys/s); %s" % (
            obj.name, len(obj.data.bones), clip.frames, keys, keys / max(seconds, 1e-9) / 1e6,
            _rate_note(context.scene, before, clip.fps)))
        return {"FINISHED"}


def _menu(self, context):
    self.layout.operator(MIDIMOTION_OT_import_asf_amc.bl_idname, text="Acclaim ASF/AMC (.asf/.amc)")
    self.layout.operator(MIDIMOTION_OT_import_bvh.bl_idname, text="BVH (MIDI Motion) (.bvh)")


CLASSES = (MIDIMOTION_OT_import_asf_amc, MIDIMOTION_OT_import_bvh)


def register():
    bpy.types.TOPBAR_MT_file_import.append(_menu)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(_menu)
