"""Boundary marking operators and the face-marker helpers they share (docs/markers.md).

Face markers are the FACE INT attribute mesh_io.MARKER_ATTRIBUTE ("gamer_marker", 0 = unmarked)
holding the boundary's marker value. In Object Mode bulk work uses foreach_get/foreach_set on the
attributes and the polygon/vertex/edge selection flags. In Edit Mode the data lives in the edit
mesh, so bmesh is used (one pass to read a flag or layer, then only the faces that change are
written); switching to Object Mode and back would be vectorized but costs Blender far more
(about 15 s per round trip for 1M faces on the test machine, against ~1 s for the bmesh passes).

Operators: gamer.boundary_add, gamer.boundary_remove, gamer.boundary_remove_all,
gamer.boundary_assign, gamer.boundary_unassign, gamer.boundary_select (deselect=True to
deselect), gamer.select_marked_faces (unmarked=True for the unmarked ones),
gamer.show_marker_colors.
"""
import bpy
import numpy as np
from bpy.props import BoolProperty
from bpy.types import Operator

from . import mesh_io, viewport_display
from .boundary_props import UNLISTED_COLOR, UNMARKED, UNMARKED_COLOR, active_boundary
from .text import plural

MARKER_ATTRIBUTE = mesh_io.MARKER_ATTRIBUTE
COLOR_ATTRIBUTE = "gamer_marker_color"

# Distinct colours for new boundaries (cycled).
PALETTE = ((0.85, 0.15, 0.15, 1.0), (0.15, 0.65, 0.2, 1.0), (0.15, 0.35, 0.9, 1.0),
           (0.95, 0.75, 0.1, 1.0), (0.6, 0.2, 0.8, 1.0), (0.1, 0.75, 0.8, 1.0),
           (0.95, 0.45, 0.1, 1.0), (0.5, 0.5, 0.15, 1.0), (0.9, 0.4, 0.65, 1.0),
           (0.35, 0.2, 0.1, 1.0))


def _get(coll, attr, n, dtype, width=1):
    buf = np.empty(n * width, dtype=dtype)
    coll.foreach_get(attr, buf)
    return buf if width == 1 else buf.reshape(n, width)


# ---- face markers ----------------------------------------------------------------------------
# Object Mode: foreach_get/foreach_set on the attribute. Edit Mode: the values live in the edit mesh
# (the Mesh attribute arrays read as empty), so bmesh is used, touching only the faces that change.

def _bm(obj):
    import bmesh
    bm = bmesh.from_edit_mesh(obj.data)
    bm.faces.ensure_lookup_table()
    return bm


def _edit_done(obj):
    import bmesh
    bmesh.update_edit_mesh(obj.data, loop_triangles=False, destructive=False)


def read_face_markers(obj):
    """Per-polygon marker values (len(polygons),) int32; works in Object and Edit Mode."""
    if obj.data.is_editmode:
        bm = _bm(obj)
        layer = bm.faces.layers.int.get(MARKER_ATTRIBUTE)
        if layer is None:
            return np.zeros(len(bm.faces), dtype=np.int32)
        return np.fromiter((f[layer] for f in bm.faces), dtype=np.int32, count=len(bm.faces))
    return mesh_io.read_markers(obj.data)


def write_face_markers(obj, values, changed=None):
    """Writes per-polygon marker values, (len(polygons),) int. Object and Edit Mode.

    changed: optional bool mask of the faces whose value differs from the stored one (Edit Mode
    then writes only those; Object Mode always writes the whole array)."""
    me = obj.data
    values = np.ascontiguousarray(values, dtype=np.int32)
    n = len(_bm(obj).faces) if me.is_editmode else len(me.polygons)
    if values.shape != (n,):
        raise mesh_io.MeshIOError(f"markers for '{obj.name}' must have shape ({n},), got "
                                  f"{values.shape}")
    if me.is_editmode:
        bm = _bm(obj)
        layer = bm.faces.layers.int.get(MARKER_ATTRIBUTE)
        if layer is None:
            layer = bm.faces.layers.int.new(MARKER_ATTRIBUTE)
            changed = None
        faces = bm.faces
        idx = np.flatnonzero(changed) if changed is not None else np.arange(n)
        for i, v in zip(idx.tolist(), values[idx].tolist()):
            faces[i][layer] = v
        _edit_done(obj)
        return
    mesh_io._marker_attribute(me).data.foreach_set("value", values)
    me.update()


