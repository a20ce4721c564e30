"""Boundary marking operators (docs/markers.md); the face-marker helpers they call are in
markers.py.

Operators: gamer.boundary_add, gamer.boundary_remove, gamer.boundary_remove_all,
gamer.boundary_assign, gamer.boundary_unassign, gamer.boundary_select (deselect=True to
deselect), gamer.select_marked_faces (unmarked=True for the unmarked ones),
gamer.show_marker_colors.
"""
import bpy
import numpy as np
from bpy.props import BoolProperty
from bpy.types import Operator

from . import metadata, polls, viewport_display
from .markers import (COLOR_ATTRIBUTE, PALETTE, UNMARKED, active_boundary, apply_face_selection,
                      face_flags, read_face_markers, relabel_faces, update_marker_colors,
                      write_face_markers)
from .text import plural


class _MarkerOperator:
    """What the operators here share: undo, and a poll on the active mesh of a writable file,
    in Edit Mode (needs_edit_mode: faces are picked by the selection) and with a boundary
    highlighted in the list (needs_boundary) when they need them."""
    bl_options = {'REGISTER', 'UNDO'}
    needs_edit_mode = False
    needs_boundary = False

    @classmethod
    def poll(cls, context):
        if not polls.active_mesh(cls, context, writable=True):
            return False
        obj = context.active_object
        if cls.needs_edit_mode and obj.mode != 'EDIT':
            cls.poll_message_set("Needs Edit Mode (faces are picked by the Edit-Mode selection)")
            return False
        return not cls.needs_boundary or polls.check(cls, active_boundary(obj) is not None,
                                                     "No boundary selected in the list: add one first")


class GAMER_OT_boundary_add(_MarkerOperator, Operator):
    """Add a boundary with an unused marker value and a distinct colour"""
    bl_idname = "gamer.boundary_add"
    bl_label = "Add Boundary"

    def execute(self, context):
        obj = context.active_object
        bnds = obj.gamer.boundaries
        used = {b.applied_marker for b in bnds}
        value = max([v for v in used if v > 0], default=0) + 1
        names = {b.name for b in bnds}
        k = len(bnds) + 1
        while f"Boundary {k}" in names:
            k += 1
        b = bnds.add()
        b.applied_marker = value          # first, so the marker update sees no change
        b.marker = value
        b.name = f"Boundary {k}"
        b.color = PALETTE[(len(bnds) - 1) % len(PALETTE)]
        obj.gamer.active_boundary_index = len(bnds) - 1
        metadata.stamp(obj)
        self.report({'INFO'}, f"{obj.name}: added boundary '{b.name}' with marker {value}")
        return {'FINISHED'}


class GAMER_OT_boundary_remove(_MarkerOperator, Operator):
    """Remove the selected boundary; its faces become unmarked (marker 0)"""
    bl_idname = "gamer.boundary_remove"
    bl_label = "Remove Boundary"
    needs_boundary = True

    def execute(self, context):
        obj = context.active_object
        g = obj.gamer
        b = active_boundary(obj)
        name, value = b.name, b.applied_marker
        n = relabel_faces(obj, value, UNMARKED)
        g.boundaries.remove(g.active_boundary_index)
        g.active_boundary_index = max(0, min(g.active_boundary_index, len(g.boundaries) - 1))
        update_marker_colors(obj)
        self.report({'INFO'}, f"{obj.name}: removed boundary '{name}' (marker {value}); "
                    f"{plural(n, 'face')} unmarked")
        return {'FINISHED'}


class GAMER_OT_boundary_remove_all(_MarkerOperator, Operator):
    """Remove every boundary of the active object; their faces become unmarked (marker 0)"""
    bl_idname = "gamer.boundary_remove_all"
    bl_label = "Remove All Boundaries"

    @classmethod
    def poll(cls, context):
        return super().poll(context) and polls.check(
            cls, len(context.active_object.gamer.boundaries) > 0, "The object has no boundaries")

    def invoke(self, context, event):
        return context.window_manager.invoke_confirm(self, event)

    def execute(self, context):
        obj = context.active_object
        g = obj.gamer
        k = len(g.boundaries)
        n = relabel_faces(obj, {b.applied_marker for b in g.boundaries}, UNMARKED)
        g.boundaries.clear()
        g.active_boundary_index = 0
        update_marker_colors(obj)
        self.report({'INFO'}, f"{obj.name}: removed {plural(k, 'boundary', 'boundaries')}; "
                              f"{plural(n, 'face')} unmarked")
        return {'FINISHED'}


def _write_markers(obj, mk, changed):
    """Writes the markers mk of the faces `changed` (a mask), with their colours."""
    write_face_markers(obj, mk, changed)
    update_marker_colors(obj, changed, mk)


class _SelectedFacesOperator(_MarkerOperator):
    """Assign and Remove: they change the markers of the faces selected in Edit Mode against the
    boundary highlighted in the list. execute hands relabel(obj, boundary, selection mask, face
    markers) what both read; relabel returns the operator's result."""
    needs_edit_mode = needs_boundary = True

    def execute(self, context):
        obj = context.active_object
        return self.relabel(obj, active_boundary(obj), face_flags(obj, "select"), read_face_markers(obj))


