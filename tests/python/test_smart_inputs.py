"""SMART's inputs (issue 18 §2): a sphere (a cell's membrane) tetrahedralized inside a box, its mean
curvature carried onto the tet vertices, and the files read the way SMART's ParentMesh reads them
(legacy dolfin, in a child process: dolfin and dolfinx are never imported into one process)."""
import json
import subprocess
import sys

import numpy as np
import pytest

import pygamer

R = 2.0                     # sphere radius: its mean curvature is 1/R with outward faces
CYTOSOL, ORGANELLE = 1, 2   # cell markers; the same numbers mark the box's and the sphere's faces
BOX_FACES, MEMBRANE = 1, 2


@pytest.fixture(scope="module")
def cell():
    sphere = pygamer.gamer2.sphere(4).mesh      # 2562 vertices on the unit sphere, wound outward
    pygamer.scale(sphere, R)
    sphere.set_markers(np.full(sphere.n_faces, MEMBRANE, np.int32))
    sphere.domain_marker = ORGANELLE
    box = pygamer.enclosing_box([sphere], 1.0, relative=False, edge_length=0.8, marker=BOX_FACES)
    box.domain_marker = CYTOSOL
    tets, _ = pygamer.tetrahedralize([box, sphere])
    return tets, box, sphere


@pytest.fixture(scope="module")
def kh(cell):
    tets, box, sphere = cell
    return pygamer.boundary_vertex_curvature(tets, [box, sphere])


def rows_of(points, V):
    """Row of V holding each point (coordinates compared exactly); asserts that every point is there."""
    order = {tuple(p): i for i, p in enumerate(V.tolist())}
    rows = np.array([order.get(tuple(p), -1) for p in points.tolist()])
    assert (rows >= 0).all(), "a point is not a vertex"
    return rows


def test_surface_vertices_get_their_curvature_and_interior_zero(cell, kh):
    tets, box, sphere = cell
    on_sphere = rows_of(sphere.vertices, tets.vertices)
    on_box = rows_of(box.vertices, tets.vertices)
    np.testing.assert_array_equal(kh[on_sphere], pygamer.curvature(sphere)["mean"])
    np.testing.assert_array_equal(kh[on_box], pygamer.curvature(box)["mean"])
    interior = np.setdiff1d(np.arange(tets.n_vertices), np.concatenate([on_sphere, on_box]))
    assert interior.size > 0 and (kh[interior] == 0).all()
    # pygamer's sign: positive on a sphere wound outward, the membrane's inside being the organelle.
    assert abs(kh[on_sphere] * R - 1).max() < 0.02


def test_jets_and_other_quantities(cell):
    tets, _, sphere = cell
    on_sphere = rows_of(sphere.vertices, tets.vertices)
    kg = pygamer.boundary_vertex_curvature(tets, sphere, method="jet", quantity="gaussian")
    assert abs(kg[on_sphere] * R * R - 1).max() < 0.02
    with pytest.raises(ValueError, match="quantity"):
        pygamer.boundary_vertex_curvature(tets, sphere, quantity="median")


def test_a_moved_surface_is_an_error_not_zeros(cell):
    tets, _, sphere = cell
    moved = sphere.copy()
    pygamer.translate(moved, (1e-9, 0, 0))
    with pytest.raises(ValueError, match=r"2562 surface vertices are not vertices of the tet mesh.*surface 0"):
        pygamer.boundary_vertex_curvature(tets, moved)


def test_writers_check_their_values(cell, tmp_path):
    tets, _, _ = cell
    with pytest.raises(ValueError, match=r"shape \(\d+,\)"):
        pygamer.write_dolfin_vertex_function(tmp_path / "a.xml", tets, np.zeros(3))
    bad = np.zeros(tets.n_vertices)
    bad[7] = np.nan
    with pytest.raises(ValueError, match="vertex 7"):
        pygamer.write_vtu_point_data(tmp_path / "a.vtu", tets, {"curvature": bad})
    with pytest.raises(ValueError, match="vertex_markers"):
        pygamer.write_vtu_point_data(tmp_path / "a.vtu", tets, {"vertex_markers": np.zeros(tets.n_vertices)})
    with pytest.raises(pygamer.FileError, match="no/such"):
        pygamer.write_dolfin_vertex_function(tmp_path / "no" / "such.xml", tets, np.zeros(tets.n_vertices))


def test_vtu_point_data(cell, kh, tmp_path):
    meshio = pytest.importorskip("meshio")
    tets, _, _ = cell
    paths = pygamer.write_vtu_point_data(tmp_path / "cell.vtu", tets, {"curvature": kh})
    assert len(paths) == 2
    for p in paths:                       # the tets and the marked faces, each with all points
        m = meshio.read(p)
        np.testing.assert_array_equal(m.points, tets.vertices)
        np.testing.assert_array_equal(m.point_data["curvature"], kh)
        np.testing.assert_array_equal(m.point_data["vertex_markers"], tets.vertex_markers)


