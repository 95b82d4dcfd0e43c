"""Pose maps on a rig: postures read from Actions, the map object, posing
and keying from it (SPEC 6, thesis B.3).

* ``read_postures``: the local rotations of the chosen pose bones at every
  frame of each Action, as quaternions (w, x, y, z), from the Actions'
  F-curves (``FCurve.evaluate``; Euler and axis-angle channels are turned
  into quaternions by the core, ``_core.rotations_to_quaternions``).
* ``PoseMapJob``: the native embedding (``_core.posemap.embed_postures``)
  in a background thread with progress and cancel, like ``TrainingJob``.
* ``store_map``: the map object, a flat mesh beside the rig with one small
  triangle per frame coloured by Action (hue) and time (brightness), and a
  "blend point" Empty. The map's data are ID properties of the object
  (``obj[MAP_KEY]``): points (N x 2, the mesh's local x, y), postures
  (N x bones x 4), bone names, Action names, each frame's Action and frame
  number, the armature's name and the build settings. They are saved, undone
  and appended with the object.
* ``pose_at``/``key_posture``/``write_path``: the blended posture put on the
  rig, keyed on a frame or along a recorded path (reduced with the native
  ``reduce_keys``), always into an Action of the pose map's own; the
  armature's Action is stashed, never written.

The maths (embedding, neighbours, weights, blend, key reduction) is native.
"""

import colorsys

import numpy as np

import bpy
import mathutils

from .core import error, midimotion
from ..midimotion import MidiMotionError
from . import compat, keyframes, rig
from .jobs import BackgroundJob

MAP_KEY = "midimotion_pose_map"
KEYS_TAG = "midimotion_pose_map_keys"  # on Actions this module made
MARK_SIZE = 0.008  # triangle size, map units (the map spans 1)


# ---- reading postures ----------------------------------------------------------

def _names(text):
    return [s.strip() for s in text.split(",") if s.strip()]


def _ticked(choices):
    """Names ticked in a list of choices; None when the list is empty (not filled)."""
    if choices is None or not len(choices):
        return None
    return [c.name for c in choices if c.use]


def choose_bones(obj, bones_text="", choices=None):
    """The pose bones of the map: those named, else those ticked in the list,
    else both arms of the bone mapping."""
    names = _names(bones_text) or _ticked(choices)
    if names == []:
        raise error("no bones are ticked in the Pose Map's bone list")
    if not names:
        names = default_bones(obj)
    missing = [n for n in names if n not in obj.pose.bones]
    if missing:
        raise error("armature %r has no pose bones %s" % (obj.name, ", ".join(missing)))
    return names


def default_bones(obj):
    """Both arms of the armature's bone mapping."""
    joints = rig.resolve(obj)
    return [joints[r] for r in rig.ARM_ROLES["left"] + rig.ARM_ROLES["right"]]


def choose_actions(obj, actions_text="", choices=None):
    """The Actions named, else those ticked in the list, else the armature's
    Action and those on its NLA tracks."""
    names = _names(actions_text) or _ticked(choices)
    if names == []:
        raise error("no Actions are ticked in the Pose Map's Action list")
    if names:
        missing = [n for n in names if n not in bpy.data.actions]
        if missing:
            raise error("no Actions named %s" % ", ".join(missing))
        return [bpy.data.actions[n] for n in names]
    found = armature_actions(obj)
    if not found:
        raise error("armature %r has no Action to map: give the Actions' names" % obj.name)
    return found


def armature_actions(obj):
    """The armature's Action and those on its NLA tracks (not the pose map's own)."""
    found = []
    anim = obj.animation_data
    if anim is not None:
        if anim.action is not None:
            found.append(anim.action)
        for track in anim.nla_tracks:
            for strip in track.strips:
                if strip.action is not None and strip.action not in found:
                    found.append(strip.action)
    return [a for a in found if not a.get(KEYS_TAG)]


def fill_choices(obj, settings):
    """Fills the Action and bone lists from the armature: every Action of the
    file but the pose map's own (ticked: the armature's, see
    armature_actions) and every pose bone (ticked: both arms of the bone
    mapping, when the rig has one). Entries already listed keep their tick.
    Returns (Actions, bones) listed."""
    own = {a.name for a in armature_actions(obj)}
    actions = [a.name for a in bpy.data.actions if not a.get(KEYS_TAG)]
    try:
        arms = set(default_bones(obj))
    except MidiMotionError:
        arms = set()
    _fill(settings.action_choices, actions, own)
    _fill(settings.bone_choices, [pb.name for pb in obj.pose.bones], arms)
    return len(actions), len(obj.pose.bones)


