"""Armatures and their Actions to and from the native core's arrays.

* ``build_armature``: an armature object from the native rest pose
  (``_core.io.armature_rest``: bone names, parents, heads, tails and rest
  matrices in Blender's z-up world, metres).
* ``write_clip_action``: an Action from the native ``pose_tracks`` (per bone
  local rotations as quaternions, root translation), every curve written in
  bulk by ``blender/keyframes.py``.
* ``take_from_action``: the hand trajectories of any armature's Action read
  from the evaluated poses (one ``frame_set`` and one ``foreach_get`` per
  frame, only the bones of the armature's bone mapping kept, see
  ``rig.py``) and turned into a ``core.Take`` by the native
  ``take_from_world_positions``.

No parsing and no kinematics here: the arrays come from and go to the core.
"""

import numpy as np

import bpy

from .core import midimotion, scene_fps
from . import keyframes, rig
from ..midimotion.errors import make_error


# ---- reading evaluated poses --------------------------------------------------

def _matrix_rows(m):
    return np.array([list(row) for row in m], dtype=np.float64)


def sample_bone_matrices(scene, obj, bone_names, frames, armature_space=False):
    """World matrices (len(frames), len(bone_names), 4, 4) of the named pose
    bones at each scene frame, read from the evaluated pose (constraints
    applied); with ``armature_space`` the pose matrices themselves (armature
    space). The scene's current frame is restored afterwards."""
    bones = obj.pose.bones
    index = np.array([bones.find(n) for n in bone_names], dtype=np.int64)
    if (index < 0).any():
        missing = [n for n, i in zip(bone_names, index) if i < 0]
        raise make_error("bones not in '%s': %s" % (obj.name, ", ".join(missing)),
                         kind="invalid_argument")
    count = len(bones)
    buf = np.empty(count * 16, dtype=np.float32)
    local = np.empty((len(frames), len(bone_names), 4, 4), dtype=np.float64)
    world = np.empty((len(frames), 4, 4), dtype=np.float64)
    current = scene.frame_current, scene.frame_subframe
    try:
        for k, frame in enumerate(frames):
            whole = int(np.floor(frame))
            scene.frame_set(whole, subframe=float(frame - whole))
            bones.foreach_get("matrix", buf)
            # RNA stores matrices column by column: transpose to row-major.
            local[k] = buf.reshape(count, 4, 4)[index].transpose(0, 2, 1)
            world[k] = _matrix_rows(obj.matrix_world)
    finally:
        scene.frame_set(current[0], subframe=current[1])
    if armature_space:
        return local
    return np.einsum("fij,fbjk->fbik", world, local)


def action_frames(obj):
    """Integer scene frames spanned by the object's Action."""
    start, end = obj.animation_data.action.frame_range
    start, end = int(np.floor(start + 1e-6)), int(np.ceil(end - 1e-6))
    return np.arange(start, max(start, end) + 1, dtype=np.float64)


