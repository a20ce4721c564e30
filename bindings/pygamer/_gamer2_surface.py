"""pygamer.gamer2.SurfaceMesh: GAMer 2's SurfaceMesh methods over one of our pygamer.SurfaceMesh.

The wrapper holds our mesh (positions, faces, face markers, domain settings) and what GAMer 2 kept in
the mesh and we keep outside it: vertex, edge and face selection and vertex markers. Conditioning
passes the vertex selection as our mask (GAMer 2's rule: only selected vertices change). Handles
(pygamer._gamer2_simplices) read and write cached arrays in O(1); a cache written through a handle
is put back into our mesh once, before the next operation.
"""
import warnings
from array import array

import numpy as np

# By name: pygamer's namespace holds functions called coarsen and report, which hide those modules.
from . import _core, smoothing
from .coarsen import coarsen, coarsen_dense, coarsen_flat, fill_holes
from .report import curvature, topology_summary
from ._gamer2_queries import SimplexQueries
from ._gamer2_simplices import EdgeID, FaceID, IDs, VertexID

#: GAMer 2's regionPoint sentinel for "find one automatically" (DBL_MAX), our None.
NO_REGION_POINT = np.finfo(np.float64).max


class SelectionWarning(UserWarning):
    """An operation that acts on selected vertices ran with none selected, so it changed nothing."""


def ours_to_gamer2(markers):
    """Our face markers (0 = unmarked) as GAMer 2's (-1 = unmarked)."""
    m = np.asarray(markers, dtype=np.int32)
    return np.where(m == 0, np.int32(-1), m)


def count(name, doc):
    """A read-only property: the count `name` of the layer mesh's own mesh (.mesh)."""
    return property(lambda self: getattr(self.mesh, name), doc=doc)


def _constraint(attr, convert, doc):
    """A Global property kept on the layer mesh (GAMer 2 had two fields where we have max_volume)."""
    def get(self):
        return getattr(self._s, attr)

    def put(self, value):
        setattr(self._s, attr, convert(value))
        self._s._apply_volume_constraint()
    return property(get, put, doc=doc)


def _bytes_of(mask):
    return bytearray(np.ascontiguousarray(mask, dtype=bool).tobytes())


class Global:
    """GAMer 2's mesh root (mesh.getRoot()): the domain settings makeTetMesh reads, as views of ours.

    marker (int, -1 = unmarked; our domain_marker 0), ishole (is_hole), volumeConstraint (float) and
    useVolumeConstraint (bool) (together our max_volume: None unless used), regionPoint ((3,) array;
    all DBL_MAX = find one automatically, our None)."""
    __slots__ = ("_s",)

    def __init__(self, s):
        self._s = s

    @property
    def marker(self):
        return -1 if self._s._m.domain_marker == 0 else self._s._m.domain_marker

    @marker.setter
    def marker(self, value):
        self._s._m.domain_marker = 0 if value == -1 else int(value)

    @property
    def ishole(self):
        return self._s._m.is_hole

    @ishole.setter
    def ishole(self, value):
        self._s._m.is_hole = bool(value)

    volumeConstraint = _constraint("_volume_constraint", float, "Largest tetrahedron volume, when used.")
    useVolumeConstraint = _constraint("_use_volume_constraint", bool, "Whether volumeConstraint applies.")

    @property
    def regionPoint(self):
        p = self._s._m.region_point
        return np.full(3, NO_REGION_POINT) if p is None else np.asarray(p, dtype=np.float64)

    @regionPoint.setter
    def regionPoint(self, value):
        p = np.asarray(value, dtype=np.float64).reshape(3)
        self._s._m.region_point = None if (p >= NO_REGION_POINT).all() else tuple(p.tolist())


def compact_copy(mesh):
    """A copy of our mesh whose vertex handles are its rows 0..n-1 (as after from_arrays), with its
    domain settings: coarsening reports vertices by handle, and removals leave gaps."""
    copy = _core.SurfaceMesh._from_arrays(mesh.vertices, mesh.faces.astype(np.int64), mesh.markers)[0]
    copy.domain_marker, copy.is_hole, copy.region_point = mesh.domain_marker, mesh.is_hole, mesh.region_point
    copy.max_volume = mesh.max_volume
    return copy


