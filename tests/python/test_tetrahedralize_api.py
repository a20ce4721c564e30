"""pygamer.tetrahedralize (SurfaceMesh domains -> TetMesh, stats) and pygamer.write_tet.

Expected volumes come from the input surfaces (divergence theorem, tet_meshes.surface_volume), not
from the code under test; expected face markers are the input face markers."""
import os

import numpy as np
import pytest

import pygamer
from pygamer import _core
from tet_meshes import box, coord_key, icosphere, surface_volume, tet_volumes


def surface(d, marker=1, is_hole=False, max_volume=None, region_point=None):
    s = pygamer.SurfaceMesh.from_arrays(d["V"], d["F"], d["markers"])
    s.domain_marker, s.is_hole, s.max_volume, s.region_point = marker, is_hole, max_volume, region_point
    return s


@pytest.fixture(scope="module")
def inputs():
    b = box((-2, -2, -2), (2, 2, 2), 10)
    b["markers"][3] = 0
    s = icosphere((0.1, 0, 0), 1.0, 1, 20)
    s["markers"][:5] = 21
    return b, s


def face_markers(mesh):
    V = mesh.vertices
    return {coord_key(V, f): int(m) for f, m in zip(mesh.faces, mesh.face_markers)}


def input_face_markers(*surfaces):
    return {coord_key(d["V"], f): int(m) for d in surfaces for f, m in zip(d["F"], d["markers"]) if m}


def test_two_regions_volumes_and_markers(inputs):
    b, s = inputs
    mesh, stats = pygamer.tetrahedralize([surface(b, 1), surface(s, 2)])
    assert isinstance(mesh, pygamer.TetMesh)
    mesh.validate()
    vol = tet_volumes(mesh.vertices, mesh.cells)
    assert (vol > 0).all()
    box_vol, sphere_vol = surface_volume(b["V"], b["F"]), surface_volume(s["V"], s["F"])
    assert box_vol == pytest.approx(64.0, rel=1e-12)
    assert vol.sum() == pytest.approx(box_vol, rel=1e-9)
    cm = mesh.cell_markers
    assert set(np.unique(cm)) == {1, 2}
    assert vol[cm == 2].sum() == pytest.approx(sphere_vol, rel=1e-9)
    assert vol[cm == 1].sum() == pytest.approx(box_vol - sphere_vol, rel=1e-9)
    # With Y the input faces come back: the marked ones with their markers, the unmarked one not kept.
    assert face_markers(mesh) == input_face_markers(b, s)
    assert stats["unmarked_faces"] == 1
    assert stats["num_cells"] == mesh.n_cells and stats["num_vertices"] == mesh.n_vertices
    assert stats["num_regions"] == 2 and stats["num_holes"] == 0


def test_vertex_markers_of_the_tet_mesh(inputs):
    # TetMesh.vertex_markers: the box corners 10, the sphere's vertices 21 on its 21-faces (the larger
    # marker wins over 20), 20 elsewhere on the sphere, interior vertices 0.
    b, s = inputs
    mesh, _ = pygamer.tetrahedralize([surface(b, 1), surface(s, 2)])
    vm = mesh.vertex_markers
    assert vm.dtype == np.int32 and vm.shape == (mesh.n_vertices,)
    got = {tuple(p): int(m) for p, m in zip(mesh.vertices.tolist(), vm) if m}
    on_21 = set(s["F"][:5].ravel().tolist())
    want = {tuple(p): 10 for p in b["V"].tolist()}
    want.update({tuple(p): 21 if i in on_21 else 20 for i, p in enumerate(s["V"].tolist())})
    assert got == want


def test_tet_mesh_from_arrays_vertex_markers():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    T = np.array([[0, 1, 2, 3]])
    m = pygamer.TetMesh.from_arrays(V, T, vertex_markers=[4, 0, -2, 7])
    assert m.vertex_markers.tolist() == [4, 0, -2, 7]
    assert pygamer.TetMesh.from_arrays(V, T).vertex_markers.tolist() == [0, 0, 0, 0]
    with pytest.raises(ValueError, match=r"vertex_markers must have shape \(4,\) \(one per vertex\), got shape \(3,\)"):
        pygamer.TetMesh.from_arrays(V, T, vertex_markers=[1, 2, 3])
    with pytest.raises(ValueError, match="vertex_markers must be an integer array"):
        pygamer.TetMesh.from_arrays(V, T, vertex_markers=[1.5, 2, 3, 4])
    with pytest.raises(ValueError, match=r"vertex_markers row 2 \(vertex 2\) is 4294967296, which does not fit"):
        pygamer.TetMesh.from_arrays(V, T, vertex_markers=np.array([1, 2, 2 ** 32, 4]))


