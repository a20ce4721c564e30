"""Where the add-on has the fix for a pygamer error, the Blender message names the panel and button.

pygamer's messages are written for plain Python: they name pygamer's functions and options
(`orient_outward`, `relative=False`) or no fix at all. in_blender(message) turns them into what a
Blender user clicks, in one place for every operator: REWRITES replaces pygamer's advice with the
add-on's, HINTS appends a sentence to an error whose fix (or whose offending faces) an add-on button
gives. A message no rule matches is returned unchanged. No bpy here: tests/python/test_faq.py
checks the FAQ's quotes of the Blender messages against this module without Blender.
"""
import re

# Where the panels put things, as the user reads them in the sidebar's GAMer tab.
_CONDITIONING = "Surface Mesh Conditioning"
_CHECK_TOPOLOGY = "Mesh Quality > Check Topology (with Select Problems, in Edit Mode)"
_FIX_WINDING = ("(Edit Mode: Mesh > Normals > Recalculate Outside, or Smooth with Fix Orientation "
                "First)")

# (pygamer's advice, the add-on's): the same fix, said as the add-on offers it.
REWRITES = (
    ("run orient_outward first", f"make the normals consistent first {_FIX_WINDING}"),
    ("fill its holes first", f"fill its holes first ({_CONDITIONING} > Fill Holes)"),
    ('mesh a grey-level image with mode "isovalue" or "threshold"',
     "import a grey-level image with Mode Grey Level or Threshold Mask"),
    ("give edge_length > 0 and an absolute margin (relative=False)",
     "set Edge Length > 0 and turn Relative Margin off (the operator's redo panel)"),
)

# (regex searched in the message, the sentence appended): a button that selects or fixes it.
HINTS = (
    (r"\bis self-intersecting: faces ",
     "Mesh Quality > Quality Checks > Intersections selects these faces; "
     f"{_CONDITIONING} > Repair Self-Intersections repairs them"),
    (r"\bis not closed: boundary edge ",
     f"{_CHECK_TOPOLOGY} selects the boundary edges; {_CONDITIONING} > Fill Holes closes the holes"),
    (r"\bis not manifold: edge ",
     f"{_CHECK_TOPOLOGY} selects the non-manifold edges; delete or separate the extra faces"),
    (r"\bis not consistently oriented: edge ", f"Make the normals consistent {_FIX_WINDING}"),
    (r"^region point .* lies outside its region",
     "Move the domain's Region Point Empty inside the region, or clear Region Point in the "
     "Tetrahedralization panel to let GAMer choose one"),
    (r"^TetGen (crashed|hit an internal error|ran out of memory)",
     f"Condition the domains first ({_CONDITIONING}: Smooth, Coarse Dense) or relax "
     "Tetrahedralization > Quality"),
    (r"^TetGen exceeded the time limit ", "Raise Time Limit in the Tetrahedralization panel "
     "(0 = no limit)"),
)


def hint(message):
    """The sentence in_blender appends to message, or None."""
    for pattern, sentence in HINTS:
        if re.search(pattern, message):
            return sentence
    return None


def in_blender(message):
    """message (a pygamer error, possibly with the add-on's object names) as a Blender user should
    read it: pygamer's advice replaced by the add-on's, and the hint of HINTS appended."""
    for pygamer_advice, addon_advice in REWRITES:
        message = message.replace(pygamer_advice, addon_advice)
    extra = hint(message)
    return f"{message}. {extra}" if extra else message