class GAMER_OT_boundary_assign(_SelectedFacesOperator, Operator):
    """Give the selected faces the marker of the selected boundary (Edit Mode)"""
    bl_idname = "gamer.boundary_assign"
    bl_label = "Assign"

    def relabel(self, obj, b, sel, mk):
        n = int(np.count_nonzero(sel))
        if n == 0:
            self.report({'WARNING'}, "No faces selected: select faces in Edit Mode first")
            return {'CANCELLED'}
        moved = int(np.count_nonzero((mk[sel] != UNMARKED) & (mk[sel] != b.applied_marker)))
        changed = sel & (mk != b.applied_marker)
        mk[sel] = b.applied_marker
        _write_markers(obj, mk, changed)
        metadata.stamp(obj)
        msg = f"{obj.name}: {plural(n, 'face')} assigned to '{b.name}' (marker {b.applied_marker})"
        if moved:
            msg += f", {moved} of them taken from other boundaries"
        self.report({'INFO'}, msg)
        return {'FINISHED'}


class GAMER_OT_boundary_unassign(_SelectedFacesOperator, Operator):
    """Unmark the selected faces that belong to the selected boundary (Edit Mode)"""
    bl_idname = "gamer.boundary_unassign"
    bl_label = "Remove"

    def relabel(self, obj, b, sel, mk):
        hit = sel & (mk == b.applied_marker)
        n = int(np.count_nonzero(hit))
        if n:
            mk[hit] = UNMARKED
            _write_markers(obj, mk, hit)
        self.report({'INFO'}, f"{obj.name}: {plural(n, 'selected face')} removed from "
                    f"'{b.name}' (now unmarked)")
        return {'FINISHED'}


def _select_mode_faces(context):
    # Entering Edit Mode in vertex mode would also select faces whose corners are all selected.
    context.tool_settings.mesh_select_mode = (False, False, True)


class GAMER_OT_boundary_select(_MarkerOperator, Operator):
    """Select (or deselect) the faces of the selected boundary (Edit Mode)"""
    bl_idname = "gamer.boundary_select"
    bl_label = "Select Boundary Faces"
    needs_edit_mode = needs_boundary = True

    deselect: BoolProperty(name="Deselect", description="Deselect the faces instead",
                           default=False)

    def execute(self, context):
        obj = context.active_object
        b = active_boundary(obj)
        if not self.deselect:
            _select_mode_faces(context)
        target = read_face_markers(obj) == b.applied_marker
        total = apply_face_selection(obj, target, 'REMOVE' if self.deselect else 'ADD')
        verb = "deselected" if self.deselect else "selected"
        self.report({'INFO'}, f"{obj.name}: {plural(int(target.sum()), 'face')} of '{b.name}' "
                    f"{verb} ({total} selected)")
        return {'FINISHED'}


class GAMER_OT_select_marked_faces(_MarkerOperator, Operator):
    """Select every face that belongs to a boundary (marker not 0), or every unmarked face
    (Edit Mode)"""
    bl_idname = "gamer.select_marked_faces"
    bl_label = "Select Marked Faces"
    needs_edit_mode = True

    unmarked: BoolProperty(name="Unmarked", description="Select the unmarked faces (marker 0) "
                           "instead of the marked ones", default=False)
    extend: BoolProperty(name="Extend", description="Keep the current selection", default=False)

    def execute(self, context):
        obj = context.active_object
        _select_mode_faces(context)
        mk = read_face_markers(obj)
        target = (mk == UNMARKED) if self.unmarked else (mk != UNMARKED)
        apply_face_selection(obj, target, 'ADD' if self.extend else 'SET')
        what = "unmarked" if self.unmarked else "marked"
        self.report({'INFO'}, f"{obj.name}: {plural(int(target.sum()), what + ' face')} selected")
        return {'FINISHED'}


class GAMER_OT_show_marker_colors(_MarkerOperator, Operator):
    """Rewrite the gamer_marker_color attribute from the boundary colours, make it the active
    colour attribute and show it (Solid shading, Attribute colour); materials are not touched"""
    bl_idname = "gamer.show_marker_colors"
    bl_label = "Show Marker Colours"

    def execute(self, context):
        obj = context.active_object
        update_marker_colors(obj)
        me = obj.data
        attr = me.color_attributes.get(COLOR_ATTRIBUTE)
        if attr is not None:
            me.color_attributes.active_color = attr
        n = viewport_display.show_attribute_colors(context)
        self.report({'INFO'}, f"{obj.name}: marker colours written to '{COLOR_ATTRIBUTE}'; "
                    f"{plural(n, '3D view')} set to Solid shading with Attribute colour")
        return {'FINISHED'}


_classes = (GAMER_OT_boundary_add, GAMER_OT_boundary_remove, GAMER_OT_boundary_remove_all,
            GAMER_OT_boundary_assign, GAMER_OT_boundary_unassign, GAMER_OT_boundary_select,
            GAMER_OT_select_marked_faces, GAMER_OT_show_marker_colors)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