def _fill(choices, names, ticked):
    kept = {c.name: c.use for c in choices}
    choices.clear()
    for name in names:
        item = choices.add()
        item.name = name
        item.use = kept.get(name, name in ticked)


def _curve_values(by_path, path, count, frames, default):
    out = np.empty((len(frames), count))
    for j in range(count):
        fc = by_path.get((path, j))
        out[:, j] = [fc.evaluate(f) for f in frames] if fc is not None else default[j]
    return out


def _bone_quaternions(action, pb, by_path, frames):
    base = 'pose.bones["%s"].' % pb.name.replace('"', '\\"')
    mode = pb.rotation_mode
    prop, count = keyframes.rotation_property(mode)
    default = {"QUATERNION": (1.0, 0.0, 0.0, 0.0), "AXIS_ANGLE": (0.0, 0.0, 1.0, 0.0)}.get(mode, (0.0, 0.0, 0.0))
    values = _curve_values(by_path, base + prop, count, frames, default)
    return midimotion._core.rotations_to_quaternions(values, mode)


def action_frames(action):
    start, end = action.frame_range
    start, end = int(np.floor(start + 1e-6)), int(np.ceil(end - 1e-6))
    return np.arange(start, max(start, end) + 1, dtype=np.float64)


def read_postures(obj, actions, bones):
    """Postures of ``bones`` over every integer frame of each Action:
    dict quats (N, B, 4), action_index (N,), frames (N,), starts (first row
    of each Action)."""
    quats, action_index, frames, starts = [], [], [], []
    pbs = [obj.pose.bones[n] for n in bones]
    for a, action in enumerate(actions):
        by_path = {(fc.data_path, fc.array_index): fc for fc in compat.all_fcurves(action)}
        f = action_frames(action)
        starts.append(sum(len(x) for x in frames))
        quats.append(np.stack([_bone_quaternions(action, pb, by_path, f) for pb in pbs], axis=1))
        action_index.append(np.full(len(f), a, dtype=np.int64))
        frames.append(f)
    return {"quats": np.ascontiguousarray(np.concatenate(quats)), "action_index": np.concatenate(action_index),
            "frames": np.concatenate(frames), "starts": starts}


def prepare(obj, settings):
    """Everything a build needs, read on the UI thread: a dict for ``PoseMapJob``."""
    if obj is None or obj.type != "ARMATURE":
        raise error("select an armature to build a pose map of")
    bones = choose_bones(obj, settings.bones, settings.bone_choices)
    actions = choose_actions(obj, settings.actions, settings.action_choices)
    data = read_postures(obj, actions, bones)
    data["quats"] = midimotion._core.posemap.prepare_postures(data["quats"], data["starts"])
    data.update(armature=obj.name, bones=bones, actions=[a.name for a in actions],
                params={"method": settings.method, "neighbours": int(settings.neighbours),
                        "landmarks": int(settings.landmarks)})
    return data


class PoseMapJob(BackgroundJob):
    """One embedding in a background thread, polled like ``TrainingJob``:
    ``step``/``total``, ``done``, ``result`` (N x 2 points), ``failure``."""

    thread_name = "midimotion-posemap"

    def __init__(self, prepared):
        super().__init__(prepared)
        self.step, self.total = 0, 1000

    def _progress(self, step, total, _phase):
        self.step, self.total = step, max(total, 1)
        return self._keep_going()

    def _work(self):
        self.result = midimotion._core.posemap.embed_postures(
            self.prepared["quats"], progress=self._progress, params=self.prepared["params"])


# ---- the map object -------------------------------------------------------------

def _colours(action_index, frames, n_actions):
    out = np.empty((len(frames), 4), dtype=np.float32)
    for a in range(n_actions):
        rows = np.flatnonzero(action_index == a)
        if not len(rows):
            continue
        f = frames[rows]
        t = (f - f.min()) / max(f.max() - f.min(), 1.0)
        hue = a / max(n_actions, 1)
        for r, tt in zip(rows, t):
            out[r, :3] = colorsys.hsv_to_rgb(hue, 0.85, 0.35 + 0.65 * tt)
    out[:, 3] = 1.0
    return out


