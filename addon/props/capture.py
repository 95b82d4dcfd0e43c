"""Settings of the Capture panel (``scene.midimotion_capture``): which tracker
(or raw recording, or the fake performer), the count-in and the take's frame
rate. The live device itself is a runtime object (see blender/capture.py),
never stored in the .blend."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty

from . import properties_on

SOURCE_ITEMS = (
    ("fake", "Fake Performer", "A synthetic performer, no hardware needed (hands on the shoulders for 1 s, "
                               "arms at rest for 1 s, then dancing)"),
    ("hydra", "Razer Hydra", "Razer Hydra / Sixense magnetic tracker over USB (hidapi)"),
    ("isotrak2", "Polhemus Isotrak II", "Polhemus Isotrak II on a serial port"),
    ("fastrak", "Polhemus Fastrak", "Polhemus Fastrak on a serial port"),
    ("replay", "Raw Recording", "Play a raw tracker recording back as if live"),
)
LAYOUT_ITEMS = (
    ("hydra", "Hydra records", "The fake sends Razer Hydra reports (with frame counters)"),
    ("isotrak2", "Isotrak II records", "The fake sends Isotrak II binary records"),
    ("fastrak", "Fastrak records", "The fake sends Fastrak binary records"),
)
HAND_ITEMS = (
    ("both", "Both", "Train on both hands"),
    ("left", "Left", "Train on the left hand only"),
    ("right", "Right", "Train on the right hand only"),
)


class MIDIMOTION_PG_capture(bpy.types.PropertyGroup):
    source: EnumProperty(name="Source", items=SOURCE_ITEMS, default="fake",
                         description="Where the hand positions come from")
    device_path: StringProperty(name="Device", default="",
                                description="hidraw path of a Hydra (empty: the first one found) or the serial "
                                            "port of a Polhemus, e.g. /dev/ttyUSB0")
    raw_path: StringProperty(name="Recording", subtype="FILE_PATH", default="",
                             description="Raw tracker recording (.mmraw) to replay")
    baud: IntProperty(name="Baud", default=115200, min=9600, max=115200,
                      description="Serial speed set by the Polhemus unit's switches")
    fake_layout: EnumProperty(name="Records", items=LAYOUT_ITEMS, default="hydra")
    fake_rate: FloatProperty(name="Rate (Hz)", default=240.0, min=1.0, max=1000.0,
                             description="Records per second per sensor of the fake performer")
    count_in_s: FloatProperty(name="Count-in (s)", default=3.0, min=0.0, max=30.0,
                              description="Seconds between pressing Record and the music starting")
    fps: FloatProperty(name="Take Frame Rate", default=60.0, min=1.0, max=1000.0,
                       description="Frames per second of the recorded take")
    hands: EnumProperty(name="Hands", items=HAND_ITEMS, default="both")
    shoulder_height: FloatProperty(name="Shoulder Height", default=1.45, min=0.0, unit="LENGTH",
                                   description="Height of the live view's shoulders above the origin")
    save_raw: BoolProperty(name="Save Raw Recordings", default=True,
                           description="Keep every byte the tracker sent beside the .blend (folder 'capture'), "
                                       "so takes can be decoded again later")


CLASSES = (MIDIMOTION_PG_capture,)


register, unregister = properties_on(
    bpy.types.Scene, midimotion_capture=bpy.props.PointerProperty(type=MIDIMOTION_PG_capture))
