"""Boundary data (Object.gamer.boundaries): named boundaries with a unique marker and a colour.

Where markers live (docs/markers.md):
* per face: the INT attribute "gamer_marker" on the FACE domain (mesh_io.MARKER_ATTRIBUTE) holds the
  boundary's MARKER VALUE; markers.UNMARKED (0) means the face belongs to no boundary (gamer::kUnmarked).
* per object: Object.gamer.boundaries, one GAMerBoundary per boundary (name, marker, colour).
* display only: the BYTE_COLOR attribute "gamer_marker_color" on the CORNER domain, rewritten from
  the boundary colours (markers.update_marker_colors); never the user's materials.

Declarations only; what an edit of a marker value or a colour does is in boundary_updates.py.
"""
import bpy
from bpy.props import FloatVectorProperty, IntProperty
from bpy.types import PropertyGroup

from .boundary_updates import color_changed, marker_changed

MARKER_MIN, MARKER_MAX = -(2**31 - 1), 2**31 - 1


class GAMerBoundary(PropertyGroup):
    """One named boundary of an object: the faces whose gamer_marker equals `marker`."""
    # `name` (the display name) is PropertyGroup's own string property.
    marker: IntProperty(
        name="Marker", description="Integer written to the faces of this boundary and exported as "
        "their face marker; unique per object, never 0 (0 = unmarked)",
        default=1, min=MARKER_MIN, max=MARKER_MAX, update=marker_changed)
    applied_marker: IntProperty(
        name="Applied Marker", description="The marker value the faces of this boundary carry "
        "(internal: lets an edit of Marker relabel the faces, or be refused)",
        default=1, min=MARKER_MIN, max=MARKER_MAX, options={'HIDDEN'})
    color: FloatVectorProperty(
        name="Colour", description="Colour of this boundary's faces in the gamer_marker_color "
        "attribute (Solid shading, Attribute colour)", subtype='COLOR', size=4, min=0.0, max=1.0,
        default=(0.8, 0.2, 0.2, 1.0), update=color_changed)


_classes = (GAMerBoundary,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