def take_from_action(scene, obj, frames=None, fps=None, metres_per_unit=None):
    """The take of ``obj``'s current Action: hand positions in the body frame
    (SPEC 1.2), at the scene's frame rate unless ``fps`` resamples it. The
    bones are the armature's bone mapping (``rig.resolve``: the roles set,
    the others detected and stored), the length unit its metres per unit
    times the scene's unit scale unless ``metres_per_unit`` is given. The
    armature's rest pose fixes the body axes (as for skeletal files). A
    generated Rigify rig's FK controls are read through their ORG bones
    (native ``arm_followers``), which follow the arm in IK and FK alike."""
    joints = dict(midimotion._core.io.arm_followers(rig.bone_names(obj), rig.resolve(obj)))
    if frames is None:
        frames = action_frames(obj)
    rate = scene_fps(scene)
    names = [joints[r] for r in ("left_upper_arm", "right_upper_arm", "left_hand", "right_hand",
                                 "left_forearm", "right_forearm", "chest")]
    m = sample_bone_matrices(scene, obj, names, frames)
    heads = m[:, :, :3, 3]
    rest_world = _matrix_rows(obj.matrix_world)
    bones = obj.data.bones
    rest_chest = rest_world @ _matrix_rows(bones[joints["chest"]].matrix_local)
    rest_ls = rest_world[:3, :3] @ np.array(bones[joints["left_upper_arm"]].head_local) + rest_world[:3, 3]
    rest_rs = rest_world[:3, :3] @ np.array(bones[joints["right_upper_arm"]].head_local) + rest_world[:3, 3]
    if metres_per_unit is None:
        metres_per_unit = rig.bone_map(obj).metres_per_unit * scene.unit_settings.scale_length
    action = obj.animation_data.action
    return midimotion._core.io.take_from_world_positions(
        rate, heads[:, 0], heads[:, 1], heads[:, 2], heads[:, 3], np.ascontiguousarray(m[:, 6]),
        out_fps=float(fps or 0.0), left_elbow=heads[:, 4], right_elbow=heads[:, 5], up=(0.0, 0.0, 1.0),
        metres_per_unit=float(metres_per_unit), chest_rest=rest_chest, left_shoulder_rest=rest_ls,
        right_shoulder_rest=rest_rs, source="action:%s/%s" % (obj.name, action.name))


# ---- skeletal clips into armatures and Actions --------------------------------

def _link_and_activate(context, obj):
    collection = context.collection or context.scene.collection
    collection.objects.link(obj)
    for other in context.view_layer.objects.selected:
        other.select_set(False)
    context.view_layer.objects.active = obj
    obj.select_set(True)


def build_armature(context, name, rest):
    """An armature object from a native ``ArmatureRest``: one edit bone per
    rest bone (head, tail, then the rest matrix, which sets the roll),
    parented as the skeleton. Linked to the active collection and made
    active. Returns the object."""
    from mathutils import Matrix

    arm = bpy.data.armatures.new(name)
    obj = bpy.data.objects.new(name, arm)
    _link_and_activate(context, obj)
    heads = np.asarray(rest.heads, dtype=np.float64)
    tails = np.asarray(rest.tails, dtype=np.float64)
    matrices = np.asarray(rest.matrices, dtype=np.float64)
    parents = list(rest.parents)
    previous_mode = obj.mode
    bpy.ops.object.mode_set(mode="EDIT")
    try:
        bones = []
        for i, bone_name in enumerate(rest.names):
            eb = arm.edit_bones.new(bone_name)
            eb.head = heads[i]
            eb.tail = tails[i]
            eb.matrix = Matrix(matrices[i].tolist())
            eb.use_connect = False
            bones.append(eb)
        for eb, parent in zip(bones, parents):
            if parent >= 0:
                eb.parent = bones[parent]
    finally:
        bpy.ops.object.mode_set(mode=previous_mode if previous_mode != "EDIT" else "OBJECT")
    for pb in obj.pose.bones:
        pb.rotation_mode = "QUATERNION"
    return obj


def _curves(frames, values):
    """(frames, values) per column of ``values`` (n, k); a column that is
    exactly constant gets one key (it holds that value everywhere)."""
    out = []
    for j in range(values.shape[1]):
        column = values[:, j]
        if column.size and np.ptp(column) <= 1e-12:
            out.append((frames[:1], column[:1]))
        else:
            out.append((frames, column))
    return out