def _map_mesh(name, points, colours):
    n = len(points)
    corners = np.array([[-0.5, -0.29], [0.5, -0.29], [0.0, 0.58]]) * MARK_SIZE
    verts = np.zeros((n, 3, 3), dtype=np.float32)
    verts[:, :, :2] = points[:, None, :] + corners[None, :, :]
    me = bpy.data.meshes.new(name)
    me.vertices.add(3 * n)
    me.vertices.foreach_set("co", verts.ravel())
    me.loops.add(3 * n)
    me.loops.foreach_set("vertex_index", np.arange(3 * n, dtype=np.int32))
    me.polygons.add(n)
    me.polygons.foreach_set("loop_start", np.arange(0, 3 * n, 3, dtype=np.int32))
    me.polygons.foreach_set("loop_total", np.full(n, 3, dtype=np.int32))
    me.update()
    col = me.color_attributes.new("pose_map", "BYTE_COLOR", "CORNER") if hasattr(me, "color_attributes") \
        else me.vertex_colors.new(name="pose_map")
    col.data.foreach_set("color", np.repeat(colours, 3, axis=0).ravel())
    return me


def _material():
    mat = bpy.data.materials.get("MIDI Motion Pose Map")
    if mat is None:
        mat = bpy.data.materials.new("MIDI Motion Pose Map")
        tree = compat.material_node_tree(mat)
        nodes = tree.nodes
        attr = nodes.new("ShaderNodeVertexColor")
        attr.layer_name = "pose_map"
        emit = nodes.new("ShaderNodeEmission")
        out = nodes.get("Material Output")
        tree.links.new(attr.outputs["Color"], emit.inputs["Color"])
        tree.links.new(emit.outputs["Emission"], out.inputs["Surface"])
    return mat


def store_map(scene, prepared, points):
    """Creates the map object beside the armature (standing, facing -Y, as
    tall as the rig) and its blend point; returns the map object."""
    arm = bpy.data.objects[prepared["armature"]]
    pts = midimotion._core.posemap.to_map_units(np.ascontiguousarray(points, dtype=np.float64))
    name = "%s Pose Map" % arm.name
    me = _map_mesh(name, pts, _colours(prepared["action_index"], prepared["frames"], len(prepared["actions"])))
    me.materials.append(_material())
    obj = bpy.data.objects.new(name, me)
    scene.collection.objects.link(obj)
    size = max(float(max(arm.dimensions)), 1.0)
    obj.scale = (size, size, size)
    obj.rotation_euler = (np.pi / 2, 0.0, 0.0)
    obj.location = arm.matrix_world.translation + mathutils.Vector((0.5 * size + 0.6 * max(arm.dimensions.x, 0.5), 0, 0.5 * size))
    obj.hide_render = True
    obj[MAP_KEY] = {
        "points": pts.ravel().tolist(),
        "postures": np.asarray(prepared["quats"]).ravel().tolist(),
        "bones": "\n".join(prepared["bones"]),
        "actions": "\n".join(prepared["actions"]),
        "action_index": [int(x) for x in prepared["action_index"]],
        "frames": np.asarray(prepared["frames"], dtype=np.float64).tolist(),
        "armature": arm.name,
        "method": prepared["params"]["method"],
        "neighbours": prepared["params"]["neighbours"],
    }
    point = bpy.data.objects.new(name + " Blend Point", None)
    point.empty_display_type = "SPHERE"
    point.empty_display_size = 0.015
    point.parent = obj
    point.hide_render = True
    scene.collection.objects.link(point)
    obj[MAP_KEY]["blend_point"] = point.name
    return obj


def is_map(obj):
    return obj is not None and MAP_KEY in obj.keys()


def find_map(context):
    """The active object when it is a pose map, else a map of the active armature (the last by name)."""
    obj = context.active_object
    if is_map(obj):
        return obj
    if obj is not None and obj.type == "ARMATURE":
        maps = [o for o in bpy.data.objects if is_map(o) and o[MAP_KEY].get("armature") == obj.name]
        if maps:
            return maps[-1]
    return None


class LoadedMap:
    """A map object's data as arrays and the native PoseMap over them."""

    def __init__(self, obj):
        d = obj[MAP_KEY]
        self.object = obj
        self.bones = d["bones"].split("\n")
        self.actions = d["actions"].split("\n")
        self.points = np.array(d["points"], dtype=np.float64).reshape(-1, 2)
        postures = np.array(d["postures"], dtype=np.float64).reshape(len(self.points), len(self.bones), 4)
        self.action_index = np.array(d["action_index"], dtype=np.int64)
        self.frames = np.array(d["frames"], dtype=np.float64)
        self.armature = bpy.data.objects.get(d["armature"])
        if self.armature is None or self.armature.type != "ARMATURE":
            raise error("the armature %r of pose map %r is not in this file" % (d["armature"], obj.name),
                        kind="invalid_data")
        missing = [b for b in self.bones if b not in self.armature.pose.bones]
        if missing:
            raise error("armature %r lost the bones %s of its pose map" % (self.armature.name, ", ".join(missing)),
                        kind="invalid_data")
        self.native = midimotion._core.posemap.PoseMap(self.points, postures)
        self.blend_point = bpy.data.objects.get(d.get("blend_point", ""))

    def blend(self, x, y, k):
        return self.native.blend(float(x), float(y), int(k))

    def query(self, x, y, k):
        return self.native.query(float(x), float(y), int(k))


