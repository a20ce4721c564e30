"""Blender mesh object <-> numpy arrays (the only place the add-on touches mesh geometry).

Bulk data moves with foreach_get / foreach_set, never a Python loop per vertex or face. The object
is always passed explicitly. Arrays follow pygamer's conventions: V (n,3) float64, F (m,3) int32,
markers (m,) int32, masks (n,) / (m,) bool.

* Coordinates are the mesh's local coordinates, or world coordinates (obj.matrix_world applied)
  with world=True.
* Polygons with more than 3 corners (n-gons, quads) are triangulated through mesh.loop_triangles
  (Blender's own triangulation; the count is reported in MeshArrays.n_triangulated) or rejected with
  a MeshIOError when triangulate=False.
* Face markers are the INT attribute MARKER_ATTRIBUTE on the FACE domain (0 = unmarked); every
  triangle of a triangulated polygon takes its polygon's marker.
* read_surface() is what an operator reads (a pygamer SurfaceMesh and the arrays it came from),
  and writes go inside `with object_mode(obj):` (foreach_set data does not reach an edit mesh).
* write_mesh() into the same datablock keeps the user's other attributes (UVs, colours, creases,
  custom layers) when the topology is unchanged: only positions (and markers) are written.
  Otherwise the geometry is rebuilt, which drops the other attributes.
"""
import contextlib
from dataclasses import dataclass

import bmesh
import bpy
import numpy as np

from . import compat

MARKER_ATTRIBUTE = "gamer_marker"


class MeshIOError(ValueError):
    """A Blender mesh cannot be converted; the message names the object and what to do."""


@dataclass
class MeshArrays:
    """A triangle mesh read from a Blender object.

    vertices          (n,3) float64  vertex coordinates (local, or world when world is True)
    faces             (m,3) int32    triangle corners, indices into vertices, Blender winding
    markers           (m,)  int32    face markers from the gamer_marker attribute (0 = unmarked)
    vertex_selection  (n,)  bool     Blender vertex selection
    face_selection    (m,)  bool     selection of the polygon each triangle comes from
    face_polygon      (m,)  int32    index of the Blender polygon each triangle comes from
    n_polygons        int            number of Blender polygons
    n_triangulated    int            number of polygons with more than 3 corners that were split
    world             bool           whether matrix_world was applied
    """
    vertices: np.ndarray
    faces: np.ndarray
    markers: np.ndarray
    vertex_selection: np.ndarray
    face_selection: np.ndarray
    face_polygon: np.ndarray
    n_polygons: int
    n_triangulated: int
    world: bool


def _mesh_of(obj):
    if obj is None:
        raise MeshIOError("no object given: select a mesh object")
    if obj.type != 'MESH':
        raise MeshIOError(f"object '{obj.name}' is a {obj.type.lower()}, not a mesh")
    return obj.data


def _matrix(obj):
    return np.array(obj.matrix_world, dtype=np.float64)


def _get(collection, attr, n, dtype, width=1):
    buf = np.empty(n * width, dtype=dtype)
    collection.foreach_get(attr, buf)
    return buf if width == 1 else buf.reshape(n, width)


# Blender 3.4 stores vertex indices, loop starts and totals as unsigned ints: foreach_get/set
# with a uint32 buffer takes the raw memcpy path, about 10x faster than int32 (which converts
# item by item). Indices are < 2**31, so the same bytes viewed as int32 are the values.
def _get_index(collection, attr, n, width=1):
    return _get(collection, attr, n, np.uint32, width).view(np.int32)


def _set_index(collection, attr, values):
    collection.foreach_set(attr, np.ascontiguousarray(values, dtype=np.int32).ravel()
                           .view(np.uint32))


def _polygon_triangles(me):
    """Returns (faces (m,3) int32, face_polygon (m,) int32, n_triangulated) of a mesh."""
    n_poly = len(me.polygons)
    totals = _get_index(me.polygons, "loop_total", n_poly)
    n_big = int(np.count_nonzero(totals > 3))
    if n_poly and n_big == 0 and int(totals.min()) == 3:
        starts = _get_index(me.polygons, "loop_start", n_poly)
        loop_verts = _get_index(me.loops, "vertex_index", len(me.loops))
        if np.array_equal(starts, np.arange(0, 3 * n_poly, 3, dtype=np.int32)):
            faces = loop_verts.reshape(n_poly, 3)      # the usual layout: no gather needed
        else:
            faces = loop_verts[starts[:, None] + np.arange(3, dtype=np.int32)]
        return faces, np.arange(n_poly, dtype=np.int32), 0
    me.calc_loop_triangles()
    n_tri = len(me.loop_triangles)
    faces = _get_index(me.loop_triangles, "vertices", n_tri, 3)
    polygon = _get_index(me.loop_triangles, "polygon_index", n_tri)
    return faces, polygon, n_big