def relabel_faces(obj, old, new):
    """Faces carrying marker `old` get `new`; returns how many. Object or Edit Mode."""
    if obj.type != 'MESH':
        return 0
    if not obj.data.is_editmode and obj.data.attributes.get(MARKER_ATTRIBUTE) is None:
        return 0
    mk = read_face_markers(obj)
    hit = mk == old
    n = int(np.count_nonzero(hit))
    if n:
        mk[hit] = new
        write_face_markers(obj, mk, hit)
    return n


def face_flags(obj, flag):
    """Per-polygon 'select' or 'hide' flags, (len(polygons),) bool; Object and Edit Mode."""
    if obj.data.is_editmode:
        faces = _bm(obj).faces
        return np.fromiter((getattr(f, flag) for f in faces), dtype=bool, count=len(faces))
    me = obj.data
    return _get(me.polygons, flag, len(me.polygons), bool)


# ---- colours -----------------------------------------------------------------------------------

def face_colors(obj, markers):
    """(m,4) float32 RGBA per face from the boundary colours (unmarked / unlisted colours)."""
    out = np.empty((len(markers), 4), dtype=np.float32)
    out[:] = UNLISTED_COLOR
    out[markers == UNMARKED] = UNMARKED_COLOR
    bnds = obj.gamer.boundaries
    if len(bnds):
        values = np.array([b.applied_marker for b in bnds], dtype=np.int64)
        colors = np.array([tuple(b.color) for b in bnds], dtype=np.float32)
        order = np.argsort(values, kind="stable")
        values, colors = values[order], colors[order]
        pos = np.minimum(np.searchsorted(values, markers), len(values) - 1)
        hit = values[pos] == markers
        out[hit] = colors[pos[hit]]
    return out


def loop_polygons(me):
    """Index of the polygon of every loop, (len(loops),) int64."""
    n_poly = len(me.polygons)
    starts = _get(me.polygons, "loop_start", n_poly, np.int64)
    totals = _get(me.polygons, "loop_total", n_poly, np.int64)
    poly = np.repeat(np.arange(n_poly, dtype=np.int64), totals)
    offset = np.arange(len(poly), dtype=np.int64) - np.repeat(np.cumsum(totals) - totals, totals)
    out = np.empty(len(me.loops), dtype=np.int64)
    out[np.repeat(starts, totals) + offset] = poly
    return out


def update_marker_colors(obj, changed=None, markers=None):
    """Rewrites the gamer_marker_color attribute (CORNER, BYTE_COLOR) from the boundary colours.

    Materials and material slots are never touched. Object or Edit Mode; in Edit Mode `changed`
    (bool per face) limits the rewrite to those faces; `markers` saves re-reading them."""
    if obj is None or obj.type != 'MESH':
        return
    me = obj.data
    if me.is_editmode:
        bm = _bm(obj)
        mk = read_face_markers(obj) if markers is None else markers
        layer = bm.loops.layers.color.get(COLOR_ATTRIBUTE)
        if layer is None:
            layer = bm.loops.layers.color.new(COLOR_ATTRIBUTE)
            changed = None
        idx = np.flatnonzero(changed) if changed is not None else np.arange(len(mk))
        colors = face_colors(obj, mk[idx])
        faces = bm.faces
        for i, c in zip(idx.tolist(), colors.tolist()):
            for loop in faces[i].loops:
                loop[layer] = c
        _edit_done(obj)
        return
    if not len(me.polygons):
        return
    colors = face_colors(obj, read_face_markers(obj) if markers is None else markers)
    attr = mesh_io.color_attribute(me, COLOR_ATTRIBUTE, 'BYTE_COLOR', 'CORNER')
    attr.data.foreach_set("color", np.ascontiguousarray(colors[loop_polygons(me)]).ravel())
    me.update()


# ---- selection ---------------------------------------------------------------------------------

def _used(me, face_mask, what):
    """Vertex ('vertex_index') or edge ('edge_index') mask of the loops of the masked faces."""
    n = len(me.vertices) if what == "vertex_index" else len(me.edges)
    idx = _get(me.loops, what, len(me.loops), np.int64)
    lp = loop_polygons(me)
    mask = np.zeros(n, dtype=bool)
    mask[idx[face_mask[lp]]] = True
    return mask


