"""GAMer 2's pygamer API (2.0.x) as a thin layer over ours, so GAMer 2 scripts run unchanged.

    import pygamer
    mesh = pygamer.readPDB_molsurf("2jho.pdb")
    for v in mesh.vertexIDs:
        v.data().selected = True
    mesh.smooth(max_iter=5, preserve_ridges=True)
    tetmesh = pygamer.makeTetMesh([mesh, box], "q1.3/10O8/7AC")
    pygamer.writeDolfin("out.xml", tetmesh)

pygamer re-exports the module-level names GAMer 2 scripts call (readers, writers, makeTetMesh,
getVersion, the submodules surfacemesh and tetmesh, and a callable __version__); the classes live here
and in those submodules. docs/gamer2-migration.md puts each call next to ours and says what behaves
differently. Conventions at this boundary: markers use GAMer 2's -1 for unmarked (our 0), and
conditioning acts on the selected vertices only, as in GAMer 2.
"""
import contextlib
import os
import shutil
import sys
import tempfile
import types

import numpy as np

from . import _core, _dolfin_xml, _legacy_vtk, _tetgen_switches, mesh as _mesh, molecules, smoothing
from . import vertex_curvature
from .tetrahedralize import domain_dict  # by name: pygamer.tetrahedralize is the function
from ._gamer2_simplices import Edge, EdgeID, Face, FaceID, Vertex, VertexID  # noqa: F401
from ._gamer2_surface import Global, SelectionWarning, SurfaceMesh  # noqa: F401
from ._gamer2_tet import TetMesh

__all__ = ["readOFF", "readOBJ", "readPDB_molsurf", "readPDB_gauss", "readPQR_molsurf", "readPQR_gauss", "readDolfin",
           "writeOFF", "writeOBJ", "writeVTK", "writeDolfin", "writeComsol", "curvatureMDSBtoDolfin", "makeTetMesh",
           "getVersion",
           "surfacemesh", "tetmesh"]


class Version(str):
    """The version string, also callable as GAMer 2's pygamer.__version__() was."""

    def __call__(self):
        return str(self)


__version__ = Version(_core.__version__)


def getVersion():
    """The version string (GAMer 2's short version; ours has one form)."""
    return str(__version__)


@contextlib.contextmanager
def _named(path, suffix, beside=False):
    """The path itself when it ends in suffix, otherwise a temporary name that does: our readers and
    writers choose the format by extension, GAMer 2's named it in the function. beside: the name is in
    the path's folder (so a written file can be moved onto the path in one step)."""
    path = os.fspath(path)
    if path.lower().endswith(suffix):
        yield path
        return
    folder = tempfile.mkdtemp(prefix="gamer2-", dir=os.path.dirname(os.path.abspath(path)) if beside else None)
    try:
        yield os.path.join(folder, "mesh" + suffix)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _wrap(mesh):
    mesh.domain_marker = 0  # GAMer 2's root marker starts at -1 (unmarked)
    return SurfaceMesh._of(mesh)


def _read(path, suffix):
    path = os.fspath(path)
    with _named(path, suffix) as name:
        if name != path:
            os.symlink(os.path.abspath(path), name)
        return _mesh.read(name)


def readOFF(filename):
    """Read an OFF surface and make its winding consistent (as GAMer 2's readOFF did). Vertices unselected.
    Raises pygamer.FileError (GAMer 2 returned None) for a file that cannot be read."""
    mesh = _read(filename, ".off")
    mesh.orient()
    return _wrap(mesh)


def readOBJ(filename):
    """Read an OBJ surface, winding as in the file; OBJ groups become face markers 1, 2, ...
    Raises pygamer.FileError for a file that cannot be read."""
    return _wrap(_read(filename, ".obj"))


def _molecule(filename, method, **options):
    mesh, _ = molecules.molecular_surface(os.fspath(filename), method, **options)
    return _wrap(mesh)


# The grid spacing (A) at which our SES has about as many vertices as GAMer 2's molsurf (2JHO: 39k
# against 43k), so coarsening loops written for GAMer 2's meshes end at a similar size.
MOLSURF_SPACING = 0.9


def readPDB_molsurf(filename):
    """Solvent-excluded surface of a PDB file's ATOM records (probe 1.4 A, 0.9 A grid), outward, with the
    internal cavities kept as inward surfaces (GAMer 2 kept them: splitSurfaces separates them)."""
    return _molecule(filename, "ses", spacing=MOLSURF_SPACING, keep_cavities=True)


def readPQR_molsurf(filename):
    """As readPDB_molsurf, for a PQR file (its radii)."""
    return _molecule(filename, "ses", spacing=MOLSURF_SPACING, keep_cavities=True)


def readPDB_gauss(filename, blobbyness=-0.2, isovalue=2.5):
    """Gaussian (blobby) surface of a PDB file: the density, summed over atoms (centre c, radius r) of
    exp(blobbyness (d^2 - r^2)) at distance d from c, contoured at isovalue; outward, cavities filled."""
    return _molecule(filename, "gaussian", blobbyness=blobbyness, isovalue=isovalue)


