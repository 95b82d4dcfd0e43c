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


# Sidebar text is clipped, not wrapped: report lines are wrapped at about
# this many pixels per character of the region's width.
_PIXELS_PER_CHAR = 7.0


def draw_report(layout, context, text, warning_prefix=None):
    """A report kept until the next run: each line wrapped to the sidebar's
    width; lines starting with ``warning_prefix`` shown with a warning icon."""
    import textwrap

    if not text:
        return
    width = getattr(context.region, "width", 300) or 300
    chars = max(20, int(width / _PIXELS_PER_CHAR) - 4)
    box = layout.box()
    col = box.column(align=True)
    for line in text.split("\n"):
        warn = bool(warning_prefix) and line.startswith(warning_prefix)
        if warn:
            line = line[len(warning_prefix):]
        for k, part in enumerate(textwrap.wrap(line, chars) or [""]):
            icon = ("ERROR" if k == 0 else "BLANK1") if warn else "NONE"
            col.label(text=part, icon=icon)