def apply_face_selection(obj, target, mode):
    """Changes the face selection by the (len(polygons),) bool mask `target`; Object or Edit Mode.

    mode 'ADD' selects the target faces (with their edges and vertices), 'SET' selects exactly
    them, 'REMOVE' deselects them (edges and vertices stay selected if a selected face uses them).
    Hidden faces are never selected. Returns the number of faces selected afterwards."""
    target = np.asarray(target, dtype=bool) & ~face_flags(obj, "hide")
    if obj.data.is_editmode:
        return _edit_face_selection(obj, target, mode)
    me = obj.data
    n_poly = len(me.polygons)
    old_f = _get(me.polygons, "select", n_poly, bool)
    old_v = _get(me.vertices, "select", len(me.vertices), bool)
    old_e = _get(me.edges, "select", len(me.edges), bool)
    if mode == 'ADD':
        f = old_f | target
        v = old_v | _used(me, target, "vertex_index")
        e = old_e | _used(me, target, "edge_index")
    elif mode == 'SET':
        f = target
        v = _used(me, f, "vertex_index")
        e = _used(me, f, "edge_index")
    else:
        f = old_f & ~target
        v = (old_v & ~_used(me, target, "vertex_index")) | _used(me, f, "vertex_index")
        e = (old_e & ~_used(me, target, "edge_index")) | _used(me, f, "edge_index")
    me.vertices.foreach_set("select", v)
    me.edges.foreach_set("select", e)
    me.polygons.foreach_set("select", f)
    me.update()
    return int(np.count_nonzero(f))


def _edit_face_selection(obj, target, mode):
    bm = _bm(obj)
    faces = bm.faces
    old = face_flags(obj, "select")
    if mode == 'SET':
        for elems in (bm.faces, bm.edges, bm.verts):
            for el in elems:
                if el.select:
                    el.select = False
        old = np.zeros_like(old)
        mode = 'ADD'
    if mode == 'ADD':
        for i in np.flatnonzero(target & ~old).tolist():
            faces[i].select_set(True)          # flushes to its edges and vertices
        new = old | target
    else:
        idx = np.flatnonzero(target & old).tolist()
        for i in idx:
            faces[i].select_set(False)         # deselects its edges and vertices too ...
        verts, edges = set(), set()
        for i in idx:
            verts.update(faces[i].verts)
            edges.update(faces[i].edges)
        for el in verts | edges:               # ... so give back those a selected face uses
            if any(f.select for f in el.link_faces):
                el.select = True
        new = old & ~target
    _edit_done(obj)
    return int(np.count_nonzero(new))


# ---- operators ---------------------------------------------------------------------------------

def _poll_mesh(cls, context, edit=False, boundary=False):
    from . import metadata
    obj = context.active_object
    if obj is None or obj.type != 'MESH':
        cls.poll_message_set("Select a mesh object")
        return False
    if not metadata.poll_writable(cls):
        return False
    if edit and obj.mode != 'EDIT':
        cls.poll_message_set("Needs Edit Mode (faces are picked by the Edit-Mode selection)")
        return False
    if boundary and active_boundary(obj) is None:
        cls.poll_message_set("No boundary selected in the list: add one first")
        return False
    return True


class GAMER_OT_boundary_add(Operator):
    """Add a boundary with an unused marker value and a distinct colour"""
    bl_idname = "gamer.boundary_add"
    bl_label = "Add Boundary"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _poll_mesh(cls, context)

    def execute(self, context):
        from . import metadata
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


def _unmark(obj, values):
    """Sets the faces carrying any of `values` to UNMARKED; returns how many."""
    if not values:
        return 0
    mk = read_face_markers(obj)
    hit = np.isin(mk, np.array(sorted(values), dtype=np.int32))
    n = int(np.count_nonzero(hit))
    if n:
        mk[hit] = UNMARKED
        write_face_markers(obj, mk, hit)
    return n


class GAMER_OT_boundary_remove(Operator):
    """Remove the selected boundary; its faces become unmarked (marker 0)"""
    bl_idname = "gamer.boundary_remove"
    bl_label = "Remove Boundary"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _poll_mesh(cls, context, boundary=True)

    def execute(self, context):
        obj = context.active_object
        g = obj.gamer
        b = active_boundary(obj)
        name, value = b.name, b.applied_marker
        n = _unmark(obj, {value})
        g.boundaries.remove(g.active_boundary_index)
        g.active_boundary_index = max(0, min(g.active_boundary_index, len(g.boundaries) - 1))
        update_marker_colors(obj)
        self.report({'INFO'}, f"{obj.name}: removed boundary '{name}' (marker {value}); "
                    f"{plural(n, 'face')} unmarked")
        return {'FINISHED'}


class GAMER_OT_boundary_remove_all(Operator):
    """Remove every boundary of the active object; their faces become unmarked (marker 0)"""
    bl_idname = "gamer.boundary_remove_all"
    bl_label = "Remove All Boundaries"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        if not _poll_mesh(cls, context):
            return False
        if not len(context.active_object.gamer.boundaries):
            cls.poll_message_set("The object has no boundaries")
            return False
        return True

    def invoke(self, context, event):
        return context.window_manager.invoke_confirm(self, event)

    def execute(self, context):
        obj = context.active_object
        g = obj.gamer
        k = len(g.boundaries)
        n = _unmark(obj, {b.applied_marker for b in g.boundaries})
        g.boundaries.clear()
        g.active_boundary_index = 0
        update_marker_colors(obj)
        self.report({'INFO'}, f"{obj.name}: removed {plural(k, 'boundary', 'boundaries')}; "
                              f"{plural(n, 'face')} unmarked")
        return {'FINISHED'}


