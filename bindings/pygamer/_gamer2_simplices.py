"""GAMer 2's simplex handles (VertexID, EdgeID, FaceID and the data they return) as views over a
pygamer.gamer2.SurfaceMesh's arrays.

GAMer 2 scripts loop over every vertex (`for v in mesh.vertexIDs: v.data().selected = True`), so every
call here is O(1): a handle is (mesh, row, generation) and its data reads or writes one entry of an
array the mesh keeps (selection bytearrays, the marker and position arrays). The mesh has a generation
for its vertices (changed by coarsening and hole filling, which renumber them) and one for its faces
and edges (changed by those and by edge flips); a handle from an older generation raises instead of
silently naming another simplex.
"""
from itertools import repeat
from operator import attrgetter, methodcaller


def _stale(kind):
    return RuntimeError(f"this {kind} handle is out of date: the mesh was renumbered since (coarsening, fillHoles "
                        "or smoothing's edge flips); get handles again from the mesh")


def flag(array_of, doc):
    """A bool property stored as one byte (0/1) of the bytearray array_of(mesh), at the data's row."""
    def get(self):
        return bool(array_of(self._s)[self._i])

    def put(self, value):
        array_of(self._s)[self._i] = 1 if value else 0
    return property(get, put, doc=doc)


class _ID:
    """A handle: the mesh, the row of the simplex in the mesh's arrays, and the mesh's generation."""
    __slots__ = ("_s", "_i", "_g")
    _kind = "simplex"

    def __init__(self, s, i, g):
        self._s, self._i, self._g = s, i, g

    def _current(self):
        return self._s._fgen  # faces and edges are renumbered together (VertexID overrides this)

    def isValid(self):
        """True while the handle names a simplex of the mesh (not renumbered since, not missing)."""
        return self._i >= 0 and self._g == self._current()

    def _row(self):
        if self._g != self._current() or self._i < 0:
            raise self._bad()
        return self._i

    def _bad(self):
        return _stale(self._kind) if self._i >= 0 else KeyError(f"no such {self._kind} in the mesh")

    def data(self):
        """The simplex's data (a view: assigning its fields changes the mesh)."""
        return self._data(self._s, self._row())

    def __eq__(self, other):
        return type(other) is type(self) and (other._s, other._i, other._g) == (self._s, self._i, self._g)

    def __hash__(self):
        return hash((id(self._s), self._i, self._g))

    def __repr__(self):
        return f"<{type(self).__name__} {self.indices() if self.isValid() else 'invalid'}>"


class Vertex:
    """A vertex's data: position (a (3,) view, writable), marker (int, -1 = unmarked), selected (bool)."""
    __slots__ = ("_s", "_i")

    def __init__(self, s, i):
        self._s, self._i = s, i

    selected = flag(attrgetter("_vsel"), "Selected: GAMer 2's conditioning moves or removes selected vertices only.")

    @property
    def marker(self):
        return int(self._s._vmark[self._i])

    @marker.setter
    def marker(self, value):
        self._s._vmark[self._i] = value

    @property
    def position(self):
        # A view of the row: writes through it (position[2] = 1.0) reach the mesh at its next operation.
        return self._s._positions_for_write()[self._i]

    @position.setter
    def position(self, value):
        self._s._positions_for_write()[self._i] = value

    def __getitem__(self, k):
        return float(self._s._positions()[self._i][k])

    def __setitem__(self, k, value):
        self._s._positions_for_write()[self._i, k] = value

    def __repr__(self):
        return f"<Vertex position={self._s._positions()[self._i].tolist()} marker={self.marker} " \
               f"selected={self.selected}>"


class Face:
    """A face's data: marker (int, -1 = unmarked), selected (bool), orientation (+1 when the face winds
    through its sorted vertex keys in order, -1 otherwise; read-only, flipNormals turns faces over)."""
    __slots__ = ("_s", "_i")

    def __init__(self, s, i):
        self._s, self._i = s, i

    @property
    def marker(self):
        m = self._s._marker_cells()[self._i]
        return -1 if m == 0 else m

    @marker.setter
    def marker(self, value):
        # GAMer 2's -1 (and 0) mean unmarked, which is our 0.
        self._s._markers_for_write()[self._i] = 0 if value == -1 else value

    selected = flag(attrgetter("_fsel"), "Selected (kept for scripts; operations follow the vertex selection).")

    @property
    def orientation(self):
        a, b, c = self._s._face_lists()[self._i]
        # An even permutation of the sorted keys is a rotation of them.
        return 1 if (a < b < c) or (b < c < a) or (c < a < b) else -1

    def __repr__(self):
        return f"<Face marker={self.marker} selected={self.selected} orientation={self.orientation}>"


class Edge:
    """An edge's data: selected (bool). GAMer 2 flipped only selected edges; here flips follow the
    vertex selection, so this flag is kept for scripts but used by no operation."""
    __slots__ = ("_s", "_i")

    def __init__(self, s, i):
        self._s, self._i = s, i

    selected = flag(methodcaller("_edge_selection"), "Selected (kept for scripts; used by no operation).")


class VertexID(_ID):
    """Handle of a vertex: data() -> Vertex, indices() -> [key] (keys are rows 0..nVertices-1)."""
    __slots__ = ()
    _kind = "vertex"

    def _current(self):
        return self._s._vgen

    def data(self):
        # The check of _row, inlined: scripts call this once per vertex.
        if self._g != self._s._vgen or self._i < 0:
            raise self._bad()
        return Vertex(self._s, self._i)

    def indices(self):
        return [self._i]

    def cover(self):
        """Keys of the vertices joined to this one by an edge, ascending."""
        return self._s._neighbours(self._row())


class FaceID(_ID):
    """Handle of a face: data() -> Face, indices() -> its three vertex keys, ascending."""
    __slots__ = ()
    _kind = "face"
    _data = Face

    def indices(self):
        return sorted(self._s._face_lists()[self._row()])


class EdgeID(_ID):
    """Handle of an edge: data() -> Edge, indices() -> its two vertex keys, ascending."""
    __slots__ = ()
    _kind = "edge"
    _data = Edge

    def indices(self):
        return self._s._edges()[self._row()].tolist()


class IDs:
    """The handles of one kind of simplex of a mesh (mesh.vertexIDs, edgeIDs, faceIDs): iterable, with len()."""
    __slots__ = ("_cls", "_s", "_n", "_g")

    def __init__(self, cls, s, n, g):
        self._cls, self._s, self._n, self._g = cls, s, n, g

    def __len__(self):
        return self._n

    def __iter__(self):
        return map(self._cls, repeat(self._s, self._n), range(self._n), repeat(self._g, self._n))
