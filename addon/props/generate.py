"""Scene data of the Generate step.

``scene.midimotion_generate`` (MIDIMOTION_PG_generate): which model, song
and track, the speed, seed, variations, wrist exaggeration ``C``, key
reduction and markers; and optionally a list of performers, each a (track,
armature) pair, to dance several tracks at once (the thesis's jazz combo).

Which bones of each armature are the arms is the armature's own bone
mapping (``props/bone_map.py``), shared with the Example Set.
"""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty, IntProperty,
                       PointerProperty, StringProperty)

from . import properties_on

ORDER = 40

# Identifiers are the native speed names (core::speed_name).
SPEEDS = (
    ("fast", "Fast", "Every predicted peak the performer's speed and acceleration allow"),
    ("medium", "Medium", "Peaks at least 1.5 times the shortest feasible spacing apart"),
    ("slow", "Slow", "Peaks at least 2.5 times the shortest feasible spacing apart"),
    ("very_slow", "Very Slow", "Peaks at least 4 times the shortest feasible spacing apart"),
)



def _is_armature(_self, obj):
    return obj.type == "ARMATURE"


class MIDIMOTION_PG_performer(bpy.types.PropertyGroup):
    """One (track, armature) pair of a multi-track generation."""

    use: BoolProperty(name="Use", default=True, description="Generate for this performer")
    track: IntProperty(name="Track", default=1, min=0,
                       description="Index of the song's track this armature dances to (as `midimotion midi` lists them)")
    armature: PointerProperty(name="Armature", type=bpy.types.Object, poll=_is_armature,
                              description="The armature that dances to this track")


class MIDIMOTION_PG_generate(bpy.types.PropertyGroup):
    model: StringProperty(name="Model", description="Trained model (of this scene's models) to generate with")
    song: StringProperty(name="Song", description="Song (of this scene's songs) to dance to")
    track: IntProperty(name="Track", default=-1, min=-1,
                       description="Track index in the song; -1 (Auto): the track ticked in the Songs list, "
                                   "else the first track with notes")
    speed: EnumProperty(name="Speed", items=SPEEDS, default="fast",
                        description="How many of the predicted peaks are kept (Fast: as many as the performer's own "
                                    "speed and acceleration allow)")
    seed: IntProperty(name="Seed", default=1, min=0, description="Seed of the first variation; variation k uses seed + k")
    variations: IntProperty(name="Variations", default=1, min=1, max=64,
                            description="How many Actions to make, each with its own seed")
    wrist_exaggeration: FloatProperty(name="Wrist C", default=0.05, soft_min=0.0, soft_max=1.0,
                                      description="C in phi_z = C v_x: hand roll per unit of sideways hand speed "
                                                  "(radians per m/s); larger is more exaggerated")
    interpolation: EnumProperty(name="Interpolation", default="LINEAR",
                                items=(("LINEAR", "Linear", "Straight lines between keys (what key reduction "
                                                             "measures its error against)"),
                                       ("BEZIER", "Bezier", "Automatic Bezier handles")),
                                description="Interpolation of the written keys")
    reduce_keys: BoolProperty(name="Reduce Keys", default=False,
                              description="Keep only the keys needed to stay within the tolerance, for easier "
                                          "editing (reduced curves are always Linear: the bound is for straight "
                                          "lines between keys)")
    sparse_keys: BoolProperty(name="Sparse Keys", default=True,
                              description="Key each arm bone at the generated peaks and minima, and where needed "
                                          "between them, with Bezier handles fitted so the curves stay within the "
                                          "tolerance of the full solution (editable in the Graph Editor)")
    tolerance_deg: FloatProperty(name="Tolerance", default=0.5, min=0.001, soft_max=5.0,
                                 description="Largest rotation error of the reduced or sparse curves, in degrees")
    layering: EnumProperty(
        name="Your Animation", default="LAYER",
        items=(("LAYER", "Layer Over It", "The generated arms play on top of your animation: your Action moves, "
                                          "unchanged, onto an unmuted NLA track below, and only the arm channels "
                                          "are replaced"),
               ("REPLACE", "Replace Everything", "Only the generated arms play: your Action is kept on a muted "
                                                 "NLA track (unmute it to bring it back)")),
        description="What happens to the armature's own animation; regenerating always replaces what Generate "
                    "made before, never yours")
    add_markers: BoolProperty(name="Markers at Peaks", default=False,
                              description="Add timeline markers at the generated motion peaks")
    performers: CollectionProperty(type=MIDIMOTION_PG_performer, name="Performers")
    performer_index: IntProperty(name="Active Performer", default=0)
    last_report: StringProperty(name="Last Report", description="What the last Generate did")


CLASSES = (MIDIMOTION_PG_performer, MIDIMOTION_PG_generate)


register, unregister = properties_on(
    bpy.types.Scene, midimotion_generate=PointerProperty(type=MIDIMOTION_PG_generate))
