"""Text in the sidebar panels: Blender labels neither wrap nor shrink, they are cut ("Regi...")
when wider than the sidebar, so long texts are broken into lines and long property names get a
label row of their own; and the read-only banner of a newer add-on's file (layout only)."""
import blf

from . import metadata

# Blender's labels are cut where their text is wider than the room left by the sidebar's padding,
# a box and an icon column. Measured on the Tetrahedralization panel's screenshot (Blender 3.4, UI
# scale 1, the default 229-px sidebar): a boxed label with an icon shows at most 124 px of text as
# blf measures it at 11 points ("238 vertices, 1244 tets," 123 px fits; "Warning: the mesh misses",
# 130 px, is cut). Character counts do not work: digits are half the width of "W" or "m".
TEXT_POINTS = 11
LABEL_MARGIN = 105
DEFAULT_REGION_WIDTH = 229


def text_width(text):
    """The width of text in the UI font at UI scale 1, in pixels."""
    blf.size(0, TEXT_POINTS)
    return blf.dimensions(0, text)[0]


def available_width(context):
    """The text width a label of the region (sidebar) of context can show, at UI scale 1."""
    region_width = context.region.width if context.region is not None else DEFAULT_REGION_WIDTH
    return max(60.0, region_width / context.preferences.view.ui_scale - LABEL_MARGIN)


def fitting_lines(text, width):
    """text broken at spaces into lines no wider than width pixels; a word wider than a line on
    its own (a long path) is broken between characters, so that all of it shows."""
    lines, line = [], ""
    for word in text.split():
        candidate = f"{line} {word}" if line else word
        if text_width(candidate) <= width:
            line = candidate
            continue
        if line:
            lines.append(line)
        while len(word) > 1 and text_width(word) > width:
            cut = next((i for i in range(len(word) - 1, 0, -1) if text_width(word[:i]) <= width), 1)
            lines.append(word[:cut])
            word = word[cut:]
        line = word
    return lines + [line] if line else (lines or [""])


def wrapped_labels(layout, context, text, icon='NONE', alert=False, max_lines=None):
    """text as labels of one line each, the first with icon, the others indented to match;
    alert draws them in the alert colour. With max_lines, only the first max_lines lines are
    drawn, the last ending in "..." when lines are left out; returns how many were left out."""
    col = layout.column(align=True)
    col.alert = alert
    lines = fitting_lines(text, available_width(context))
    hidden = 0 if max_lines is None else max(0, len(lines) - max_lines)
    if hidden:
        lines = lines[:max_lines]
        lines[-1] += " ..."
    for i, line in enumerate(lines):
        col.label(text=line, icon=icon if i == 0 or icon == 'NONE' else 'BLANK1')
    return hidden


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