def ngon_count(obj):
    """Number of polygons with more than 3 corners in a mesh object."""
    me = _mesh_of(obj)
    totals = _get_index(me.polygons, "loop_total", len(me.polygons))
    return int(np.count_nonzero(totals > 3))


def read_markers(me):
    """Per-polygon markers (len(me.polygons),) int32 from the gamer_marker attribute, 0 if absent."""
    n_poly = len(me.polygons)
    attr = me.attributes.get(MARKER_ATTRIBUTE)
    if attr is None:
        return np.zeros(n_poly, dtype=np.int32)
    if attr.domain != 'FACE' or attr.data_type != 'INT':
        raise MeshIOError(
            f"mesh '{me.name}' has an attribute '{MARKER_ATTRIBUTE}' of type {attr.data_type} on "
            f"the {attr.domain} domain; GAMer markers must be INT on the FACE domain (rename or "
            "remove that attribute)")
    if me.is_editmode:
        # In Edit Mode the attribute arrays read as empty (even after update_from_editmode):
        # the values live in the edit mesh.
        bm = bmesh.from_edit_mesh(me)
        layer = bm.faces.layers.int.get(MARKER_ATTRIBUTE)
        if layer is None:
            return np.zeros(n_poly, dtype=np.int32)
        return np.fromiter((f[layer] for f in bm.faces), dtype=np.int32, count=len(bm.faces))
    return _get(attr.data, "value", n_poly, np.int32)


def read_mesh(obj, *, world=False, triangulate=True):
    """Reads a mesh object into MeshArrays.

    obj          a Blender object of type 'MESH' (its own mesh data, modifiers not applied); in Edit
                 Mode the edit mesh is synced first (obj.update_from_editmode()).
    world        apply obj.matrix_world to the coordinates (default False: local coordinates)
    triangulate  split polygons with more than 3 corners (default True); when False they are
                 rejected with a MeshIOError naming the first one.
    """
    me = _mesh_of(obj)
    if obj.mode == 'EDIT':
        obj.update_from_editmode()
    n_v = len(me.vertices)
    n_poly = len(me.polygons)
    if not triangulate:
        totals = _get_index(me.polygons, "loop_total", n_poly)
        big = np.flatnonzero(totals > 3)
        if big.size:
            first = int(big[0])
            raise MeshIOError(
                f"object '{obj.name}' has {big.size} polygon(s) with more than 3 corners (first: "
                f"polygon {first} with {int(totals[first])} corners); GAMer needs triangles: "
                "triangulate the mesh (Face > Triangulate Faces in Edit Mode) or allow n-gon "
                "triangulation")
    co = _get(me.vertices, "co", n_v, np.float32, 3)
    vertices = co.astype(np.float64)
    if world:
        m = _matrix(obj)
        vertices = vertices @ m[:3, :3].T + m[:3, 3]
    faces, face_polygon, n_big = _polygon_triangles(me)
    poly_markers = read_markers(me)
    poly_select = _get(me.polygons, "select", n_poly, bool)
    vsel = _get(me.vertices, "select", n_v, bool)
    return MeshArrays(
        vertices=vertices,
        faces=np.ascontiguousarray(faces, dtype=np.int32),
        markers=poly_markers[face_polygon],
        vertex_selection=vsel,
        face_selection=poly_select[face_polygon],
        face_polygon=face_polygon,
        n_polygons=n_poly,
        n_triangulated=n_big,
        world=bool(world),
    )


def read_triangles(obj, *, world=False, triangulate=True):
    """read_mesh, with a MeshIOError naming the object when it has no faces (every GAMer tool
    needs triangles)."""
    arrays = read_mesh(obj, world=world, triangulate=triangulate)
    if len(arrays.faces) == 0:
        raise MeshIOError(f"object '{obj.name}' has no faces ({len(arrays.vertices)} vertices); "
                          "the GAMer tools work on triangles")
    return arrays


def read_surface(obj, pygamer, *, world=False, triangulate=True):
    """The object's triangles as (MeshArrays, pygamer.SurfaceMesh with the face markers)."""
    arrays = read_triangles(obj, world=world, triangulate=triangulate)
    return arrays, pygamer.SurfaceMesh.from_arrays(arrays.vertices, arrays.faces, arrays.markers)