def test_hole_gets_no_tets_and_options_reach_tetgen(inputs):
    b, s = inputs
    mesh, stats = pygamer.tetrahedralize([surface(b, 3), surface(s, is_hole=True)],
                                         max_radius_edge_ratio=1.5, min_dihedral_angle=12,
                                         optimization_level=3)
    vol = tet_volumes(mesh.vertices, mesh.cells)
    expected = surface_volume(b["V"], b["F"]) - surface_volume(s["V"], s["F"])
    assert vol.sum() == pytest.approx(expected, rel=1e-9)
    assert set(np.unique(mesh.cell_markers)) == {3}
    assert "q1.5/12" in stats["switches"] and "O3" in stats["switches"]
    assert stats["num_holes"] == 1
    # No tet centroid inside the sphere.
    c = mesh.vertices[mesh.cells].mean(axis=1)
    assert (np.linalg.norm(c - [0.1, 0, 0], axis=1) > 0.75).all()


def test_single_surface_and_region_point_and_max_volume(inputs):
    _, s = inputs
    # Without Y: with the input surface kept, TetGen cannot refine tets that touch a coarse surface.
    mesh, stats = pygamer.tetrahedralize(surface(s, 5, max_volume=0.01, region_point=(0.1, 0, 0)),
                                         keep_input_surface=False)
    assert "Y" not in stats["switches"]
    vol = tet_volumes(mesh.vertices, mesh.cells)
    assert vol.max() <= 0.01 * (1 + 1e-9)
    assert vol.sum() == pytest.approx(surface_volume(s["V"], s["F"]), rel=1e-9)
    assert stats["region_points"][0] == pytest.approx((0.1, 0, 0))


def test_same_result_as_core_call(inputs):
    b, s = inputs
    mesh, _ = pygamer.tetrahedralize([surface(b, 1), surface(s, 2)])
    raw = _core.tetrahedralize([dict(b, marker=1), dict(s, marker=2)])
    assert np.array_equal(mesh.vertices, raw["vertices"])
    assert np.array_equal(mesh.cells, raw["cells"]) and np.array_equal(mesh.cell_markers,
                                                                        raw["cell_markers"])
    assert np.array_equal(mesh.vertex_markers, raw["vertex_markers"])


def test_errors_name_faces_and_arguments(inputs):
    b, s = inputs
    bad = icosphere((0, 0, 0), 1.0, 1, 1)
    bad["V"][0] = -1.5 * bad["V"][0]           # push a vertex out through the opposite side
    with pytest.raises(pygamer.MeshError, match=r"domain 0 is self-intersecting: faces \d+ and \d+"):
        pygamer.tetrahedralize(surface(bad))
    with pytest.raises(TypeError, match="SurfaceMesh"):
        pygamer.tetrahedralize([b])
    with pytest.raises(ValueError, match="no surfaces"):
        pygamer.tetrahedralize([])
    with pytest.raises(ValueError, match=r"tetrahedralize: unknown option 'radius' \(valid: .*min_dihedral_angle"):
        pygamer.tetrahedralize(surface(s), radius=2)
    with pytest.raises(pygamer.Cancelled):
        pygamer.tetrahedralize(surface(s), progress=lambda f, m: False)


