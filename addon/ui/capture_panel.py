"""The Capture panel (3D View > Sidebar > MIDI Motion > Capture): pick the
tracker, watch both hands live, calibrate, and record takes to the song of the
example set's active piece."""

import bpy

from .main_panel import SidebarPanel

ORDER = 60


class MIDIMOTION_PT_capture(SidebarPanel, bpy.types.Panel):
    bl_label = "Capture"
    bl_idname = "MIDIMOTION_PT_capture"
    bl_parent_id = "MIDIMOTION_PT_main"
    bl_options = {"DEFAULT_CLOSED"}
    # In the order the work flows: Songs (10), Capture (takes to a song, 15),
    # Example Set (20), Train (30), Generate (60).
    bl_order = 15

    def draw(self, context):
        from ..blender import capture

        layout = self.layout
        p = context.scene.midimotion_capture
        s = capture.session()
        col = layout.column()
        col.enabled = s is None
        col.prop(p, "source")
        if p.source == "fake":
            row = col.row(align=True)
            row.prop(p, "fake_layout", text="")
            row.prop(p, "fake_rate")
        elif p.source == "replay":
            col.prop(p, "raw_path")
        else:
            col.prop(p, "device_path")
            if p.source in ("isotrak2", "fastrak"):
                col.prop(p, "baud")
        row = layout.row(align=True)
        row.operator("midimotion.capture_list", icon="VIEWZOOM")
        if s is None:
            row.operator("midimotion.capture_live", icon="PLAY")
            return
        row.operator("midimotion.capture_stop", icon="CANCEL")

        st = s.status()
        box = layout.box()
        box.label(text=s.device_info["name"], icon="OUTLINER_OB_EMPTY")
        box.label(text="%s, %.0f Hz, %d samples, %d lost" % (st["state"], st["measured_rate_hz"], st["samples"],
                                                               st["dropped"]))
        if st["state"] in ("disconnected", "failed"):
            box.label(text=st["message"], icon="ERROR")

        box = layout.box()
        box.label(text="Calibration", icon="ARMATURE_DATA")
        row = box.row(align=True)
        row.operator("midimotion.capture_calibrate", text="Shoulders").pose = "shoulders"
        row.operator("midimotion.capture_calibrate", text="Rest").pose = "rest"
        cal = s.calibration
        if cal.valid:
            box.label(text="Arms %.2f / %.2f m" % (cal.left_arm_length, cal.right_arm_length))
        else:
            box.label(text="Hands on shoulders, then arms hanging down")
        box.prop(p, "shoulder_height")

        box = layout.box()
        box.label(text="Record", icon="REC")
        box.prop(p, "count_in_s")
        box.prop(p, "fps")
        box.prop(p, "hands")
        box.prop(p, "save_raw")
        if s.phase == "count_in":
            box.label(text="Count-in: %.1f s" % s.count_in_left(), icon="TIME")
        elif s.phase == "recording":
            box.label(text="Recording... (Esc ends the take)", icon="REC")
        else:
            box.operator("midimotion.capture_record", icon="REC")


CLASSES = (MIDIMOTION_PT_capture,)