def readPQR_gauss(filename, blobbyness=-0.2, isovalue=2.5):
    """As readPDB_gauss, for a PQR file (its radii)."""
    return _molecule(filename, "gaussian", blobbyness=blobbyness, isovalue=isovalue)


def readDolfin(filename):
    """Read a legacy DOLFIN XML tetrahedral mesh with the markers of its <domains> (GAMer 2's writeDolfin
    output included: its -1 markers are unmarked). Raises pygamer.FileError for a file it cannot read."""
    return TetMesh(_dolfin_xml.read_tets(filename))


def _unwrap(mesh, where, layer=SurfaceMesh, core=_core.SurfaceMesh):
    """Our mesh under a layer mesh, or our mesh itself (the layer's calls take both)."""
    if isinstance(mesh, layer):
        return mesh.mesh
    if isinstance(mesh, core):
        return mesh
    raise TypeError(f"{where} needs a {layer.__name__}, got {type(mesh).__name__}")


def _write_surface(filename, mesh, suffix, where):
    m = _unwrap(mesh, where)
    path = os.fspath(filename)
    with _named(path, suffix, beside=True) as name:
        m.write(name)
        if name != path:
            os.replace(name, path)


def writeOFF(filename, mesh):
    """Write a SurfaceMesh as OFF, wound outward. Raises TypeError for a TetMesh (GAMer 2's tetrahedra in
    OFF are read by nothing: use writeVTK or writeDolfin)."""
    _write_surface(filename, mesh, ".off", "writeOFF")


def writeOBJ(filename, mesh):
    """Write a SurfaceMesh as OBJ, wound outward (GAMer 2 wrote it inward), markers as groups marker_<m>."""
    _write_surface(filename, mesh, ".obj", "writeOBJ")


def _tets(tetmesh, where):
    return _unwrap(tetmesh, where, TetMesh, _core.TetMesh)


def _tet_arrays(t):
    return t.vertices, t.cells, t.cell_markers, t.faces, t.face_markers


def writeDolfin(filename, tetmesh):
    """Write legacy DOLFIN XML: vertices, tetrahedra, and in <domains> the face markers (dim 2) and cell
    markers (dim 3), as mesh_value_collections that MeshFunction("size_t", mesh, 2, mesh.domains()) reads;
    unmarked faces are left out."""
    t = _tets(tetmesh, "writeDolfin")
    _core.write_dolfin_xml(os.fspath(filename), *_tet_arrays(t), t.vertex_markers)


def writeVTK(filename, tetmesh):
    """Write legacy ASCII VTK of the tetrahedra with their cell markers (cell_scalars), as GAMer 2 did."""
    t = _tets(tetmesh, "writeVTK")
    _legacy_vtk.write_tets(filename, t.vertices, t.cells, t.cell_markers)


def curvatureMDSBtoDolfin(filename, mesh, tetmesh):
    """Write <filename>kh.xml, as GAMer 2 did: a DOLFIN MeshFunction (a mesh_value_collection name="kh",
    type double, dim 0) of the MDSB mean curvature of mesh's vertices on the tet vertices at the same
    coordinates, 0 elsewhere; read it with MeshFunction("double", dolfin_mesh, path). mesh: the
    SurfaceMesh (or a list of them) that tetmesh was made from. GAMer 2's sign, as curvatureViaMDSB: kh is
    negative on a convex surface (pygamer.boundary_vertex_curvature's is positive)."""
    t = _tets(tetmesh, "curvatureMDSBtoDolfin")
    meshes = mesh if isinstance(mesh, (list, tuple)) else [mesh]
    kh = vertex_curvature.boundary_vertex_curvature(t, [_unwrap(m, "curvatureMDSBtoDolfin") for m in meshes])
    # GAMer 2's sign; 0.0 - kh rather than -kh, so interior vertices are written 0.0, not -0.0.
    vertex_curvature.write_dolfin_vertex_function(os.fspath(filename) + "kh.xml", t, 0.0 - kh, name="kh")


def writeComsol(filename, meshes):
    """Write COMSOL .mphtxt: a TetMesh (tetrahedra with cell markers, marked faces), or a SurfaceMesh or list of
    them (their triangles together, markers as entity indices)."""
    path = os.fspath(filename)
    if isinstance(meshes, (TetMesh, _core.TetMesh)):
        _core.write_comsol_mphtxt(path, *_tet_arrays(_tets(meshes, "writeComsol")))
        return
    surfaces = [_unwrap(m, "writeComsol") for m in ([meshes] if isinstance(meshes, (SurfaceMesh, _core.SurfaceMesh))
                                                   else meshes)]
    offsets = np.cumsum([0] + [s.n_vertices for s in surfaces])
    V = np.concatenate([s.vertices for s in surfaces])
    F = np.concatenate([s.faces.astype(np.int64) + o for s, o in zip(surfaces, offsets)])
    markers = np.concatenate([s.markers for s in surfaces])
    _core.write_comsol_mphtxt(path, V, np.zeros((0, 4), np.int64), np.zeros(0, np.int32), F, markers)