def write_clip_action(obj, clip, rest, name, frame_start=1.0, scene_fps=None):
    """A new Action on ``obj`` (built by ``build_armature`` from ``rest``)
    playing ``clip``: per bone its quaternion curves, plus location curves
    for bones whose location moves (the root). Keys are at ``frame_start +
    i * scene_fps / clip.fps`` (one per clip frame; whole frames when the
    rates match); a curve that is exactly constant gets a single key.
    Returns (channels, keys written)."""
    tracks = midimotion._core.io.pose_tracks(clip, rest)
    quats = np.asarray(tracks["quaternions"])
    locs = np.asarray(tracks["locations"])
    n = quats.shape[0]
    step = 1.0 if not scene_fps else float(scene_fps) / float(clip.fps)
    frames = frame_start + np.arange(n, dtype=np.float64) * step
    channels = keyframes.new_action(name, slot_name=obj.name)
    moving = np.abs(locs).max(axis=0).max(axis=1) > 1e-9 if n else np.zeros(len(rest.names), bool)
    keys = 0
    for b, bone_name in enumerate(rest.names):
        pb = obj.pose.bones[bone_name]
        rotation = _curves(frames, quats[:, b, :])
        keyframes.write_bone_rotation(channels, pb, frames, rotation, rotation_mode="QUATERNION")
        keys += sum(f.size for f, _v in rotation)
        if moving[b]:
            path = pb.path_from_id("location")
            for k, (f_k, v_k) in enumerate(_curves(frames, locs[:, b, :])):
                keyframes.write_fcurve(channels, path, k, f_k, v_k, bone_name)
                keys += f_k.size
    return channels, keys


def import_clip(context, clip, name, action_names, clips=None, set_scene_fps=True):
    """Builds the armature of ``clip`` and one Action per clip in ``clips``
    (default: just ``clip``; all on the same skeleton). The first Action is
    active, the others wait on muted NLA tracks. With ``set_scene_fps`` the
    scene runs at the clip's rate (keys on whole frames) and its frame range
    covers the first clip. Returns (object, [channels], keys written,
    seconds spent writing keys)."""
    scene = context.scene
    clips = clips or [clip]
    rest = midimotion._core.io.armature_rest(clip.skeleton)
    rate = float(clip.fps)
    midimotion._core.check_frame_rate(rate, "clip fps")  # before anything is made
    with _undone_on_failure(context):
        return _import_clip(context, clip, clips, rest, rate, name, action_names, set_scene_fps)


class _undone_on_failure:
    """An import that fails changes nothing: the objects, armatures and
    Actions it made are removed and the scene's rate, range and active object
    restored before the error goes on to the operator."""

    KINDS = ("objects", "armatures", "actions")

    def __init__(self, context):
        self.context = context

    def __enter__(self):
        scene = self.context.scene
        self.before = {k: {d.as_pointer() for d in getattr(bpy.data, k)} for k in self.KINDS}
        self.scene = (scene.render.fps, scene.render.fps_base, scene.frame_end)
        self.active = self.context.view_layer.objects.active
        return self

    def __exit__(self, kind, value, tb):
        if kind is None:
            return False
        if self.context.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        for k in self.KINDS:  # objects first: an armature in use cannot go
            data = getattr(bpy.data, k)
            for d in [d for d in data if d.as_pointer() not in self.before[k]]:
                data.remove(d)
        scene = self.context.scene
        scene.render.fps, scene.render.fps_base, scene.frame_end = self.scene
        if self.active is not None and self.active.name in bpy.data.objects:
            self.context.view_layer.objects.active = self.active
        return False


def _import_clip(context, clip, clips, rest, rate, name, action_names, set_scene_fps):
    import time

    scene = context.scene
    obj = build_armature(context, name, rest)
    keys_fps = None  # None: one key a whole frame apart (the scene is set to the clip's rate)
    if set_scene_fps:
        scene.render.fps = max(1, int(round(rate)))
        scene.render.fps_base = scene.render.fps / rate
    else:
        keys_fps = scene_fps(scene)
    start = float(scene.frame_start)
    written, keys, seconds = [], 0, 0.0
    for k, (c, action_name) in enumerate(zip(clips, action_names)):
        t0 = time.perf_counter()
        channels, n = write_clip_action(obj, c, rest, action_name, frame_start=start, scene_fps=keys_fps)
        seconds += time.perf_counter() - t0
        keys += n
        written.append(channels)
        if k == 0:
            keyframes.assign_action(obj, channels)
        else:
            keyframes.push_to_nla(obj, channels, start, mute=True)
    if set_scene_fps and clips:
        scene.frame_end = int(start) + int(clips[0].frames) - 1
    return obj, written, keys, seconds