class SurfaceMesh(SimplexQueries):
    """A GAMer 2 SurfaceMesh. SurfaceMesh() is empty; SurfaceMesh(mesh) holds a copy of one of our
    pygamer.SurfaceMesh (.mesh gives the one under it back). Vertex keys are the rows 0..nVertices-1
    of our mesh; coarsening and fillHoles renumber them (GAMer 2 left gaps)."""

    def __init__(self, mesh=None):
        if mesh is None:
            mesh = _core.SurfaceMesh._from_arrays(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))[0]
            mesh.domain_marker = 0
        elif not isinstance(mesh, _core.SurfaceMesh):
            raise TypeError(f"SurfaceMesh(mesh): mesh must be a pygamer.SurfaceMesh, got {type(mesh).__name__}")
        else:
            mesh = compact_copy(mesh)
        self._adopt(mesh)

    @classmethod
    def _of(cls, mesh):
        """Wraps our mesh itself, which must have compact handles (built from arrays, nothing removed)."""
        s = cls.__new__(cls)
        s._adopt(mesh)
        return s

    def _adopt(self, mesh):
        self._m = mesh
        self._vgen = self._fgen = 0
        self._volume_constraint = -1.0 if mesh.max_volume is None else float(mesh.max_volume)
        self._use_volume_constraint = mesh.max_volume is not None
        self._vsel = bytearray(mesh.n_vertices)
        self._vmark = np.full(mesh.n_vertices, -1, dtype=np.int32)
        self._fsel = bytearray(mesh.n_faces)
        self._forget_arrays()

    # ---- the caches handles read and write -------------------------------------------------------
    def _forget_arrays(self):
        self._V = self._F = self._F_lists = self._mk = self._E = self._esel = self._face_rows = self._nbrs = None
        self._nE = self._vfaces = self._bd = None
        self._V_dirty = self._mk_dirty = False

    def _positions(self):
        if self._V is None:
            self._V = self._m.vertices
        return self._V

    def _positions_for_write(self):
        self._V_dirty = True
        return self._positions()

    def _faces(self):
        if self._F is None:
            self._F = self._m.faces
        return self._F

    def _face_lists(self):
        # Rows as Python lists: what handles hand out, without a numpy scalar per call.
        if self._F_lists is None:
            self._F_lists = self._faces().tolist()
        return self._F_lists

    def _marker_cells(self):
        # An array.array: storing one entry costs a fraction of a numpy item assignment.
        if self._mk is None:
            self._mk = array("i", self._m.markers.tobytes())
        return self._mk

    def _markers(self):
        return np.frombuffer(self._marker_cells(), dtype=np.int32)

    def _markers_for_write(self):
        self._mk_dirty = True
        return self._marker_cells()

    def _edges(self):
        if self._E is None:
            F = self._faces().astype(np.int64)
            pairs = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
            E, self._nE = np.unique(pairs, axis=0, return_counts=True) if len(pairs) else (pairs, np.zeros(0, int))
            self._E = E.astype(np.int32)
        return self._E

    def _edge_faces(self):
        """(nEdges,) how many faces each edge has."""
        self._edges()
        return self._nE

    def _edge_selection(self):
        if self._esel is None:
            self._esel = bytearray(len(self._edges()))
        return self._esel

    def _neighbours(self, row):
        if self._nbrs is None:
            E = self._edges().astype(np.int64)
            both = np.concatenate([E, E[:, ::-1]])
            both = both[np.lexsort((both[:, 1], both[:, 0]))]
            starts = np.searchsorted(both[:, 0], np.arange(self._m.n_vertices + 1))
            self._nbrs = (both[:, 1], starts)
        other, starts = self._nbrs
        return other[starts[row]:starts[row + 1]].tolist()

    def _sync(self):
        """Put what handles wrote into our mesh (once), so an operation sees it."""
        if self._V_dirty:
            self._m.set_vertices(self._V)
            self._V_dirty = False
        if self._mk_dirty:
            self._m.set_markers(self._markers().copy())
            self._mk_dirty = False
        return self._m

    def _changed(self, vertex_source=None, faces_renumbered=False):
        """After an operation: drop the caches. When vertices were renumbered, carry the vertex selection
        and markers over (vertex_source: old row of each new row, -1 = new vertex) and out-date vertex
        handles; when faces were (always with vertices), select the faces whose three vertices are
        selected and out-date face and edge handles."""
        faces_renumbered = faces_renumbered or vertex_source is not None
        if vertex_source is not None:
            self._m = compact_copy(self._m)  # rows are handles again, for the next operation
            self._vgen += 1
            src = np.asarray(vertex_source, dtype=np.int64)
            old_sel = np.frombuffer(bytes(self._vsel), dtype=bool)
            sel = np.where(src >= 0, old_sel[np.maximum(src, 0)], False) if len(old_sel) else np.zeros(len(src), bool)
            marks = np.where(src >= 0, self._vmark[np.maximum(src, 0)], -1) if len(old_sel) else \
                np.full(len(src), -1)
            self._vsel = _bytes_of(sel)
            self._vmark = marks.astype(np.int32)
        self._forget_arrays()
        if faces_renumbered:
            sel = np.frombuffer(bytes(self._vsel), dtype=bool)
            F = self._faces()
            self._fsel = _bytes_of(sel[F].all(axis=1) if len(F) else np.zeros(0, bool))
            self._fgen += 1

    def _apply_volume_constraint(self):
        self._m.max_volume = self._volume_constraint if self._use_volume_constraint else None

    def _mask(self, what):
        """The vertex selection as our mask, or None (with a SelectionWarning) when nothing is selected."""
        self._sync()
        mask = np.frombuffer(bytes(self._vsel), dtype=bool).copy()
        if not mask.any():
            warnings.warn(f"{what}: no vertex is selected, so nothing changed (GAMer 2 operations act on "
                          "selected vertices: for v in mesh.vertexIDs: v.data().selected = True)",
                          SelectionWarning, stacklevel=3)
            return None
        return mask

    def _coarsened(self, stats, verbose):
        self._changed(vertex_source=stats["vertex_source"])
        if verbose:
            print(f"Coarsened {stats['vertices_before']} -> {stats['vertices_after']} vertices, "
                  f"min angle {stats['min_angle_after_deg']:.2f} deg")

    # ---- our mesh ---------------------------------------------------------------------------------
    @property
    def mesh(self):
        """Our pygamer.SurfaceMesh under this one, with every change made through handles applied
        (operations that renumber vertices put a new one under it)."""
        return self._sync()

    # ---- counts and handles -----------------------------------------------------------------------
    nVertices = count("n_vertices", "Number of vertices.")
    nEdges = count("n_edges", "Number of edges.")
    nFaces = count("n_faces", "Number of faces.")

    @property
    def vertexIDs(self):
        """Handles of every vertex (iterable, with len)."""
        return IDs(VertexID, self, self._m.n_vertices, self._vgen)

    @property
    def edgeIDs(self):
        """Handles of every edge (iterable, with len)."""
        return IDs(EdgeID, self, len(self._edges()), self._fgen)

    @property
    def faceIDs(self):
        """Handles of every face (iterable, with len)."""
        return IDs(FaceID, self, self._m.n_faces, self._fgen)

    def getVertex(self, key):
        """Handle of the vertex [key]; isValid() is False when there is none."""
        (k,) = key
        return VertexID(self, int(k) if 0 <= int(k) < self._m.n_vertices else -1, self._vgen)

    def getEdge(self, key):
        """Handle of the edge [a, b]; isValid() is False when there is none."""
        a, b = sorted(int(x) for x in key)
        E = self._edges()
        row = int(np.searchsorted(E[:, 0].astype(np.int64) * (self._m.n_vertices + 1) + E[:, 1],
                                  a * (self._m.n_vertices + 1) + b))
        found = row < len(E) and E[row, 0] == a and E[row, 1] == b
        return EdgeID(self, row if found else -1, self._fgen)

    def getFace(self, key):
        """Handle of the face with vertex keys [a, b, c] (any order); isValid() is False when there is none."""
        if self._face_rows is None:
            self._face_rows = {tuple(sorted(f)): i for i, f in enumerate(self._faces().tolist())}
        return FaceID(self, self._face_rows.get(tuple(sorted(int(x) for x in key)), -1), self._fgen)

    def getRoot(self):
        """The domain settings (Global): marker, ishole, volumeConstraint, useVolumeConstraint, regionPoint."""
        return Global(self)

    # ---- conditioning (selected vertices only) ----------------------------------------------------
    def smooth(self, max_iter=6, preserve_ridges=False, rings=2, verbose=False):
        """Our smooth_surface on the selected vertices: max_iter iterations of LST-damped angle smoothing and
        quality edge flips; preserve_ridges keeps edges sharper than 60 degrees (it works, unlike GAMer 2's)."""
        mask = self._mask("smooth")
        if mask is None:
            return
        stats = smoothing.smooth_surface(self._m, mask=mask, iterations=int(max_iter),
                                         preserve_ridges=bool(preserve_ridges), rings=int(rings))
        self._changed(faces_renumbered=stats["flips"] > 0)
        if verbose:
            print(f"Smoothed {stats['vertices_moved']} vertices, {stats['flips']} edge flips; angles "
                  f"{stats['min_angle_after']:.2f}-{stats['max_angle_after']:.2f} deg")

    def coarse(self, rate, flatRate, denseWeight, rings=2, verbose=False):
        """Our coarsen on the selected vertices: remove where density**denseWeight * flatness**flatRate < rate."""
        mask = self._mask("coarse")
        if mask is not None:
            self._coarsened(coarsen(self._m, rate=rate, dense_weight=denseWeight, flat_weight=flatRate,
                                            rings=int(rings), mask=mask), verbose)

    def coarse_dense(self, rate=1.6, numiter=1, rings=2, verbose=False):
        """Our coarsen_dense on the selected vertices: numiter passes removing where
        (longest incident edge / mean edge)**10 < rate. rings is accepted for GAMer 2 and unused."""
        mask = self._mask("coarse_dense")
        if mask is not None:
            self._coarsened(coarsen_dense(self._m, rate=rate, weight=10.0, iterations=int(numiter),
                                                  mask=mask), verbose)

    def coarse_flat(self, rate=0.016, numiter=1, rings=2, verbose=False):
        """Our coarsen_flat on the selected vertices: numiter passes removing where (lambda2/lambda1)**0.5 < rate
        over rings rings of the local structure tensor."""
        mask = self._mask("coarse_flat")
        if mask is not None:
            self._coarsened(coarsen_flat(self._m, rate=rate, weight=0.5, rings=int(rings),
                                                 iterations=int(numiter), mask=mask), verbose)

    def normalSmooth(self, k=1.0):
        """Our normal_smooth with anisotropy k on every vertex (GAMer 2's normalSmooth ignored the selection too)."""
        smoothing.normal_smooth(self._sync(), anisotropy=float(k))
        self._changed()

    def fillHoles(self):
        """Our fill_holes: closes every boundary loop; new faces are unmarked (-1), new vertices unselected."""
        n = self._sync().n_vertices
        fill_holes(self._m)
        src = np.arange(self._m.n_vertices)
        src[n:] = -1
        self._changed(vertex_source=src)

    def splitSurfaces(self):
        """The connected components as new SurfaceMeshes, largest (most faces) first, each turned outward,
        with the vertex selection and markers, face markers and selection, and the domain settings but
        the region point."""
        m = self._sync()
        count, label = m.components()
        F, mk = self._faces(), self._markers()
        fsel = np.frombuffer(bytes(self._fsel), dtype=bool)
        vsel = np.frombuffer(bytes(self._vsel), dtype=bool)
        sizes = np.bincount(label, minlength=count)
        pieces = []
        for c in np.argsort(-sizes, kind="stable"):
            faces = np.flatnonzero(label == c)
            used, local = np.unique(F[faces], return_inverse=True)
            part = _core.SurfaceMesh._from_arrays(np.ascontiguousarray(self._positions()[used]),
                                                  local.reshape(-1, 3).astype(np.int64),
                                                  np.ascontiguousarray(mk[faces]))[0]
            # The domain settings but the region point, which lies inside one piece at most.
            part.domain_marker, part.is_hole, part.max_volume = m.domain_marker, m.is_hole, m.max_volume
            _core.orient_outward(part)
            piece = SurfaceMesh._of(part)
            piece._volume_constraint, piece._use_volume_constraint = self._volume_constraint, self._use_volume_constraint
            piece._vsel, piece._vmark = _bytes_of(vsel[used]), self._vmark[used].copy()
            piece._fsel = _bytes_of(fsel[faces])
            pieces.append(piece)
        return pieces

    # ---- orientation ------------------------------------------------------------------------------
    def compute_orientation(self):
        """Makes the winding of each component consistent; returns (components, orientable, manifold)."""
        r = self._sync().orient()
        self._changed()
        return r["components"], r["orientable"], r["pseudo_manifold"]

    def correctNormals(self):
        """Turns every face over when the signed volume is negative (GAMer 2's rule)."""
        if self.getVolume() < 0:
            self.flipNormals()

    def flipNormals(self):
        """Turns every face over (the same faces, wound the other way)."""
        V = self._sync().vertices
        # Our mirroring scale turns every face over to keep the winding outward; putting the positions
        # back leaves just the faces turned, in place.
        smoothing.scale(self._m, (-1.0, 1.0, 1.0))
        self._m.set_vertices(V)
        self._changed()

    # ---- geometry ---------------------------------------------------------------------------------
    def _corners(self):
        V = self._positions()
        F = self._faces()
        return V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]

    def getVolume(self):
        """Signed volume (positive for a closed surface wound outward)."""
        a, b, c = self._corners()
        return float(np.einsum("ij,ij->", a, np.cross(b, c)) / 6.0)

    def get_surface_area(self):
        """Total area of the faces."""
        a, b, c = self._corners()
        return float(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())

    def getCenterRadius(self):
        """(centre (3,) array: mean of the vertex positions, radius: largest distance of a vertex from it)."""
        centre, radius = _core.center_radius(self._sync())
        return np.asarray(centre, dtype=np.float64), float(radius)

    def translate(self, *offset):
        """Moves every vertex by a vector (or by dx, dy, dz)."""
        smoothing.translate(self._sync(), offset[0] if len(offset) == 1 else offset)
        self._changed()

    def scale(self, *factor):
        """Scales about the origin by a number or a vector (or sx, sy, sz); a mirroring scale keeps the
        winding outward."""
        smoothing.scale(self._sync(), factor[0] if len(factor) == 1 else factor)
        self._changed()

    def _curvature(self, method, nIter):
        c = curvature(self._sync(), method, smoothing_passes=int(nIter))
        # GAMer 2's sign: negative mean curvature on a convex surface, so k1 >= k2 swap roles.
        return -c["mean"], c["gaussian"], -c["k2"], -c["k1"]

    def curvatureViaMDSB(self, nIter=0):
        """(kh, kg, k1, k2) per vertex by Meyer-Desbrun-Schroeder-Barr, in GAMer 2's sign (kh = -1 on the unit
        sphere); nIter 1-ring averaging passes."""
        return self._curvature("mdsb", nIter)

    def curvatureViaJets(self, nIter=0):
        """(kh, kg, k1, k2) per vertex by osculating jets (a least-squares fit over 2 rings), GAMer 2's sign."""
        return self._curvature("jet", nIter)

    def getBettiNumbers(self):
        """(valid, b0, b1, b2); valid is False for a mesh with non-manifold edges."""
        t = topology_summary(self._sync())
        b0, b1, b2 = (int(x) for x in t["betti"])
        return len(t["nonmanifold_edges"]) == 0, b0, b1, b2

    def to_ndarray(self):
        """(vertices (n,3) float64, edges (k,2) int32, faces (m,3) int32 wound outward), rows = keys."""
        return self._positions().copy(), self._edges().copy(), self._faces().copy()

    def __repr__(self):
        return f"<pygamer.gamer2.SurfaceMesh: {self.nVertices} vertices, {self.nEdges} edges, {self.nFaces} faces>"
