"""Pose map settings of the scene: ``scene.midimotion_pose_map``.

The built map itself lives on its own object (see ``blender/posemap.py``):
its points, postures, bones and Actions are ID properties of that object,
so the map is saved, appended and undone with it.
"""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty,
                       StringProperty)

from . import properties_on

ORDER = 60

METHODS = (("isomap", "Isomap", "k-nearest-neighbour graph, geodesic distances, classical MDS (landmarks)"),
           ("lle", "LLE", "Locally Linear Embedding: reconstruction weights, bottom eigenvectors"))


class MIDIMOTION_PG_pose_map_choice(bpy.types.PropertyGroup):
    """One Action or pose bone offered for the map, ticked to use it."""
    name: StringProperty(name="Name", default="")
    use: BoolProperty(name="Use", default=True, description="Use this in the pose map")


class MIDIMOTION_PG_pose_map(bpy.types.PropertyGroup):
    # What the map is built of: the ticked entries of the two lists (filled
    # from the armature by midimotion.pose_map_lists). Scripts may name them
    # in the text fields instead, which take precedence when set.
    action_choices: CollectionProperty(type=MIDIMOTION_PG_pose_map_choice)
    action_index: IntProperty(name="Action", default=0, min=0)
    bone_choices: CollectionProperty(type=MIDIMOTION_PG_pose_map_choice)
    bone_index: IntProperty(name="Bone", default=0, min=0)
    actions: StringProperty(
        name="Actions", default="",
        description="Comma-separated Actions whose frames make the map (for scripts; takes precedence over the "
                    "list); empty = the ticked Actions, else the armature's Action and those on its NLA tracks")
    bones: StringProperty(
        name="Bones", default="",
        description="Comma-separated pose bones (for scripts; takes precedence over the list); empty = the "
                    "ticked bones, else both arms of the armature's bone mapping")
    method: EnumProperty(name="Method", items=METHODS, default="isomap")
    neighbours: IntProperty(name="Neighbours", default=10, min=3, max=100,
                            description="k of the neighbour graph the embedding is built on")
    landmarks: IntProperty(name="Landmarks", default=500, min=0, max=5000,
                           description="Isomap landmarks (0 = exact Isomap, slow beyond a few thousand frames)")
    k: IntProperty(name="Blend k", default=4, min=1, max=64,
                   description="Frames nearest the pointer blended into the posture (scroll changes it)")
    tolerance_deg: FloatProperty(name="Path Tolerance", default=0.5, min=0.001, max=10.0,
                                 description="Largest rotation error of the reduced keys of a recorded path, degrees")
    # State of a running build (written by the modal operator, reset on load).
    running: BoolProperty(name="Running", default=False)
    progress: FloatProperty(name="Progress", default=0.0, min=0.0, max=1.0, subtype="FACTOR")
    status: StringProperty(name="Status", default="")


CLASSES = (MIDIMOTION_PG_pose_map_choice, MIDIMOTION_PG_pose_map)


register, unregister = properties_on(
    bpy.types.Scene, midimotion_pose_map=PointerProperty(type=MIDIMOTION_PG_pose_map))
