"""The sidebar tab (3D View > N > MIDI Motion) that the other panels join."""

import bpy

ORDER = 0
CATEGORY = "MIDI Motion"


class MIDIMOTION_PT_main(bpy.types.Panel):
    bl_label = "MIDI Motion"
    bl_idname = "MIDIMOTION_PT_main"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = CATEGORY
    bl_order = 0

    def draw(self, context):
        from .. import bl_info
        from ..blender.core import midimotion

        col = self.layout.column(align=True)
        col.label(text="MIDI Motion %d.%d.%d" % bl_info["version"])
        col.label(text="Core %s" % midimotion.__version__)


CLASSES = (MIDIMOTION_PT_main,)
