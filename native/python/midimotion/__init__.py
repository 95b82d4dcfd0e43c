"""MIDI Motion: learn how a performer moves their arms to music, then dance to new music.

This package is the Python face of the native core. The compiled part is
``midimotion._core`` (one submodule per native module: io, music, motion,
learn, generate, capture); the pure-Python modules here orchestrate it
(example sets, the training and generation pipelines, the command line).
Nothing here imports Blender: the add-on builds on this package.
"""

from . import _core
from ._core import MidiMotionError

__version__ = _core.__version__

__all__ = ["MidiMotionError", "__version__"]
