"""SMART's inputs (issue 18 §2): a sphere (a cell's membrane) tetrahedralized inside a box, its mean
curvature carried onto the tet vertices, and the files read the way SMART's ParentMesh reads them
(legacy dolfin, in a child process: dolfin and dolfinx are never imported into one process), and the
XDMF form read back by dolfinx and meshio."""
import numpy as np
import pytest

import pygamer
from smart_loading import face_areas, read_like_smart, rows_of, tet_volumes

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


def test_smart_parent_mesh_reads_mesh_markers_and_curvature(cell, kh, tmp_path):
    pytest.importorskip("dolfin")
    tets, box, sphere = cell
    stem = str(tmp_path / "cell")
    xml, curv = pygamer.write_tet(tets, stem, formats=("dolfin_xml",), point_data={"curvature": kh})
    assert curv == stem + "_curvature.xml"
    xdmf_curv = pygamer.write_xdmf_point_data(stem + ".xdmf", tets, {"curvature": kh})[-1]
    pygamer.curvatureMDSBtoDolfin(stem + "_", sphere, tets)      # GAMer 2's: writes <filename>kh.xml
    got = read_like_smart(xml, MEMBRANE, [curv, xdmf_curv, stem + "_kh.xml"])

    volumes = tet_volumes(tets.vertices, tets.cells, tets.cell_markers)
    assert set(volumes) == {CYTOSOL, ORGANELLE}
    assert got["volumes"] == pytest.approx(volumes, rel=1e-10)
    assert volumes[ORGANELLE] == pytest.approx(4 / 3 * np.pi * R ** 3, rel=0.02)   # a sanity bound only
    areas = face_areas(tets.vertices, tets.faces, tets.face_markers)
    assert set(areas) == {BOX_FACES, MEMBRANE}
    assert got["areas"] == pytest.approx(areas, rel=1e-10)

    # dolfin's vertex numbering: find each of its points among ours, and compare the whole function.
    rows = rows_of(np.array(got["points"]), tets.vertices)
    curvature = np.array(got[curv])
    np.testing.assert_array_equal(curvature, kh[rows])
    np.testing.assert_array_equal(np.array(got[xdmf_curv]), kh[rows])     # SMART's .xdmf path, the same
    membrane = np.array(got["membrane"])
    assert len(membrane) == sphere.n_vertices
    assert np.allclose(np.linalg.norm(np.array(got["points"])[membrane], axis=1), R)
    assert abs(curvature[membrane] * R - 1).max() < 0.02          # +1/R: pygamer's sign
    gamer2_kh = np.array(got[stem + "_kh.xml"])
    assert abs(gamer2_kh[membrane] * R + 1).max() < 0.02          # -1/R: GAMer 2's sign
    off = np.setdiff1d(np.arange(len(rows)), membrane)
    assert (gamer2_kh[off] == 0).all()                             # only the sphere was given


def p1_from_point_data(mesh, values):
    """The dolfinx P1 function whose value at each vertex is values[the vertex's row in the file]:
    dolfinx renumbers vertices on reading and keeps each one's file row in input_global_indices."""
    from dolfinx import fem
    V = fem.FunctionSpace(mesh, ("CG", 1))
    u = fem.Function(V)
    n_cells = mesh.topology.index_map(3).size_local
    geometry_nodes = mesh.geometry.dofmap.array.reshape(-1, 4)[:n_cells]
    dofs = V.dofmap.list.array.reshape(-1, 4)[:n_cells]       # P1 on linear tets: the same local order
    file_row = np.asarray(mesh.geometry.input_global_indices)
    u.x.array[dofs.ravel()] = values[file_row[geometry_nodes.ravel()]]
    return u, file_row


def test_xdmf_curvature_read_by_dolfinx_and_meshio(cell, kh, tmp_path):
    pytest.importorskip("dolfinx")
    meshio = pytest.importorskip("meshio")
    import ufl
    from dolfinx import fem, io
    from mpi4py import MPI
    tets, _, _ = cell
    stem = str(tmp_path / "cell")
    files = pygamer.write_tet(tets, stem, formats=("xdmf", "gmsh"), point_data={"curvature": kh})
    assert files == [stem + ".xdmf", stem + ".h5", stem + "_curvature.xdmf", stem + ".msh"]  # no gmsh values

    m = meshio.read(stem + "_curvature.xdmf")                 # every vertex, in our order, with its value
    np.testing.assert_array_equal(m.points, tets.vertices)
    np.testing.assert_array_equal(m.point_data["curvature"], kh)

    with io.XDMFFile(MPI.COMM_WORLD, stem + ".xdmf", "r") as f:
        mesh = f.read_mesh(name="mesh")
        mesh.topology.create_connectivity(2, 3)
        facets = f.read_meshtags(mesh, name="facet_tags")
    values = m.point_data["curvature"]
    u, file_row = p1_from_point_data(mesh, values)
    assert (file_row != np.arange(file_row.size)).any()      # dolfinx did renumber: the mapping matters
    dS = ufl.Measure("dS", domain=mesh, subdomain_data=facets)     # the membrane is an interface
    area = fem.assemble_scalar(fem.form(fem.Constant(mesh, 1.0) * dS(MEMBRANE)))
    mean = fem.assemble_scalar(fem.form(u("+") * dS(MEMBRANE))) / area
    assert area == pytest.approx(face_areas(tets.vertices, tets.faces, tets.face_markers)[MEMBRANE], rel=1e-10)
    assert mean * R == pytest.approx(1, rel=0.02)
    # The same values placed without the file rows land on the wrong vertices, far from 1/R.
    wrong = fem.Function(u.function_space)
    wrong.x.array[:] = values[:wrong.x.array.size]
    assert abs(fem.assemble_scalar(fem.form(wrong("+") * dS(MEMBRANE))) / area * R - 1) > 0.1


def test_point_data_is_checked_before_any_file_is_written(cell, tmp_path):
    tets, _, _ = cell
    with pytest.raises(ValueError, match=r"write_tet: point data name 'vertex_markers'"):
        pygamer.write_tet(tets, str(tmp_path / "a"), formats=("dolfin_xml", "xdmf"),
                          point_data={"vertex_markers": np.zeros(tets.n_vertices)})
    with pytest.raises(ValueError, match=r"write_tet\['curvature'\]: values must have shape"):
        pygamer.write_tet(tets, str(tmp_path / "a"), point_data={"curvature": np.zeros(2)})
    with pytest.raises(ValueError, match="plain identifier"):
        pygamer.write_xdmf_point_data(tmp_path / "a.xdmf", tets, {"a/b": np.zeros(tets.n_vertices)})
    assert list(tmp_path.iterdir()) == []
