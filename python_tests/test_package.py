"""The built package imports with Debian's Python and its CLI answers."""

import numpy as np
import pytest

import midimotion


def test_version_and_error_type():
    assert midimotion.__version__ == "0.1.0"
    assert issubclass(midimotion.MidiMotionError, ValueError)


def test_take_round_trips_arrays():
    left = np.arange(12, dtype=float).reshape(4, 3)
    right = -left
    take = midimotion._core.Take(fps=30.0, left=left, right=right, left_arm_length=0.6)
    assert take.frames == 4
    assert take.duration_s == pytest.approx(4 / 30.0)
    np.testing.assert_array_equal(take.right, right)


def test_note_arrays_validate():
    with pytest.raises(midimotion.MidiMotionError) as info:
        midimotion._core.NoteArrays([0.0], [1.0], [200], [64])
    assert "notes[0]" in info.value.field


def test_cli_version(cli):
    out = cli("--version").stdout
    assert "midimotion 0.1.0" in out
