"""The example set stored in the .blend: ``scene.midimotion_examples``.

Pieces pair a song of ``scene.midimotion_songs`` (by name) and a track index
with the takes danced to it. Each take keeps its samples in the .blend (see
``MIDIMOTION_PG_example_take.samples``), so a saved file carries the whole set
without the files it was made from. ``blender/examples.py`` moves data
between these groups and ``midimotion.examples.ExampleSet``. Which bones a
take is read from is the armature's own bone mapping (``props/bone_map.py``),
the one Generate uses.
"""

import bpy
from bpy.props import (CollectionProperty, EnumProperty, FloatProperty, IntProperty,
                       PointerProperty, StringProperty)

from . import properties_on

ORDER = 20

HAND_ITEMS = (
    ("both", "Both", "Both hands are examples"),
    ("left", "Left", "Only the left hand is an example"),
    ("right", "Right", "Only the right hand is an example"),
)



def _take_duration(self):
    return self.frames / self.fps if self.fps > 0 else 0.0


class MIDIMOTION_PG_example_take(bpy.types.PropertyGroup):
    # name (StringProperty) comes with PropertyGroup.
    source: StringProperty(name="Source", description="Where the take came from (file or action)")
    offset_s: FloatProperty(
        name="Sync Offset (s)", default=0.0, precision=3, step=1,
        description="Time in the take (seconds) at which the music starts: music time = take time - offset")
    trim_start_s: FloatProperty(
        name="Trim Start (s)", default=3.0, min=0.0, precision=2,
        description="Seconds at the start of the take left out of training")
    trim_end_s: FloatProperty(
        name="Trim End (s)", default=2.0, min=0.0, precision=2,
        description="Seconds at the end of the take left out of training")
    hands: EnumProperty(name="Hands", items=HAND_ITEMS, default="both",
                        description="Which hands of this take are examples")
    fps: FloatProperty(name="Frame Rate", default=60.0, min=0.0, description="Frames per second of the samples")
    frames: IntProperty(name="Frames", default=0, min=0, description="Number of frames stored")
    start_s: FloatProperty(name="Start (s)", default=0.0,
                           description="Time of the first frame on the take's own clock")
    duration_s: FloatProperty(name="Duration (s)", get=_take_duration, description="Frames / frame rate")
    left_arm_length: FloatProperty(name="Left Arm (m)", default=0.0, min=0.0, unit="LENGTH")
    right_arm_length: FloatProperty(name="Right Arm (m)", default=0.0, min=0.0, unit="LENGTH")
    # The samples: float64 little-endian, a header (fps, start_s, left and right
    # arm lengths: the exact values, the props above are float32 for display),
    # then the left hand N x 3 and the right hand N x 3, metres in the body
    # frame, as base64 text (a string survives save, reload and undo, and costs
    # one bulk conversion each way).
    samples: StringProperty(name="Samples", options={"HIDDEN"})
    # Manifest keys this version does not know, kept as JSON for the round trip.
    extra_json: StringProperty(name="Extra", default="{}", options={"HIDDEN"})


class MIDIMOTION_PG_example_piece(bpy.types.PropertyGroup):
    song: StringProperty(name="Song", description="Name of a song in the scene's MIDI Motion songs")
    track: IntProperty(name="Track", default=0, min=0,
                       description="Track index of the song (as 'midimotion midi' lists them)")
    takes: CollectionProperty(type=MIDIMOTION_PG_example_take)
    take_index: IntProperty(name="Take", default=0, min=0)
    extra_json: StringProperty(name="Extra", default="{}", options={"HIDDEN"})


def _is_armature(self, obj):
    return obj is not None and obj.type == "ARMATURE"


class MIDIMOTION_PG_examples(bpy.types.PropertyGroup):
    pieces: CollectionProperty(type=MIDIMOTION_PG_example_piece)
    piece_index: IntProperty(name="Piece", default=0, min=0)
    fps: FloatProperty(name="Training Frame Rate", default=60.0, min=1.0, max=1000.0,
                       description="Frames per second the takes are sampled at for training")
    armature: PointerProperty(name="Armature", type=bpy.types.Object, poll=_is_armature,
                              description="Armature whose Action becomes a take (empty: the active object); "
                                          "its bones are read through the armature's bone mapping")
    extra_json: StringProperty(name="Extra", default="{}", options={"HIDDEN"})


CLASSES = (MIDIMOTION_PG_example_take, MIDIMOTION_PG_example_piece, MIDIMOTION_PG_examples)


register, unregister = properties_on(
    bpy.types.Scene, midimotion_examples=PointerProperty(type=MIDIMOTION_PG_examples))
