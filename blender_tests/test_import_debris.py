"""An import that fails changes nothing in the scene: no armature, object or
Action is left behind and the scene's frame rate and range stay as they were,
whether the file is refused by the reader or the failure comes after the
armature was built."""

import importlib

import bpy
import pytest

from addon_install import ADDON

BVH_HEAD = ("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
            " JOINT Spine\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
            "  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\n")


def _scene_state():
    scene = bpy.context.scene
    return (len(bpy.data.objects), len(bpy.data.armatures), len(bpy.data.actions), scene.render.fps,
            scene.render.fps_base, scene.frame_end)


def test_bvh_with_a_frame_time_beyond_the_policy_leaves_nothing(mm, tmp_path):
    path = tmp_path / "tiny_frame_time.bvh"
    path.write_text(BVH_HEAD + "Frames: 2\nFrame Time: 1e-300\n0 0 0 0 0 0\n0 0 0 0 0 0\n")
    before = _scene_state()
    with pytest.raises(RuntimeError) as info:
        bpy.ops.midimotion.import_bvh(filepath=str(path))
    assert "tiny_frame_time.bvh" in str(info.value) and "Frame Time" in str(info.value)
    assert _scene_state() == before


def test_a_failure_after_the_armature_is_built_removes_it(mm, tmp_path, monkeypatch):
    path = tmp_path / "good.bvh"
    path.write_text(BVH_HEAD + "Frames: 3\nFrame Time: 0.04\n" + "0 0 0 10 20 30\n" * 3)
    armature_io = importlib.import_module(ADDON + ".blender.armature_io")
    real = armature_io.write_clip_action
    calls = []

    def failing(obj, clip, *args, **kwargs):
        calls.append(real(obj, clip, *args, **kwargs))  # an Action now exists
        raise mm.MidiMotionError("simulated failure while writing keys")

    monkeypatch.setattr(armature_io, "write_clip_action", failing)
    bpy.context.scene.render.fps = 30
    before = _scene_state()
    with pytest.raises(RuntimeError) as info:
        bpy.ops.midimotion.import_bvh(filepath=str(path))
    assert "simulated failure" in str(info.value)
    assert calls, "the failure did not come after the armature and its Action were made"
    assert _scene_state() == before
    monkeypatch.setattr(armature_io, "write_clip_action", real)
    assert bpy.ops.midimotion.import_bvh(filepath=str(path)) == {"FINISHED"}
    assert bpy.context.scene.render.fps == 25
