"""The sidebar tab (3D View > N > MIDI Motion) that the other panels join."""

import bpy

ORDER = 0
CATEGORY = "MIDI Motion"


class SidebarPanel:
    """Where every panel of the add-on is: the 3D View's sidebar, in the
    MIDI Motion tab. A panel class lists it before ``bpy.types.Panel``."""
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = CATEGORY


class MIDIMOTION_PT_main(SidebarPanel, bpy.types.Panel):
    bl_label = "MIDI Motion"
    bl_idname = "MIDIMOTION_PT_main"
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


def wrapped(context, text):
    """``text`` cut into lines that fit the region's width."""
    import textwrap

    width = getattr(context.region, "width", 300) or 300
    chars = max(20, int(width / _PIXELS_PER_CHAR) - 4)
    return textwrap.wrap(text, chars) or [""]


def draw_wrapped(layout, context, text, icon="NONE"):
    """A label wrapped to the sidebar's width (the icon on its first line)."""
    col = layout.column(align=True)
    for k, part in enumerate(wrapped(context, text)):
        col.label(text=part, icon=icon if k == 0 else ("BLANK1" if icon != "NONE" else "NONE"))


def draw_report(layout, context, text, warning_prefix=None):
    """A report kept until the next run: each line wrapped to the sidebar's
    width; lines starting with ``warning_prefix`` shown with a warning icon."""
    if not text:
        return
    col = layout.box().column(align=True)
    for line in text.split("\n"):
        warn = bool(warning_prefix) and line.startswith(warning_prefix)
        draw_wrapped(col, context, line[len(warning_prefix):] if warn else line, "ERROR" if warn else "NONE")
