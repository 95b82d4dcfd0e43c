"""Settings of the Live Dance panel (``scene.midimotion_live``): the model, the
speed and seed of the dance, and what is kept when it stops. The MIDI input,
the tempo of the kept notes and their sound are Record MIDI's
(``scene.midimotion_midi_record``), which the panel shows too; the dance
itself is a runtime object (see blender/live.py), never stored in the .blend."""

import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty, PointerProperty, StringProperty

from . import properties_on
from .generate import SPEEDS

ORDER = 66


class MIDIMOTION_PG_live(bpy.types.PropertyGroup):
    model: StringProperty(name="Model", description="Trained model (of this scene's models) to dance with; one "
                                                    "trained with the Causal (Live) method follows its performer best")
    speed: EnumProperty(name="Speed", items=SPEEDS, default="fast",
                        description="How many of the predicted peaks are danced")
    seed: IntProperty(name="Seed", default=1, min=0, description="Seed of the dance's random choices")
    keep_notes: BoolProperty(name="Keep Notes", default=True,
                             description="When the dance stops, save the notes played as a MIDI file and add it to "
                                         "the songs (as Record MIDI does)")
    keep_motion: BoolProperty(name="Keep Motion", default=True,
                              description="When the dance stops, keep the arms' motion as a new Action on the "
                                          "armature (your own Action moves, unchanged, onto an NLA track below)")
    status: StringProperty(name="Status", default="", description="What the last dance did")


CLASSES = (MIDIMOTION_PG_live,)


register, unregister = properties_on(bpy.types.Scene, midimotion_live=PointerProperty(type=MIDIMOTION_PG_live))
