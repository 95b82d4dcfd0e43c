"""The add-on installs from its zip, registers, and unregisters cleanly."""

import addon_utils
import bpy


def test_addon_enabled_and_core_loads(mm):
    assert "midi_motion" in bpy.context.preferences.addons
    assert mm.__version__ == "0.1.0"
    assert hasattr(bpy.types, "MIDIMOTION_PT_main")


def test_disable_enable_round_trip():
    bpy.ops.preferences.addon_disable(module="midi_motion")
    assert not hasattr(bpy.types, "MIDIMOTION_PT_main")
    bpy.ops.preferences.addon_enable(module="midi_motion")
    assert hasattr(bpy.types, "MIDIMOTION_PT_main")
    loaded_default, loaded_state = addon_utils.check("midi_motion")
    assert loaded_state


def test_native_errors_are_python_exceptions(mm):
    import numpy as np
    import pytest

    with pytest.raises(mm.MidiMotionError) as info:
        mm._core.Take(fps=0.0, left=np.zeros((2, 3)), right=np.zeros((2, 3)))
    assert info.value.kind == "invalid_data"
    assert info.value.field == "fps"
