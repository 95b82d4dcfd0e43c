"""Pose map operators: build a map of the selected armature's postures, pose
and key the rig from it, and the modal Pose Map tool.

``midimotion.pose_map_build`` runs like Train: modally from the UI (the
embedding in a background thread, progress in the panel and the status bar,
Esc cancels), synchronously from a script. ``midimotion.pose_map`` is the
interactive tool over the map in the 3D View:

- moving the mouse over the map poses the rig from the k nearest frames;
- the wheel changes k;
- a left click or I keys the posture on the current frame into the map's own
  Action (the armature's Action is stashed, never written); each key is an
  undo step;
- R starts and stops Record Path: the timeline plays and the posture is
  taken on every frame; on stop the path becomes reduced keys in a new
  Action;
- Enter or a right click ends with the rig as posed; Esc ends with the rig
  as it was (its bones' rotations and its Action; keyed Actions are kept on
  muted NLA tracks).

``midimotion.pose_map_pose`` poses (and optionally keys) at a given map
point, for scripts and tests.
"""

import bpy
from bpy.props import BoolProperty, FloatProperty, IntProperty
from mathutils import Vector, geometry

from ..blender import keyframes, posemap
from ..blender.core import report_errors
from .background import ModalJobOperator, stale_job_reset
from .poll import poll_message

_CANCELLED = "Pose map build cancelled"


class MIDIMOTION_OT_pose_map_lists(bpy.types.Operator):
    """List the file's Actions and the armature's bones for the pose map, ticking the armature's Actions and arms"""
    bl_idname = "midimotion.pose_map_lists"
    bl_label = "List Actions and Bones"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return poll_message(cls, "" if obj is not None and obj.type == "ARMATURE" else "Select an armature")

    @report_errors
    def execute(self, context):
        actions, bones = posemap.fill_choices(context.active_object, context.scene.midimotion_pose_map)
        self.report({"INFO"}, "Pose map: %d Actions and %d bones listed" % (actions, bones))
        return {"FINISHED"}


def _finish_build(op, scene, job):
    settings = scene.midimotion_pose_map
    if job.failure is not None:
        if getattr(job.failure, "kind", "") == "cancelled":
            settings.status = _CANCELLED
            op.report({"WARNING"}, _CANCELLED)
            return {"CANCELLED"}
        settings.status = "Pose map failed: %s" % job.failure
        raise job.failure
    obj = posemap.store_map(scene, job.prepared, job.result)
    settings.status = "Pose map '%s': %d frames of %d Actions, %d bones" % (
        obj.name, len(job.result), len(job.prepared["actions"]), len(job.prepared["bones"]))
    op.report({"INFO"}, settings.status)
    return {"FINISHED"}