@contextlib.contextmanager
def object_mode(obj):
    """Object Mode for the block, and back to Edit Mode after it if obj (the active object) was in
    it: writes through foreach_set reach the mesh datablock, not an edit mesh. Yields whether obj
    was in Edit Mode."""
    edit = obj.mode == 'EDIT'
    if edit:
        bpy.ops.object.mode_set(mode='OBJECT')
    try:
        yield edit
    finally:
        if edit:
            bpy.ops.object.mode_set(mode='EDIT')


def _check_arrays(obj, vertices, faces, markers):
    v = np.asarray(vertices, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 3:
        raise MeshIOError(f"vertices for '{obj.name}' must have shape (n,3), got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise MeshIOError(f"vertices for '{obj.name}' contain NaN or infinite coordinates")
    f = np.asarray(faces)
    if f.ndim != 2 or f.shape[1] != 3 or (f.size and f.dtype.kind not in "iu"):
        raise MeshIOError(f"faces for '{obj.name}' must be an integer array of shape (m,3), "
                          f"got {f.dtype} {f.shape}")
    f = f.astype(np.int32, copy=False)
    if f.size and (int(f.min()) < 0 or int(f.max()) >= len(v)):
        raise MeshIOError(f"faces for '{obj.name}' index vertices outside 0..{len(v) - 1}")
    mk = None
    if markers is not None:
        mk = np.asarray(markers)
        if mk.shape != (len(f),) or (mk.size and mk.dtype.kind not in "iu"):
            raise MeshIOError(f"markers for '{obj.name}' must be an integer array of shape "
                              f"({len(f)},), got {mk.dtype} {mk.shape}")
        mk = mk.astype(np.int32, copy=False)
    return v, f, mk


def _marker_attribute(me):
    return attribute(me, MARKER_ATTRIBUTE, 'INT', 'FACE')


def write_mesh(obj, vertices, faces, markers=None, *, world=False):
    """Writes arrays back into obj's mesh datablock; returns 'POSITIONS' or 'REBUILT'.

    vertices  (n,3) float   coordinates (world coordinates when world=True; matrix_world is
                            inverted before they are stored)
    faces     (m,3) int     triangles indexing vertices
    markers   (m,)  int     face markers for the gamer_marker attribute, or None to leave them

    When n equals the vertex count and faces equal what read_mesh() gives for the current mesh
    (same triangles in the same order), only positions are written (and markers, per polygon,
    when every triangle of a polygon carries the same marker): the user's other attributes, UVs,
    n-gons and edges survive ('POSITIONS'). Otherwise the geometry is rebuilt from the arrays
    ('REBUILT'); other attributes are then lost. Needs Object Mode (edit-mode data would
    overwrite the result).
    """
    me = _mesh_of(obj)
    if obj.mode == 'EDIT':
        raise MeshIOError(f"object '{obj.name}' is in Edit Mode; switch to Object Mode before "
                          "writing mesh data")
    v, f, mk = _check_arrays(obj, vertices, faces, markers)
    if world:
        m = _matrix(obj)
        inv = np.linalg.inv(m)
        v = v @ inv[:3, :3].T + inv[:3, 3]
    co = np.ascontiguousarray(v, dtype=np.float32).ravel()

    if len(v) == len(me.vertices) and len(me.polygons):
        cur_faces, cur_poly, _ = _polygon_triangles(me)
        if cur_faces.shape == f.shape and np.array_equal(cur_faces, f):
            poly_mk = None
            if mk is not None:
                poly_mk = np.zeros(len(me.polygons), dtype=np.int32)
                poly_mk[cur_poly] = mk
                if not np.array_equal(poly_mk[cur_poly], mk):
                    poly_mk = None   # triangles of one polygon disagree: rebuild below
            if mk is None or poly_mk is not None:
                me.vertices.foreach_set("co", co)
                if poly_mk is not None:
                    _marker_attribute(me).data.foreach_set("value", poly_mk)
                me.update()
                return 'POSITIONS'

    me.clear_geometry()
    n_v, n_f = len(v), len(f)
    me.vertices.add(n_v)
    me.vertices.foreach_set("co", co)
    me.loops.add(3 * n_f)
    _set_index(me.loops, "vertex_index", f)
    me.polygons.add(n_f)
    _set_index(me.polygons, "loop_start", np.arange(0, 3 * n_f, 3, dtype=np.int32))
    _set_index(me.polygons, "loop_total", np.full(n_f, 3, dtype=np.int32))
    me.update(calc_edges=True)
    compat.repair_edge_selection(me)
    if mk is not None:
        _marker_attribute(me).data.foreach_set("value", mk)
    return 'REBUILT'


def _made_or_replaced(attributes, name, data_type, domain):
    attr = attributes.get(name)
    if attr is not None and (attr.domain != domain or attr.data_type != data_type):
        attributes.remove(attr)
        attr = None
    if attr is None:
        attr = attributes.new(name, data_type, domain)
    return attr


def attribute(mesh, name, data_type, domain):
    """The attribute `name` of a mesh datablock, made when missing; one of another type or domain
    (left by another tool or an older add-on) is replaced, so writing values cannot fail."""
    return _made_or_replaced(mesh.attributes, name, data_type, domain)


def color_attribute(mesh, name, data_type, domain):
    """The colour attribute `name` of a mesh datablock, made or replaced as attribute() does."""
    return _made_or_replaced(mesh.color_attributes, name, data_type, domain)


def write_point_values(obj, name, values):
    """values (n,) as the FLOAT attribute `name` on the POINT domain. Object Mode."""
    me = _mesh_of(obj)
    attribute(me, name, 'FLOAT', 'POINT').data.foreach_set(
        "value", np.ascontiguousarray(values, dtype=np.float32))
    me.update()


def show_point_colors(obj, name, rgba):
    """rgba (n,4) as the FLOAT_COLOR POINT attribute `name`, made the active colour attribute (what
    Solid shading with Attribute colour shows). Object Mode."""
    me = _mesh_of(obj)
    col = color_attribute(me, name, 'FLOAT_COLOR', 'POINT')
    col.data.foreach_set("color", np.ascontiguousarray(rgba, dtype=np.float32).ravel())
    if hasattr(me.color_attributes, "active_color"):
        me.color_attributes.active_color = col
    me.update()


def edge_vertices(obj):
    """Blender edges as vertex pairs, (k,2) int32."""
    me = _mesh_of(obj)
    return _get_index(me.edges, "vertices", len(me.edges), 2)


def edge_indices(obj, pairs):
    """Indices of the Blender edges joining the given vertex pairs ((k,2) int), in any order.

    Pairs that are not an edge of the mesh are skipped."""
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    edges = edge_vertices(obj).astype(np.int64)
    if not len(pairs) or not len(edges):
        return np.zeros(0, dtype=np.int64)
    n = int(max(edges.max(), pairs.max())) + 1
    keys = np.minimum(edges[:, 0], edges[:, 1]) * n + np.maximum(edges[:, 0], edges[:, 1])
    want = np.minimum(pairs[:, 0], pairs[:, 1]) * n + np.maximum(pairs[:, 0], pairs[:, 1])
    order = np.argsort(keys)
    pos = np.searchsorted(keys[order], want)
    pos = np.minimum(pos, len(keys) - 1)
    hit = keys[order][pos] == want
    return np.unique(order[pos[hit]])


def hidden_masks(obj):
    """(vertex_hidden (n,) bool, edge_hidden (len(mesh.edges),) bool) of a mesh object."""
    me = _mesh_of(obj)
    return (_get(me.vertices, "hide", len(me.vertices), bool),
            _get(me.edges, "hide", len(me.edges), bool))


def write_selection(obj, vertex_mask=None, edge_mask=None, face_mask=None):
    """Sets the Blender selection flags from boolean masks (None leaves that domain alone).

    vertex_mask (n,) bool, edge_mask (len(mesh.edges),) bool, face_mask (len(mesh.polygons),)
    bool. Needs Object Mode; Edit Mode picks the flags up when it is entered."""
    me = _mesh_of(obj)
    if obj.mode == 'EDIT':
        raise MeshIOError(f"object '{obj.name}' is in Edit Mode; switch to Object Mode before "
                          "writing the selection")
    for coll, mask, what in ((me.vertices, vertex_mask, "vertex"), (me.edges, edge_mask, "edge"),
                             (me.polygons, face_mask, "face")):
        if mask is None:
            continue
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != (len(coll),):
            raise MeshIOError(f"{what} mask for '{obj.name}' must have shape ({len(coll)},), "
                              f"got {mask.shape}")
        coll.foreach_set("select", mask)
    me.update()


def new_object(name, vertices, faces, markers=None, *, collection=None):
    """Creates a mesh object from arrays (local coordinates = the given ones), links it into
    collection (default: the scene's master collection) and returns it."""
    me = bpy.data.meshes.new(name)
    obj = bpy.data.objects.new(name, me)
    (collection or bpy.context.scene.collection).objects.link(obj)
    write_mesh(obj, vertices, faces, markers)
    return obj