# SMART's ParentMesh: dolfin.Mesh(xml), MeshFunction("size_t", mesh, d, mesh.domains()) for d = 3, 2;
# curvature as MeshFunction("double", mesh, file). Volumes and areas by assemble, as SMART measures them.
SMART_READER = """
import json, sys
import numpy as np
import dolfin as d
mesh = d.Mesh(sys.argv[1])
cells = d.MeshFunction("size_t", mesh, 3, mesh.domains())
facets = d.MeshFunction("size_t", mesh, 2, mesh.domains())
one = d.Constant(1.0)
dx = d.Measure("dx", domain=mesh, subdomain_data=cells)
ds = d.Measure("ds", domain=mesh, subdomain_data=facets)
dS = d.Measure("dS", domain=mesh, subdomain_data=facets)
out = {"volumes": {int(m): d.assemble(one * dx(int(m))) for m in np.unique(cells.array())},
       "areas": {int(m): d.assemble(one * ds(int(m))) + d.assemble(one * dS(int(m)))
                 for m in np.unique(facets.array()) if 0 < m < 2 ** 63},   # unmarked: 0 or size_t max
       "points": mesh.coordinates().tolist()}
mesh.init(2, 0)
f2v = mesh.topology()(2, 0)
out["membrane"] = sorted({int(v) for f in np.flatnonzero(facets.array() == int(sys.argv[2])) for v in f2v(f)})
for path in sys.argv[3:]:
    out[path] = d.MeshFunction("double", mesh, path).array().tolist()
print(json.dumps(out))
"""


def tet_volumes(V, T, markers):
    a, b, c, e = (V[T[:, i]] for i in range(4))
    vol = abs(np.einsum("ij,ij->i", b - a, np.cross(c - a, e - a))) / 6
    return {int(m): vol[markers == m].sum() for m in np.unique(markers)}


def face_areas(V, F, markers):
    a, b, c = (V[F[:, i]] for i in range(3))
    area = np.linalg.norm(np.cross(b - a, c - a), axis=1) / 2
    return {int(m): area[markers == m].sum() for m in np.unique(markers)}


def test_smart_parent_mesh_reads_mesh_markers_and_curvature(cell, kh, tmp_path):
    pytest.importorskip("dolfin")
    tets, box, sphere = cell
    stem = str(tmp_path / "cell")
    [xml] = pygamer.write_tet(tets, stem, formats=("dolfin_xml",))
    [curv] = pygamer.write_dolfin_vertex_function(stem + "_curvature.xml", tets, kh)
    pygamer.curvatureMDSBtoDolfin(stem + "_", sphere, tets)      # GAMer 2's: writes <filename>kh.xml
    r = subprocess.run([sys.executable, "-c", SMART_READER, xml, str(MEMBRANE), curv, stem + "_kh.xml"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout.strip().splitlines()[-1])

    volumes = tet_volumes(tets.vertices, tets.cells, tets.cell_markers)
    assert set(volumes) == {CYTOSOL, ORGANELLE}
    assert {int(k): v for k, v in got["volumes"].items()} == pytest.approx(volumes, rel=1e-10)
    assert volumes[ORGANELLE] == pytest.approx(4 / 3 * np.pi * R ** 3, rel=0.02)   # a sanity bound only
    areas = face_areas(tets.vertices, tets.faces, tets.face_markers)
    assert set(areas) == {BOX_FACES, MEMBRANE}
    assert {int(k): v for k, v in got["areas"].items()} == pytest.approx(areas, rel=1e-10)

    # dolfin's vertex numbering: find each of its points among ours, and compare the whole function.
    rows = rows_of(np.array(got["points"]), tets.vertices)
    curvature = np.array(got[curv])
    np.testing.assert_array_equal(curvature, kh[rows])
    membrane = np.array(got["membrane"])
    assert len(membrane) == sphere.n_vertices
    assert np.allclose(np.linalg.norm(np.array(got["points"])[membrane], axis=1), R)
    assert abs(curvature[membrane] * R - 1).max() < 0.02          # +1/R: pygamer's sign
    gamer2_kh = np.array(got[stem + "_kh.xml"])
    assert abs(gamer2_kh[membrane] * R + 1).max() < 0.02          # -1/R: GAMer 2's sign
    off = np.setdiff1d(np.arange(len(rows)), membrane)
    assert (gamer2_kh[off] == 0).all()                             # only the sphere was given