@pytest.mark.parametrize("options, message", [
    ({"min_dihedral_angle": 80}, r"tetrahedralize: min_dihedral_angle must be in \[0, 70.5\] degrees, got 80"),
    ({"optimization_level": 11}, r"tetrahedralize: optimization_level must be in \[0, 10\], got 11"),
    ({"time_limit": -1.0}, r"tetrahedralize: time_limit must be a number >= 0, got -1"),
    ({"max_volume": 0.0}, r"tetrahedralize: max_volume must be > 0, got 0"),
    ({"min_dihedral_angle": "ten"}, r"tetrahedralize: option 'min_dihedral_angle' must be a number, got 'ten'"),
    ({"max_volume": "big"}, r"tetrahedralize: option 'max_volume' must be a number, or None, got 'big'"),
])
def test_options_are_checked_first_and_a_bad_value_is_named(options, message):
    # An open surface: the options' error comes first, before the surface is welded and checked.
    d = icosphere((0, 0, 0), 1.0, 1, 1)
    open_surface = pygamer.SurfaceMesh.from_arrays(d["V"], d["F"][1:], d["markers"][1:])
    with pytest.raises(ValueError, match=message):
        pygamer.tetrahedralize(open_surface, **options)
    with pytest.raises(pygamer.MeshError, match="is not closed"):
        pygamer.tetrahedralize(open_surface)


def test_bounds_table_is_what_the_checks_use():
    lo, hi = pygamer.TET_OPTION_BOUNDS["min_dihedral_angle"]
    assert (lo, hi) == (0.0, 70.5)
    assert pygamer.TET_OPTION_BOUNDS["max_radius_edge_ratio"] == (0.0, None)
    o = pygamer.TetOptions()
    o.min_dihedral_angle = hi                    # the bound itself is allowed (TetGen could not reach it)
    _core.check_tet_options(o)
    o.min_dihedral_angle = np.nextafter(hi, 80.0)
    with pytest.raises(ValueError, match="min_dihedral_angle"):
        _core.check_tet_options(o)


def test_write_tet_every_format_read_back(inputs, tmp_path):
    meshio = pytest.importorskip("meshio")
    b, s = inputs
    mesh, _ = pygamer.tetrahedralize([surface(b, 1), surface(s, 2)])
    stem = str(tmp_path / "sub" / "cell")
    os.makedirs(tmp_path / "sub")
    files = pygamer.write_tet(mesh, stem, formats=pygamer.TET_FORMATS,
                              cell_names={1: "cytosol", 2: "organelle"})
    for ext in (".xml", ".xdmf", ".h5", ".vtu", "_faces.vtu", ".msh", ".node", ".ele", ".face",
                ".mphtxt"):
        assert stem + ext in files and os.path.getsize(stem + ext) > 0
    m = meshio.read(stem + ".vtu")
    assert len(m.points) == mesh.n_vertices
    assert len(m.cells_dict["tetra"]) == mesh.n_cells
    assert np.array_equal(np.sort(m.cell_data_dict["cell_markers"]["tetra"]), np.sort(mesh.cell_markers))
    f = meshio.read(stem + "_faces.vtu")
    got = {coord_key(f.points, t): int(k)
           for t, k in zip(f.cells_dict["triangle"], f.cell_data_dict["face_markers"]["triangle"])}
    assert got == face_markers(mesh)
    # Vertex markers went to the formats that store them (VTU point data, the .node marker column).
    assert np.array_equal(m.point_data["vertex_markers"], mesh.vertex_markers)
    assert np.array_equal(meshio.read(stem + ".node", file_format="tetgen").point_data["tetgen:ref"],
                          mesh.vertex_markers)
    assert 'dim="0"' in open(stem + ".xml").read() and "vertex_tags" in open(stem + ".xdmf").read()
    g = meshio.read(stem + ".msh")
    assert len(g.cells_dict["tetra"]) == mesh.n_cells
    assert len(g.cells_dict["triangle"]) == len(mesh.faces)
    assert pygamer.write_tet(mesh, stem, formats="gmsh") == [stem + ".msh"]


def test_write_tet_errors(inputs, tmp_path):
    _, s = inputs
    mesh, _ = pygamer.tetrahedralize(surface(s))
    with pytest.raises(ValueError, match="unknown format.*'stl'.*known: dolfin_xml"):
        pygamer.write_tet(mesh, str(tmp_path / "m"), formats=("vtu", "stl"))
    with pytest.raises(TypeError, match="TetMesh"):
        pygamer.write_tet(surface(s), str(tmp_path / "m"))
    with pytest.raises(pygamer.FileError, match="no_such_dir"):
        pygamer.write_tet(mesh, str(tmp_path / "no_such_dir" / "m"), formats=("vtu",))
