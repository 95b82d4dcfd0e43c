"""Differences of the Blender versions that no other test reaches, through
what the user sees (addon/blender/compat.py lists each and its guard)."""

import types

import bpy

from blender_version import VERSION


class _Layout:
    """Records a panel's layout calls; has only the methods this Blender's
    UILayout has, so a panel meets the API of the version it runs in."""

    def __init__(self, calls):
        self.calls = calls

    def __getattr__(self, name):
        if name not in bpy.types.UILayout.bl_rna.functions:
            raise AttributeError(name)

        def call(*args, **kwargs):
            self.calls.append((name, args, kwargs))
            return _Layout(self.calls)

        return call


def test_train_progress_is_a_bar_from_4_0_and_a_disabled_slider_before():
    scene = bpy.context.scene
    settings = scene.midimotion_train
    settings.running, settings.progress = True, 0.25
    calls = []
    bpy.types.MIDIMOTION_PT_train.draw(types.SimpleNamespace(layout=_Layout(calls)), bpy.context)
    bars = [kw for name, _a, kw in calls if name == "progress"]
    sliders = [(a, kw) for name, a, kw in calls if name == "prop" and a[1:] == ("progress",)]
    if VERSION >= (4, 0, 0):
        assert bars == [dict(factor=0.25, type="BAR", text="Training 25% (Esc cancels)")] and sliders == []
    else:
        assert bars == [] and len(sliders) == 1 and sliders[0][1]["slider"]
    assert not any(name == "operator" and a[:1] == ("midimotion.train",) for name, a, _kw in calls)
