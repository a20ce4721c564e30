"""Face markers and the boundary list that names them: reading, writing and relabelling the
per-face marker values, the display colours made from the boundary colours, and face selection by
marker (docs/markers.md). The one place besides mesh_io that writes marker data to a mesh; the
boundary operators, the property callbacks, the importers and the BlendGAMer 2 migration call it.

Face markers are the FACE INT attribute mesh_io.MARKER_ATTRIBUTE ("gamer_marker", 0 = unmarked)
holding the boundary's marker value. In Object Mode bulk work uses foreach_get/foreach_set on the
attributes and the polygon/vertex/edge selection flags. In Edit Mode the data lives in the edit
mesh (the Mesh attribute arrays read as empty), so bmesh is used (one pass to read a flag or layer,
then only the faces that change are written); switching to Object Mode and back would be
vectorized but costs Blender far more (about 15 s per round trip for 1M faces on the test machine,
against ~1 s for the bmesh passes).
"""
import bmesh
import numpy as np

from . import mesh_io

MARKER_ATTRIBUTE = mesh_io.MARKER_ATTRIBUTE
COLOR_ATTRIBUTE = "gamer_marker_color"
UNMARKED = 0                                   # == gamer::kUnmarked; exporters write it as is
UNMARKED_COLOR = (0.8, 0.8, 0.8, 1.0)          # colour of unmarked faces in the colour attribute
UNLISTED_COLOR = (1.0, 0.0, 1.0, 1.0)          # faces whose marker no listed boundary has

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

def _bm(obj):
    bm = bmesh.from_edit_mesh(obj.data)
    bm.faces.ensure_lookup_table()
    return bm


def _edit_done(obj):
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
    """Faces carrying marker `old` (or any of the markers of an iterable `old`) get `new`; returns
    how many. Object or Edit Mode."""
    old = sorted(old) if hasattr(old, "__iter__") else [old]
    if obj.type != 'MESH' or not old:
        return 0
    if not obj.data.is_editmode and obj.data.attributes.get(MARKER_ATTRIBUTE) is None:
        return 0
    mk = read_face_markers(obj)
    hit = np.isin(mk, np.array(old, dtype=np.int32))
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


# ---- the boundary list -------------------------------------------------------------------------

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
