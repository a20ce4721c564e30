"""What an edit of a boundary's properties does to the mesh (the update callbacks of
boundary_props.GAMerBoundary).

Editing a boundary's marker value relabels its faces (old value -> new value). A value that is 0 or
already used by another boundary of the same object is refused: the old value is put back and the
reason is stored in Object.gamer.boundary_message (shown in the Boundary Marking panel). Changing a
colour rewrites the colour attribute. In a file of a newer add-on (read-only) nothing is written.
"""
from . import markers, metadata
from .markers import UNMARKED


def _owner(boundary):
    """The object whose boundary list holds this boundary."""
    return boundary.id_data


def marker_changed(self, context):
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
    read_only = metadata.read_only_reason()
    problem = problem or read_only
    if problem is not None:
        if not read_only:          # a newer add-on's file: only put the old value back (the
            obj.gamer.boundary_message = problem   # panel's read-only banner says why)
        self.marker = old          # re-enters with new == applied_marker: no-op
        return
    markers.relabel_faces(obj, old, new)
    self.applied_marker = new
    obj.gamer.boundary_message = ""          # the panel shows refused edits only
    markers.update_marker_colors(obj)


def color_changed(self, context):
    if metadata.read_only_reason():
        return                     # a file of a newer add-on: write nothing to the mesh
    obj = _owner(self)
    if obj.type != 'MESH':
        return
    if obj.data.is_editmode:       # only this boundary's faces change colour
        mk = markers.read_face_markers(obj)
        markers.update_marker_colors(obj, mk == self.applied_marker, mk)
    else:
        markers.update_marker_colors(obj)
