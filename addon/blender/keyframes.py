"""Bulk keyframe writes into new Actions, on Blender 3.4 and on 4.4+ slotted actions.

Every curve is written in three bulk calls and no per-key Python:
``keyframe_points.add(n)``, one ``foreach_set('co', flat)`` with the
(frame, value) pairs interleaved, one ``foreach_set('interpolation', ...)``,
then ``update()`` (which sorts nothing here, the frames are increasing, and
recomputes the automatic Bezier handles). Curves are grouped by bone, so the
Graph Editor shows one group per bone as it does for keys inserted by hand.

Where the F-curves live depends on the Blender version:

* Blender up to 4.3: an Action owns its F-curves (``action.fcurves``) and
  their groups (``action.groups``).
* Blender 4.4 and later (slotted actions): an Action has *slots* (one per
  animated data-block), *layers* with *strips*, and each keyframe strip has
  a *channelbag* per slot that owns the F-curves and groups. 4.4/4.5 still
  offer ``action.fcurves`` as a proxy of the first slot's channelbag, 5.0
  removed it. We use the slotted path whenever the Action has ``slots`` and
  ``layers`` (so the same code runs on 4.4 and 5.x), create one slot for the
  armature object, and assign that slot wherever the Action is assigned
  (``AnimData.action_slot``, ``NlaStrip.action_slot``), because on 4.4+ an
  Action assigned without a slot animates nothing.

This module moves arrays only; the values come from the native core.
"""

import numpy as np

import bpy

from . import compat

# RNA enum values of Keyframe.interpolation, which foreach_set takes as ints.
INTERPOLATION = {"CONSTANT": 0, "LINEAR": 1, "BEZIER": 2}

EULER_MODES = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")


def has_slotted_actions(action=None):
    """True on Blender 4.4+, where F-curves live in per-slot channelbags."""
    return compat.is_slotted(action) if action is not None else compat.SLOTTED_ACTIONS


def rotation_property(rotation_mode):
    """The pose bone property and component count that hold a rotation in
    ``rotation_mode``: ('rotation_quaternion', 4), ('rotation_euler', 3) or
    ('rotation_axis_angle', 4)."""
    if rotation_mode == "QUATERNION":
        return "rotation_quaternion", 4
    if rotation_mode == "AXIS_ANGLE":
        return "rotation_axis_angle", 4
    if rotation_mode in EULER_MODES:
        return "rotation_euler", 3
    raise ValueError("unknown rotation mode %r" % (rotation_mode,))


class ActionChannels:
    """The F-curve container of one Action for one animated object: the
    Action itself on Blender <= 4.3, the object's slot channelbag on 4.4+.

    ``slot`` is None on Blender <= 4.3."""

    def __init__(self, action, slot_name="", id_type="OBJECT"):
        self.action = action
        # 4.4+: one slot for the object, one layer, one keyframe strip, and
        # the channelbag of that slot on that strip (see compat).
        self.slot, self.bag = compat.action_channelbag(action, slot_name, id_type)
        self._groups = {}

    @property
    def fcurves(self):
        return self.bag.fcurves

    def group(self, name):
        if name not in self._groups:
            self._groups[name] = self.bag.groups.get(name) or self.bag.groups.new(name)
        return self._groups[name]

    def new_fcurve(self, data_path, index, group_name=""):
        return compat.new_fcurve(self.bag, data_path, index, self.group(group_name) if group_name else None)


# ID property marking the Actions MIDI Motion made, so regenerating replaces
# them and never the user's.
GENERATED = "midimotion_generated"


def new_action(name, slot_name="", id_type="OBJECT", generated=False):
    """A new, empty Action (Blender makes the name unique) and its channels;
    ``generated`` marks it as made by Generate (see :func:`is_generated`)."""
    action = bpy.data.actions.new(name)
    if generated:
        action[GENERATED] = True
    return ActionChannels(action, slot_name=slot_name, id_type=id_type)