class MIDIMOTION_OT_pose_map_build(ModalJobOperator, bpy.types.Operator):
    """Build a 2-D map of the selected armature's postures over its Actions (Esc cancels)"""
    bl_idname = "midimotion.pose_map_build"
    bl_label = "Build Pose Map"
    bl_options = {"REGISTER", "UNDO"}

    settings_name = "midimotion_pose_map"
    cancelled_text = _CANCELLED

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None or obj.type != "ARMATURE":
            return poll_message(cls, "Select an armature")
        if context.scene.midimotion_pose_map.running:
            return poll_message(cls, "A pose map is being built")
        return True

    @report_errors
    def execute(self, context):
        prepared = posemap.prepare(context.active_object, context.scene.midimotion_pose_map)
        return _finish_build(self, context.scene, posemap.PoseMapJob(prepared).run())

    def invoke(self, context, event):  # (not decorated: Blender counts invoke's arguments)
        try:
            prepared = posemap.prepare(context.active_object, context.scene.midimotion_pose_map)
        except (posemap.MidiMotionError, OSError, ValueError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        return self._start_job(context, posemap.PoseMapJob(prepared), "Building the pose map...")

    def _progress_text(self, job):
        return "MIDI Motion: pose map %d%%  Esc to cancel" % (100 * job.fraction)

    def _finish_job(self, scene, job):
        return _finish_build(self, scene, job)


class MIDIMOTION_OT_pose_map_pose(bpy.types.Operator):
    """Pose the rig with the blend of the k frames nearest a map point, and key it if asked"""
    bl_idname = "midimotion.pose_map_pose"
    bl_label = "Pose From Map"
    bl_options = {"REGISTER", "UNDO"}

    x: FloatProperty(name="X", description="Map point, map units (the map spans about -0.5..0.5)")
    y: FloatProperty(name="Y", description="Map point, map units")
    k: IntProperty(name="k", default=4, min=1, max=64, description="Frames blended")
    key: BoolProperty(name="Key", default=False, description="Key the posture on the current frame")

    @classmethod
    def poll(cls, context):
        if posemap.find_map(context) is None:
            return poll_message(cls, "Select a pose map or its armature (Build Pose Map first)")
        return True

    @report_errors
    def execute(self, context):
        loaded = posemap.LoadedMap(posemap.find_map(context))
        posemap.pose_at(loaded, self.x, self.y, self.k)
        if self.key:
            action = posemap.key_posture(loaded, context.scene.frame_current)
            self.report({"INFO"}, "Keyed frame %d into '%s'" % (context.scene.frame_current, action.name))
        return {"FINISHED"}


def map_point_under_mouse(context, map_obj, event):
    """(x, y) on the map's plane under the mouse, in map units, or None."""
    from bpy_extras import view3d_utils

    region, rv3d = context.region, context.region_data
    if region is None or rv3d is None:
        return None
    coord = (event.mouse_region_x, event.mouse_region_y)
    origin = view3d_utils.region_2d_to_origin_3d(region, rv3d, coord)
    direction = view3d_utils.region_2d_to_vector_3d(region, rv3d, coord)
    inv = map_obj.matrix_world.inverted()
    a = inv @ origin
    b = inv @ (origin + direction)
    hit = geometry.intersect_line_plane(a, b, Vector((0, 0, 0)), Vector((0, 0, 1)))
    if hit is None:
        return None
    return hit.x, hit.y


class MIDIMOTION_OT_pose_map(bpy.types.Operator):
    """Pose the rig by moving over its pose map: wheel changes k, click or I keys, R records a path, Esc restores"""
    bl_idname = "midimotion.pose_map"
    bl_label = "Pose Map"
    bl_options = {"REGISTER", "UNDO", "BLOCKING"}

    @classmethod
    def poll(cls, context):
        if context.area is None or context.area.type != "VIEW_3D":
            return poll_message(cls, "Run it in a 3D View")
        if posemap.find_map(context) is None:
            return poll_message(cls, "Select a pose map or its armature (Build Pose Map first)")
        return True

    def invoke(self, context, event):
        try:
            self.loaded = posemap.LoadedMap(posemap.find_map(context))
        except (posemap.MidiMotionError, ValueError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        arm = self.loaded.armature
        self.saved = posemap.save_pose(arm, self.loaded.bones)
        self.saved_action = arm.animation_data.action if arm.animation_data else None
        self.k = context.scene.midimotion_pose_map.k
        self.point = None
        self.keyed = []
        self.path = None
        self._timer = context.window_manager.event_timer_add(1.0 / 120.0, window=context.window)
        context.window_manager.modal_handler_add(self)
        self._header(context)
        return {"RUNNING_MODAL"}

    def _header(self, context, extra=""):
        text = "Pose Map: k = %d (wheel)  click/I key  R record path%s  Enter done  Esc restore%s" % (
            self.k, " (recording)" if self.path is not None else "", extra)
        if context.area is not None:
            context.area.header_text_set(text)

    def _pose(self, context):
        if self.point is not None:
            posemap.pose_at(self.loaded, self.point[0], self.point[1], self.k)

    def _end(self, context):
        context.window_manager.event_timer_remove(self._timer)
        if context.area is not None:
            context.area.header_text_set(None)
        context.scene.midimotion_pose_map.k = self.k

    def _record_frame(self, context):
        frame = context.scene.frame_current
        if self.point is None or (self.path and self.path[-1][0] == frame):
            return
        if self.path and frame < self.path[-1][0]:  # the timeline wrapped: the path ends
            self._stop_recording(context)
            return
        self.path.append((frame, self.loaded.blend(self.point[0], self.point[1], self.k)))

    def _stop_recording(self, context):
        path, self.path = self.path, None
        if context.screen is not None and context.screen.is_animation_playing:
            bpy.ops.screen.animation_cancel(restore_frame=False)
        if path is None or len(path) < 2:
            self.report({"WARNING"}, "The path had fewer than two frames; nothing keyed")
            return
        settings = context.scene.midimotion_pose_map
        action = posemap.write_path(self.loaded, [f for f, _ in path], [p for _, p in path], settings.tolerance_deg)
        self.keyed.append(action)
        bpy.ops.ed.undo_push(message="Pose Map Path")
        self.report({"INFO"}, "Recorded %d frames into '%s'" % (len(path), action.name))

    def _restore(self, context):
        arm = self.loaded.armature
        anim = arm.animation_data
        if anim is not None and anim.action is not self.saved_action:
            for action in self.keyed:
                if action.name in bpy.data.actions and not any(
                        s.action == action for t in anim.nla_tracks for s in t.strips):
                    keyframes.push_to_nla(arm, keyframes.ActionChannels(action, slot_name=arm.name),
                                          int(action.frame_range[0]))
            anim.action = self.saved_action
        posemap.restore_pose(arm, self.saved)

    def modal(self, context, event):
        try:
            return self._modal(context, event)
        except (posemap.MidiMotionError, ValueError) as exc:
            self._end(context)
            self._restore(context)
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}

    def _modal(self, context, event):
        t, v = event.type, event.value
        if t == "TIMER":
            if self.path is not None:
                self._record_frame(context)
            return {"PASS_THROUGH"}
        if t == "MOUSEMOVE":
            p = map_point_under_mouse(context, self.loaded.object, event)
            if p is not None and abs(p[0]) <= 0.6 and abs(p[1]) <= 0.6:
                self.point = p
                self._pose(context)
            return {"RUNNING_MODAL"}
        if t in ("WHEELUPMOUSE", "WHEELDOWNMOUSE"):
            self.k = max(1, min(64, self.k + (1 if t == "WHEELUPMOUSE" else -1)))
            self._pose(context)
            self._header(context)
            return {"RUNNING_MODAL"}
        if v != "PRESS":
            return {"RUNNING_MODAL"} if t in ("LEFTMOUSE", "I", "R") else {"PASS_THROUGH"}
        if t in ("LEFTMOUSE", "I"):
            if self.point is None:
                self.report({"WARNING"}, "Move over the map first")
                return {"RUNNING_MODAL"}
            action = posemap.key_posture(self.loaded, context.scene.frame_current)
            if action not in self.keyed:
                self.keyed.append(action)
            bpy.ops.ed.undo_push(message="Pose Map Key")
            self._header(context, "  keyed frame %d" % context.scene.frame_current)
            return {"RUNNING_MODAL"}
        if t == "R":
            if self.path is None:
                self.path = []
                if not context.screen.is_animation_playing:
                    bpy.ops.screen.animation_play()
            else:
                self._stop_recording(context)
            self._header(context)
            return {"RUNNING_MODAL"}
        if t in ("RET", "NUMPAD_ENTER", "RIGHTMOUSE"):
            if self.path is not None:
                self._stop_recording(context)
            self._end(context)
            return {"FINISHED"}
        if t == "ESC":
            if self.path is not None:
                self.path = None
                if context.screen.is_animation_playing:
                    bpy.ops.screen.animation_cancel(restore_frame=False)
            self._end(context)
            self._restore(context)
            return {"CANCELLED"}
        return {"PASS_THROUGH"}


# A file saved during a build opens with the Pose Map panel free.
register, unregister = stale_job_reset("midimotion_pose_map", _CANCELLED)


CLASSES = (MIDIMOTION_OT_pose_map_lists, MIDIMOTION_OT_pose_map_build, MIDIMOTION_OT_pose_map_pose, MIDIMOTION_OT_pose_map)