class GAMER_OT_boundary_assign(Operator):
    """Give the selected faces the marker of the selected boundary (Edit Mode)"""
    bl_idname = "gamer.boundary_assign"
    bl_label = "Assign"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _poll_mesh(cls, context, edit=True, boundary=True)

    def execute(self, context):
        from . import metadata
        obj = context.active_object
        b = active_boundary(obj)
        sel = face_flags(obj, "select")
        n = int(np.count_nonzero(sel))
        if n == 0:
            self.report({'WARNING'}, "No faces selected: select faces in Edit Mode first")
            return {'CANCELLED'}
        mk = read_face_markers(obj)
        moved = int(np.count_nonzero((mk[sel] != UNMARKED) & (mk[sel] != b.applied_marker)))
        changed = sel & (mk != b.applied_marker)
        mk[sel] = b.applied_marker
        write_face_markers(obj, mk, changed)
        update_marker_colors(obj, changed, mk)
        metadata.stamp(obj)
        msg = f"{obj.name}: {plural(n, 'face')} assigned to '{b.name}' (marker {b.applied_marker})"
        if moved:
            msg += f", {moved} of them taken from other boundaries"
        self.report({'INFO'}, msg)
        return {'FINISHED'}


class GAMER_OT_boundary_unassign(Operator):
    """Unmark the selected faces that belong to the selected boundary (Edit Mode)"""
    bl_idname = "gamer.boundary_unassign"
    bl_label = "Remove"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _poll_mesh(cls, context, edit=True, boundary=True)

    def execute(self, context):
        obj = context.active_object
        b = active_boundary(obj)
        sel = face_flags(obj, "select")
        mk = read_face_markers(obj)
        hit = sel & (mk == b.applied_marker)
        n = int(np.count_nonzero(hit))
        if n:
            mk[hit] = UNMARKED
            write_face_markers(obj, mk, hit)
            update_marker_colors(obj, hit, mk)
        self.report({'INFO'}, f"{obj.name}: {plural(n, 'selected face')} removed from "
                    f"'{b.name}' (now unmarked)")
        return {'FINISHED'}


def _select_mode_faces(context):
    # Entering Edit Mode in vertex mode would also select faces whose corners are all selected.
    context.tool_settings.mesh_select_mode = (False, False, True)


class GAMER_OT_boundary_select(Operator):
    """Select (or deselect) the faces of the selected boundary (Edit Mode)"""
    bl_idname = "gamer.boundary_select"
    bl_label = "Select Boundary Faces"
    bl_options = {'REGISTER', 'UNDO'}

    deselect: BoolProperty(name="Deselect", description="Deselect the faces instead",
                           default=False)

    @classmethod
    def poll(cls, context):
        return _poll_mesh(cls, context, edit=True, boundary=True)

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


class GAMER_OT_select_marked_faces(Operator):
    """Select every face that belongs to a boundary (marker not 0), or every unmarked face
    (Edit Mode)"""
    bl_idname = "gamer.select_marked_faces"
    bl_label = "Select Marked Faces"
    bl_options = {'REGISTER', 'UNDO'}

    unmarked: BoolProperty(name="Unmarked", description="Select the unmarked faces (marker 0) "
                           "instead of the marked ones", default=False)
    extend: BoolProperty(name="Extend", description="Keep the current selection", default=False)

    @classmethod
    def poll(cls, context):
        return _poll_mesh(cls, context, edit=True)

    def execute(self, context):
        obj = context.active_object
        _select_mode_faces(context)
        mk = read_face_markers(obj)
        target = (mk == UNMARKED) if self.unmarked else (mk != UNMARKED)
        apply_face_selection(obj, target, 'ADD' if self.extend else 'SET')
        what = "unmarked" if self.unmarked else "marked"
        self.report({'INFO'}, f"{obj.name}: {plural(int(target.sum()), what + ' face')} selected")
        return {'FINISHED'}


class GAMER_OT_show_marker_colors(Operator):
    """Rewrite the gamer_marker_color attribute from the boundary colours, make it the active
    colour attribute and show it (Solid shading, Attribute colour); materials are not touched"""
    bl_idname = "gamer.show_marker_colors"
    bl_label = "Show Marker Colours"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _poll_mesh(cls, context)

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