def is_generated(action):
    """Whether MIDI Motion made ``action`` (see :func:`new_action`)."""
    return action is not None and bool(action.get(GENERATED, False))


def write_fcurve(channels, data_path, index, frames, values, group_name="", interpolation="LINEAR"):
    """Writes one F-curve in bulk. ``frames`` (n,) increasing scene frames,
    ``values`` (n,) values in the property's units (radians for Euler angles).
    Returns the F-curve."""
    frames = np.asarray(frames, dtype=np.float64).ravel()
    values = np.asarray(values, dtype=np.float64).ravel()
    if frames.shape != values.shape:
        raise ValueError("write_fcurve: %d frames but %d values" % (frames.size, values.size))
    fcurve = channels.new_fcurve(data_path, index, group_name)
    n = frames.size
    co = np.empty(2 * n, dtype=np.float32)
    co[0::2] = frames
    co[1::2] = values
    points = fcurve.keyframe_points
    points.add(n)
    points.foreach_set("co", co)
    points.foreach_set("interpolation", np.full(n, INTERPOLATION[interpolation], dtype=np.int32))
    fcurve.update()
    return fcurve


def write_bezier_fcurve(channels, data_path, index, co, handle_left, handle_right, group_name=""):
    """Writes one Bezier F-curve with the given handles, kept as they are
    ('FREE': Blender does not recompute them). ``co``, ``handle_left``,
    ``handle_right``: (k, 2) arrays of (scene frame, value). Coordinates go
    in bulk; the handle types are set key by key, because ``foreach_set``
    does not reach them (Blender 3.4 ignores it for the handle types), which
    sparse curves with their few keys can afford. Returns the F-curve."""
    co = np.asarray(co, dtype=np.float64)
    k = co.shape[0]
    fcurve = channels.new_fcurve(data_path, index, group_name)
    points = fcurve.keyframe_points
    points.add(k)
    points.foreach_set("co", co.astype(np.float32).ravel())
    points.foreach_set("interpolation", np.full(k, INTERPOLATION["BEZIER"], dtype=np.int32))
    for point in points:
        point.handle_left_type = "FREE"
        point.handle_right_type = "FREE"
    points.foreach_set("handle_left", np.asarray(handle_left, dtype=np.float32).ravel())
    points.foreach_set("handle_right", np.asarray(handle_right, dtype=np.float32).ravel())
    fcurve.update()
    return fcurve


def write_bone_rotation(channels, pose_bone, frames, values, interpolation="LINEAR", rotation_mode=None):
    """Writes the rotation curves of one pose bone, grouped under the bone's
    name, in ``rotation_mode`` (default: the bone's own).

    ``values`` is (n, k) with k = 4 (w, x, y, z) for quaternions and 3 (x, y,
    z angles in radians, in the property's order) for Euler modes, one row
    per entry of ``frames`` (n,); or a list of k (frames_j, values_j) pairs
    when each component has its own keys (after key reduction). Returns the
    F-curves written."""
    mode = rotation_mode or pose_bone.rotation_mode
    prop, k = rotation_property(mode)
    data_path = pose_bone.path_from_id(prop)
    curves = []
    if isinstance(values, (list, tuple)):
        if len(values) != k:
            raise ValueError("%s: %d curves given, the %s mode needs %d" % (pose_bone.name, len(values), mode, k))
        for j, (f_j, v_j) in enumerate(values):
            curves.append(write_fcurve(channels, data_path, j, f_j, v_j, pose_bone.name, interpolation))
        return curves
    values = np.asarray(values, dtype=np.float64)
    if values.ndim != 2 or values.shape[1] != k:
        raise ValueError("%s: rotations of shape %s, the %s mode needs (n, %d)" % (pose_bone.name, values.shape, mode, k))
    for j in range(k):
        curves.append(write_fcurve(channels, data_path, j, frames, values[:, j], pose_bone.name, interpolation))
    return curves


