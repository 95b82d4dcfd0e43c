"""Settings of the Record MIDI panel (``scene.midimotion_midi_record``): which
MIDI input (an ALSA sequencer port, the fake keyboard or a raw MIDI
recording), the Action to play against, the count-in and the tempo written
to the file. The input itself is a runtime object (see
blender/midi_record.py), never stored in the .blend."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, PointerProperty, StringProperty

from ..blender import compat
from . import properties_on

SOURCE_ITEMS = (
    ("alsa", "MIDI Keyboard", "A MIDI input port of the ALSA sequencer (Linux)"),
    ("fake", "Fake Keyboard", "A scripted performance, no hardware needed (for trying the panel out)"),
    ("replay", "Raw MIDI Recording", "Play a raw MIDI recording (.mmraw) back as if live"),
)

# ALSA ports found by the panel's Refresh (enum items must outlive the call
# that returns them, so they are kept here).
PORT_ITEMS = [("", "First Input Port", "The first readable port of the ALSA sequencer")]


def _port_items(self, context):
    return PORT_ITEMS


def set_ports(devices):
    """Replaces the port list with enumerated devices ({'path', 'name'} dicts)."""
    PORT_ITEMS[:] = [PORT_ITEMS[0]] + [(d["path"], "%s (%s)" % (d["name"], d["path"]), d["name"])
                                       for d in devices]


class MIDIMOTION_PG_midi_record(bpy.types.PropertyGroup):
    source: EnumProperty(name="Input", items=SOURCE_ITEMS, default="alsa",
                         description="Where the MIDI comes from")
    port: EnumProperty(name="Port", items=_port_items,
                       description="ALSA sequencer input port (Refresh lists what is connected)")
    raw_path: StringProperty(name="Recording", subtype="FILE_PATH", default="",
                             options=compat.BLEND_RELATIVE_PATH_OPTIONS,
                             description="Raw MIDI recording (.mmraw) to replay")
    action: PointerProperty(name="Action", type=bpy.types.Action,
                            description="The motion to play against; it becomes the take of the new piece "
                                        "(played on the Example Set's armature, or the active one)")
    count_in_s: FloatProperty(name="Count-in (s)", default=2.0, min=0.0, max=30.0,
                              description="Seconds between pressing Record and playback starting")
    bpm: FloatProperty(name="Tempo (BPM)", default=120.0, min=1.0, max=1000.0,
                       description="Tempo written to the MIDI file (notes keep their exact times)")
    render_sound: BoolProperty(name="Render Sound", default=True,
                               description="Render the recorded song with fluidsynth and add its sound strip")
    save_raw: BoolProperty(name="Save Raw Recording", default=False,
                           description="Keep every MIDI byte with its arrival time beside the .blend "
                                       "(folder 'midi_recorded')")
    status: StringProperty(name="Status", default="", description="What the last take did")


CLASSES = (MIDIMOTION_PG_midi_record,)


register, unregister = properties_on(
    bpy.types.Scene, midimotion_midi_record=PointerProperty(type=MIDIMOTION_PG_midi_record))
