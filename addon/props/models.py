"""Trained models stored in the .blend: ``scene.midimotion_models``.

Each model is its JSON text (the format of ``midimotion train``), so a saved
file carries its models and they can be exported unchanged. Training settings
and the state of a running training live in ``scene.midimotion_train``.
"""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty, IntProperty,
                       PointerProperty, StringProperty)

from . import properties_on

ORDER = 30


class MIDIMOTION_PG_model(bpy.types.PropertyGroup):
    # name (StringProperty) comes with PropertyGroup.
    json: StringProperty(name="JSON", description="The model file's text (format midimotion-model)")
    summary: StringProperty(name="Summary", description="Networks, frames used and final errors")
    held_out: StringProperty(name="Held-out Fidelity",
                             description="How closely the motion of a model retrained without each piece "
                                         "follows the performer's takes of that piece (lines)")


class MIDIMOTION_PG_train(bpy.types.PropertyGroup):
    model_name: StringProperty(name="Model Name", default="Model",
                               description="Name to store the trained model under (replaced if it exists)")
    preset: EnumProperty(
        name="Method",
        items=(("fidelity", "Fidelity", "Note-level cues, per-piece normalisation, weight decay and peaks learned "
                "at the music's onsets by boosted trees: follows the performer best on music it has not seen "
                "(the default)"),
               ("thesis", "Thesis", "The method of the thesis exactly, for comparison"),
               ("causal", "Causal (Live)", "Fidelity, learned from the music heard up to each moment only, as "
                "Live Dance hears it: for models that dance live to a MIDI keyboard")),
        default="fidelity", description="How the networks learn (a training preset)")
    held_out_check: BoolProperty(
        name="Check on Unseen Music", default=True,
        description="After training, retrain with each piece left out in turn and say how closely its motion "
                    "on the left-out music follows the performer's takes (a few more trainings)")
    hidden_units: IntProperty(name="Hidden Units", default=6, min=1, max=64,
                              description="Tanh units of each network's hidden layer")
    max_iterations: IntProperty(name="Iterations", default=300, min=1, max=100000,
                                description="Scaled conjugate gradient iterations per network")
    seed: IntProperty(name="Seed", default=1, min=0, description="Seed of the initial weights")
    weight_decay: FloatProperty(name="Weight Decay", default=0.0, min=0.0, precision=4,
                                description="alpha of the weight decay term (0 = the method's: none for "
                                            "Thesis, 0.01 for Fidelity)")
    threads: IntProperty(name="Threads", default=0, min=0, max=64,
                         description="Networks trained at once (0 = all cores)")
    # State of a running training (written by the modal operator; saved with
    # the file like every field, and reset on load by ops/train_ops.py).
    running: BoolProperty(name="Running", default=False)
    progress: FloatProperty(name="Progress", default=0.0, min=0.0, max=1.0, subtype="FACTOR")
    status: StringProperty(name="Status", default="")
    # What to show after training.
    show_piece: IntProperty(name="Piece", default=0, min=0,
                            description="Piece of the example set whose learned curves are shown")


CLASSES = (MIDIMOTION_PG_model, MIDIMOTION_PG_train)


register, unregister = properties_on(
    bpy.types.Scene,
    midimotion_models=CollectionProperty(type=MIDIMOTION_PG_model),
    midimotion_model_index=IntProperty(name="Active Model", default=0, min=0),
    midimotion_train=PointerProperty(type=MIDIMOTION_PG_train))