def makeTetMesh(meshes, tetgen_params):
    """Tetrahedralize nested closed surfaces with TetGen switches ("q1.3/10O8/7AC") parsed into our options.

    Each mesh's root gives its domain: ishole (no tetrahedra inside), marker (of its tetrahedra),
    volumeConstraint when useVolumeConstraint and the switches hold 'a', regionPoint. Face markers become
    boundary markers. Switches: q<ratio>/<angle>, a[<volume>], O<level>[/<types>], Y, T<tol>, V (print
    TetGen's log), and p, z, A, C, Q; any other is refused with a ValueError naming it. Without A the
    tetrahedra get no region markers, as TetGen gives none. Returns a TetMesh. Raises pygamer.MeshError for
    surfaces TetGen cannot mesh (not closed, intersecting, ...), naming the surface and faces."""
    options, letters = _tetgen_switches.parse(tetgen_params)
    if isinstance(meshes, (SurfaceMesh, _core.SurfaceMesh)):
        meshes = [meshes]
    domains = [domain_dict(_unwrap(m, "makeTetMesh")) for m in meshes]
    for d in domains:
        if "a" not in letters:
            d["max_volume"] = None  # TetGen applies region volume bounds only with a
        if "A" not in letters:
            d["marker"] = 0
    if not domains:
        raise ValueError("makeTetMesh: no surfaces given")
    result = _core.tetrahedralize_mesh(domains, **options)
    if not options.get("quiet", True):
        print(result["stats"]["log"])
    return TetMesh(result["mesh"])


def _cube_base():
    V = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])
    # Two triangles per side of [-1, 1]^3, wound outward (vertex i has bits x=4, y=2, z=1).
    F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    return V, F


def _icosahedron():
    phi = (1 + 5 ** 0.5) / 2
    V = np.array([p for a in (-1.0, 1.0) for b in (-phi, phi)
                  for p in ([0, a, b], [a, b, 0], [b, 0, a])], dtype=np.float64)
    # The 20 faces are the vertex triples at mutual distance 2 (the edge length), wound outward.
    d = np.linalg.norm(V[:, None] - V[None], axis=2)
    F = np.array([(i, j, k) for i in range(12) for j in range(i + 1, 12) for k in range(j + 1, 12)
                  if abs(d[i, j] - 2) < 1e-9 and abs(d[j, k] - 2) < 1e-9 and abs(d[i, k] - 2) < 1e-9])
    normal = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    inward = np.einsum("ij,ij->i", normal, V[F[:, 0]]) < 0
    F[inward] = F[inward][:, ::-1]
    return V / np.linalg.norm(V, axis=1, keepdims=True), F


def _order(order):
    if isinstance(order, bool) or int(order) != order or order < 0:
        raise ValueError(f"order must be a non-negative integer, got {order!r}")
    return max(int(order) - 1, 0)


def cube(order):
    """The cube [-1, 1]^3 as 12 triangles refined 1 -> 4 (order - 1) times: cube(5) has 1538 vertices and
    3072 faces, every vertex on a side of the cube."""
    refinements = _order(order)
    m = _core.SurfaceMesh._from_arrays(*_cube_base())[0]
    for _ in range(refinements):
        smoothing.refine(m)
    return _wrap(m)


def sphere(order):
    """The unit icosphere: the icosahedron refined 1 -> 4 once (42 vertices, 80 faces), then (order - 1)
    times more, every new vertex put on the sphere (GAMer 2's stayed on the 80-face polyhedron)."""
    refinements = _order(order)
    m = _core.SurfaceMesh._from_arrays(*_icosahedron())[0]
    for _ in range(refinements + 1):
        smoothing.refine(m)
        V = m.vertices
        m.set_vertices(V / np.linalg.norm(V, axis=1, keepdims=True))
    return _wrap(m)


def _submodule(name, doc, **members):
    module = types.ModuleType(f"{__package__}.{name}", doc)
    module.__dict__.update(members)
    sys.modules[module.__name__] = module  # so `import pygamer.surfacemesh` works too
    return module


#: GAMer 2's pygamer.surfacemesh: cube, sphere and the surface classes.
surfacemesh = _submodule("surfacemesh", "GAMer 2's pygamer.surfacemesh (see pygamer.gamer2).",
                         cube=cube, sphere=sphere, SurfaceMesh=SurfaceMesh, Vertex=Vertex, Edge=Edge, Face=Face,
                         VertexID=VertexID, EdgeID=EdgeID, FaceID=FaceID, Global=Global)
#: GAMer 2's pygamer.tetmesh: the TetMesh class.
tetmesh = _submodule("tetmesh", "GAMer 2's pygamer.tetmesh (see pygamer.gamer2).", TetMesh=TetMesh)
