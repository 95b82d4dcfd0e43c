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


def test_the_pose_maps_material_is_made_without_deprecated_calls():
    """5.0 deprecates Material.use_nodes (a new material has its tree); the
    pose map's emission material is built on every version without a
    deprecation warning, and shows the map's colours."""
    import importlib
    import warnings

    from blender_version import ADDON

    posemap = importlib.import_module(ADDON + ".blender.posemap")
    old = bpy.data.materials.get("MIDI Motion Pose Map")
    if old is not None:
        bpy.data.materials.remove(old)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mat = posemap._material()
    assert not [w for w in caught if issubclass(w.category, DeprecationWarning)], [str(w.message) for w in caught]
    nodes = mat.node_tree.nodes
    colour = next(n for n in nodes if n.bl_idname == "ShaderNodeVertexColor")
    assert colour.layer_name == "pose_map"
    out = next(n for n in nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    assert out.inputs["Surface"].links[0].from_node.bl_idname == "ShaderNodeEmission"
