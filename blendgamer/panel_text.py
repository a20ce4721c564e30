"""Text in the sidebar panels: Blender labels neither wrap nor shrink, they are cut ("Regi...")
when wider than the sidebar, so long texts are broken into lines and long property names get a
label row of their own; and the read-only banner of a newer add-on's file (layout only)."""
import textwrap

from . import metadata

CHAR_PIXELS = 7.2          # average width of a character of the UI font at scale 1


def line_width(context, margin=40):
    """How many characters fit on a label line of the region (sidebar) of context."""
    region_width = context.region.width if context.region is not None else 300
    return max(20, int((region_width - margin) / (CHAR_PIXELS * context.preferences.view.ui_scale)))


def wrapped_labels(layout, context, text, icon='NONE', alert=False):
    """text as labels of one line each, the first with icon, the others indented to match;
    alert draws them in the alert colour."""
    col = layout.column(align=True)
    col.alert = alert
    lines = textwrap.wrap(text, line_width(context), break_on_hyphens=False) or [""]
    for i, line in enumerate(lines):
        col.label(text=line, icon=icon if i == 0 or icon == 'NONE' else 'BLANK1')
    return col


def labelled_prop(layout, data, prop, text):
    """A property under a label row of its own: for names too long to share a row with the
    field (an object field, a drop-down)."""
    col = layout.column(align=True)
    col.label(text=text)
    col.prop(data, prop, text="")
    return col


def read_only_box(layout):
    """The banner of a file of a newer add-on; returns whether the data is editable."""
    reason = metadata.read_only_reason()
    if reason:
        box = layout.box()
        box.label(text="Newer GAMer data: read-only", icon='ERROR')
        box.label(text="Update the add-on to edit it")
    return reason is None
