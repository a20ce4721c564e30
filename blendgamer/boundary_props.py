"""Boundary data (Object.gamer.boundaries): named boundaries with a unique marker and a colour.

Where markers live (docs/markers.md):
* per face: the INT attribute "gamer_marker" on the FACE domain (mesh_io.MARKER_ATTRIBUTE) holds the
  boundary's MARKER VALUE; UNMARKED (0) means the face belongs to no boundary (gamer::kUnmarked).
* per object: Object.gamer.boundaries, one GAMerBoundary per boundary (name, marker, colour).
* display only: the BYTE_COLOR attribute "gamer_marker_color" on the CORNER domain, rewritten from
  the boundary colours (boundary_ops.update_marker_colors); never the user's materials.

Editing a boundary's marker value relabels its faces (old value -> new value). A value that is 0 or
already used by another boundary of the same object is refused: the old value is put back and the
reason is stored in Object.gamer.boundary_message (shown in the Boundary Marking panel) and printed.
Changing a colour rewrites the colour attribute.
"""
import bpy
from bpy.props import FloatVectorProperty, IntProperty
from bpy.types import PropertyGroup

UNMARKED = 0                                   # == gamer::kUnmarked; exporters write it as is
UNMARKED_COLOR = (0.8, 0.8, 0.8, 1.0)          # colour of unmarked faces in the colour attribute
UNLISTED_COLOR = (1.0, 0.0, 1.0, 1.0)          # faces whose marker no listed boundary has
MARKER_MIN, MARKER_MAX = -(2**31 - 1), 2**31 - 1


def _owner(boundary):
    """The object whose boundary list holds this boundary."""
    return boundary.id_data


def _marker_changed(self, context):
    obj = _owner(self)
    new, old = self.marker, self.applied_marker
    if new == old:
        return
    problem = None
    if new == UNMARKED:
        problem = (f"marker value {UNMARKED} is reserved for unmarked faces; boundary "
                   f"'{self.name}' keeps {old}")
    else:
        for other in obj.gamer.boundaries:
            if other != self and other.applied_marker == new:
                problem = (f"marker value {new} is already used by boundary '{other.name}' of "
                           f"'{obj.name}'; boundary '{self.name}' keeps {old} (marker values are "
                           "unique per object)")
                break
    from . import metadata
    read_only = metadata.read_only_reason()
    problem = problem or read_only
    if problem is not None:
        if not read_only:          # a newer add-on's file: only put the old value back (the
            obj.gamer.boundary_message = problem   # panel's read-only banner says why)
        self.marker = old          # re-enters with new == applied_marker: no-op
        return
    from . import boundary_ops
    boundary_ops.relabel_faces(obj, old, new)
    self.applied_marker = new
    obj.gamer.boundary_message = ""          # the panel shows refused edits only
    boundary_ops.update_marker_colors(obj)


def _color_changed(self, context):
    from . import boundary_ops, metadata
    if metadata.read_only_reason():
        return                     # a file of a newer add-on: write nothing to the mesh
    obj = _owner(self)
    if obj.type != 'MESH':
        return
    if obj.data.is_editmode:       # only this boundary's faces change colour
        mk = boundary_ops.read_face_markers(obj)
        boundary_ops.update_marker_colors(obj, mk == self.applied_marker, mk)
    else:
        boundary_ops.update_marker_colors(obj)


class GAMerBoundary(PropertyGroup):
    """One named boundary of an object: the faces whose gamer_marker equals `marker`."""
    # `name` (the display name) is PropertyGroup's own string property.
    marker: IntProperty(
        name="Marker", description="Integer written to the faces of this boundary and exported as "
        "their face marker; unique per object, never 0 (0 = unmarked)",
        default=1, min=MARKER_MIN, max=MARKER_MAX, update=_marker_changed)
    applied_marker: IntProperty(
        name="Applied Marker", description="The marker value the faces of this boundary carry "
        "(internal: lets an edit of Marker relabel the faces, or be refused)",
        default=1, min=MARKER_MIN, max=MARKER_MAX, options={'HIDDEN'})
    color: FloatVectorProperty(
        name="Colour", description="Colour of this boundary's faces in the gamer_marker_color "
        "attribute (Solid shading, Attribute colour)", subtype='COLOR', size=4, min=0.0, max=1.0,
        default=(0.8, 0.2, 0.2, 1.0), update=_color_changed)


def boundary_by_marker(obj, value):
    for b in obj.gamer.boundaries:
        if b.applied_marker == value:
            return b
    return None


def active_boundary(obj):
    g = obj.gamer
    if 0 <= g.active_boundary_index < len(g.boundaries):
        return g.boundaries[g.active_boundary_index]
    return None


_classes = (GAMerBoundary,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