# ---- posing and keying ------------------------------------------------------------

def _rotation_prop(pb):
    return keyframes.rotation_property(pb.rotation_mode)[0]


def save_pose(arm, bones):
    """The bones' rotations as they are, for ``restore_pose``."""
    out = {}
    for name in bones:
        pb = arm.pose.bones[name]
        out[name] = (pb.rotation_mode, tuple(getattr(pb, _rotation_prop(pb))))
    return out


def restore_pose(arm, saved):
    for name, (mode, value) in saved.items():
        pb = arm.pose.bones[name]
        pb.rotation_mode = mode
        setattr(pb, _rotation_prop(pb), value)


def _in_mode(pb, q):
    """Quaternion q (w, x, y, z) as the bone's rotation property value (an
    Euler rotation closest to the bone's current one)."""
    mode = pb.rotation_mode
    previous = tuple(pb.rotation_euler) if mode not in ("QUATERNION", "AXIS_ANGLE") else None
    return tuple(midimotion._core.quaternions_to_rotations(np.asarray(q, dtype=np.float64)[None], mode, previous)[0])


def apply_posture(arm, bones, posture):
    for name, q in zip(bones, posture):
        pb = arm.pose.bones[name]
        setattr(pb, _rotation_prop(pb), _in_mode(pb, q))


def pose_at(loaded, x, y, k):
    """Poses the rig with the blend at map point (x, y) and moves the blend point there."""
    posture = loaded.blend(x, y, k)
    apply_posture(loaded.armature, loaded.bones, posture)
    if loaded.blend_point is not None:
        loaded.blend_point.location = (x, y, 0.0)
    return posture


def keys_action(arm, base_name="Pose Map Keys"):
    """The armature's Action when this module made it, else a new one (the
    armature's own Action is stashed on the NLA first, never written)."""
    anim = arm.animation_data
    if anim is not None and anim.action is not None and anim.action.get(KEYS_TAG):
        return anim.action
    keyframes.stash_current_action(arm)
    channels = keyframes.new_action(base_name, slot_name=arm.name)
    channels.action[KEYS_TAG] = True
    keyframes.assign_action(arm, channels)
    return channels.action


def key_posture(loaded, frame):
    """Keys the bones' current rotations on ``frame`` into the pose map's
    Action. Returns the Action."""
    arm = loaded.armature
    action = keys_action(arm)
    for name in loaded.bones:
        pb = arm.pose.bones[name]
        pb.keyframe_insert(_rotation_prop(pb), frame=float(frame), group=name)
    return action


def _path_values(quats, mode):
    """(n, 4) quaternions as the values of ``mode``: themselves, or Euler
    angles each made compatible with the previous frame's (no flips)."""
    if mode == "QUATERNION":
        return np.ascontiguousarray(quats)
    return midimotion._core.quaternions_to_rotations(np.ascontiguousarray(quats), mode)


def write_path(loaded, frames, postures, tolerance_deg, name="Pose Map Path"):
    """A recorded path (one posture per scene frame) as a new Action of the
    pose map, keys reduced by the native ``reduce_keys`` within
    ``tolerance_deg`` and written in bulk, LINEAR as generate.py writes its
    reduced keys. The armature's Action is stashed. Bones in axis-angle
    mode get quaternion curves. Returns the Action."""
    arm = loaded.armature
    frames = np.asarray(frames, dtype=np.float64)
    postures = np.asarray(postures, dtype=np.float64)
    if len(frames) < 2:
        raise error("a path needs at least two frames")
    keyframes.stash_current_action(arm)
    channels = keyframes.new_action(name, slot_name=arm.name)
    channels.action[KEYS_TAG] = True
    for b, bone in enumerate(loaded.bones):
        pb = arm.pose.bones[bone]
        mode = pb.rotation_mode if pb.rotation_mode != "AXIS_ANGLE" else "QUATERNION"
        values = _path_values(postures[:, b], mode)
        red = midimotion._core.generate.reduce_keys(np.ascontiguousarray(values), mode, tolerance_deg=tolerance_deg)
        per_curve = [(frames[np.asarray(idx)], values[np.asarray(idx), j]) for j, idx in enumerate(red["kept"])]
        keyframes.write_bone_rotation(channels, pb, None, per_curve, interpolation="LINEAR", rotation_mode=mode)
    keyframes.assign_action(arm, channels)
    return channels.action