def count_keys(channels):
    """Total keyframe points over the channels' F-curves."""
    return sum(len(fc.keyframe_points) for fc in channels.fcurves)


# --- Assigning Actions without overwriting the user's ----------------------

STASH_TRACK = "[Action Stash]"


def _set_slot(holder, slot):
    compat.set_action_slot(holder, slot)


def stash_current_action(obj):
    """Keeps the object's current Action safe before another replaces all of
    its animation (Generate's Replace Everything): if it is the user's and
    no NLA strip uses it yet, it goes onto a muted "[Action Stash]" track (as
    Blender's Action Editor does when you switch actions), so it keeps a user
    and is not lost on save. The Action itself is not changed. Returns the
    stashed Action or None."""
    anim = obj.animation_data
    if anim is None or anim.action is None or is_generated(anim.action):
        return None
    action = anim.action
    if _uses(anim, action):
        return action
    track = anim.nla_tracks.new()
    track.name = STASH_TRACK
    strip = track.strips.new(action.name, int(action.frame_range[0]), action)
    compat.set_action_slot(strip, compat.action_slot(anim))
    track.mute = True
    track.lock = True
    return action


def _uses(anim, action):
    return any(strip.action == action for track in anim.nla_tracks for strip in track.strips)


def remove_generated_tracks(obj):
    """Removes the NLA tracks that hold only Actions MIDI Motion made (the
    variations of an earlier Generate): regenerating replaces our layer
    instead of stacking. Returns how many were removed."""
    anim = obj.animation_data
    if anim is None:
        return 0
    ours = [t for t in anim.nla_tracks if len(t.strips) and all(is_generated(st.action) for st in t.strips)]
    for track in ours:
        anim.nla_tracks.remove(track)
    return len(ours)


# Name prefix of the NLA track that holds the user's Action under ours.
USER_TRACK_PREFIX = "[Under MIDI Motion] "


def set_user_tracks_muted(obj, mute):
    """Mutes (Replace Everything) or unmutes (layering) the tracks that
    :func:`layer_user_action` made for the user's Actions. Returns how many."""
    anim = obj.animation_data
    tracks = [t for t in anim.nla_tracks if t.name.startswith(USER_TRACK_PREFIX)] if anim else []
    for track in tracks:
        track.mute = mute
    return len(tracks)


def layer_user_action(obj, track_name=None):
    """Keeps the user's animation playing under ours: when the object's
    active Action is the user's (not one MIDI Motion made) and no NLA strip
    uses it, it goes onto a new, unmuted NLA track at the top of the stack,
    from its first frame (the Action itself is not changed). The Action
    assigned next then plays on top of it and replaces only the channels it
    has (the arms). Returns the track, or None when nothing moved."""
    anim = obj.animation_data
    if anim is None or anim.action is None or is_generated(anim.action) or _uses(anim, anim.action):
        return None
    action = anim.action
    track = anim.nla_tracks.new()
    track.name = track_name or USER_TRACK_PREFIX + action.name
    strip = track.strips.new(action.name, int(action.frame_range[0]), action)
    _set_slot(strip, getattr(anim, "action_slot", None))
    strip.blend_type = "REPLACE"
    return track


def assign_action(obj, channels):
    """Makes ``channels.action`` the object's active Action (with its slot on 4.4+)."""
    anim = obj.animation_data or obj.animation_data_create()
    anim.action = channels.action
    _set_slot(anim, channels.slot)
    return anim


def push_to_nla(obj, channels, start_frame, track_name=None, mute=True):
    """Puts ``channels.action`` on a new NLA track of its own (muted by
    default, so variations do not blend; unmute or solo the one you like).
    Returns the track."""
    anim = obj.animation_data or obj.animation_data_create()
    track = anim.nla_tracks.new()
    track.name = track_name or channels.action.name
    strip = track.strips.new(channels.action.name, int(start_frame), channels.action)
    _set_slot(strip, channels.slot)
    track.mute = mute
    return track
