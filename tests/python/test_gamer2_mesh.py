"""GAMer 2's SurfaceMesh API in pygamer's layer: primitives, handles, the selection rule, orientation,
measures, curvature sign, and the readers and writers, each checked by a fact that a wrong layer breaks."""
import pathlib
import warnings

import numpy as np
import pytest

import pygamer
from pygamer.gamer2 import SelectionWarning

OFF = pathlib.Path(__file__).resolve().parents[2] / "docs" / "examples" / "data" / "single-TT.off"


def select_all(mesh):
    for v in mesh.vertexIDs:
        v.data().selected = True


def test_version_is_a_string_and_callable():
    assert isinstance(pygamer.__version__, str)
    assert pygamer.__version__() == pygamer.__version__ == pygamer.getVersion() == pygamer._core.__version__
    assert f"{pygamer.__version__}" == pygamer._core.__version__


@pytest.mark.parametrize("order, n_vertices, n_faces", [(0, 8, 12), (1, 8, 12), (2, 26, 48), (5, 1538, 3072)])
def test_cube_has_gamer2s_counts_and_stays_a_cube(order, n_vertices, n_faces):
    cube = pygamer.surfacemesh.cube(order)
    assert (cube.nVertices, cube.nFaces, cube.nEdges) == (n_vertices, n_faces, n_vertices + n_faces - 2)
    V, E, F = cube.to_ndarray()
    assert np.abs(V).max(axis=1).min() == 1.0
    assert cube.getVolume() == pytest.approx(8.0, rel=1e-12) and cube.get_surface_area() == pytest.approx(24.0)
    assert V.dtype == np.float64 and E.dtype == F.dtype == np.int32 and E.shape == (cube.nEdges, 2)
    assert {f.data().marker for f in cube.faceIDs} == {-1}
    assert cube.getRoot().marker == -1 and not cube.getRoot().ishole


@pytest.mark.parametrize("order", [0, 1, 2, 4])
def test_sphere_is_on_the_unit_sphere(order):
    sphere = pygamer.surfacemesh.sphere(order)
    assert sphere.nFaces == 80 * 4 ** max(order - 1, 0)
    V = sphere.to_ndarray()[0]
    assert np.allclose(np.linalg.norm(V, axis=1), 1.0)
    assert sphere.getBettiNumbers() == (True, 1, 0, 1)
    assert 0 < sphere.getVolume() < 4 / 3 * np.pi


def test_order_must_be_a_non_negative_integer():
    with pytest.raises(ValueError, match="order"):
        pygamer.surfacemesh.cube(-1)
    with pytest.raises(ValueError, match="order"):
        pygamer.surfacemesh.sphere(1.5)


def test_conditioning_without_selection_warns_and_changes_nothing():
    sphere = pygamer.surfacemesh.sphere(3)
    before = sphere.to_ndarray()[0]
    with pytest.warns(SelectionWarning, match="no vertex is selected"):
        sphere.smooth()
    with pytest.warns(SelectionWarning):
        sphere.coarse_dense(rate=5)
    assert np.array_equal(sphere.to_ndarray()[0], before)


def test_conditioning_moves_and_removes_selected_vertices_only():
    sphere = pygamer.surfacemesh.sphere(4)
    sphere.scale(10)
    V0 = sphere.to_ndarray()[0]
    for v in sphere.vertexIDs:
        v.data().selected = v.data().position[2] > 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sphere.coarse_dense(rate=5, numiter=2)
        sphere.smooth(max_iter=3)
    V1 = sphere.to_ndarray()[0]
    kept = {tuple(p) for p in V1.tolist()}
    assert all(tuple(p) in kept for p in V0[V0[:, 2] <= 0].tolist())   # unselected: still there, bit for bit
    assert sphere.nVertices < len(V0)
    unmoved = {tuple(p) for p in V0.tolist()}
    assert all(v.data().selected == (v.data().position[2] > 0) for v in sphere.vertexIDs
               if tuple(v.data().position.tolist()) in unmoved)


def test_handles_read_and_write_the_mesh():
    cube = pygamer.surfacemesh.cube(2)
    v = cube.getVertex([3])
    assert v.isValid() and v.indices() == [3]
    v.data().position = [2.0, 2.0, 2.0]
    v.data().position[0] = 3.0
    v.data().marker = 4
    assert cube.to_ndarray()[0][3].tolist() == [3.0, 2.0, 2.0] and v.data().marker == 4
    assert cube.mesh.vertices[3].tolist() == [3.0, 2.0, 2.0]           # reached our mesh
    f = next(iter(cube.faceIDs))
    f.data().marker = 23
    assert cube.mesh.markers[0] == 23 and f.data().marker == 23
    f.data().marker = -1
    assert cube.mesh.markers[0] == 0                                    # GAMer 2's unmarked is our 0
    a, b, c = f.indices()
    assert a < b < c and cube.getFace([c, a, b]) == f and f.data().orientation in (1, -1)
    e = cube.getEdge([b, a])
    assert e.isValid() and e.indices() == [a, b] and a in cube.getVertex([b]).cover()
    assert not cube.getVertex([10 ** 6]).isValid() and not cube.getFace([0, 1, 10 ** 6]).isValid()
    with pytest.raises(KeyError):
        cube.getVertex([10 ** 6]).data()
    assert len(cube.vertexIDs) == cube.nVertices and len(list(cube.edgeIDs)) == cube.nEdges


def test_handles_out_of_date_after_renumbering_raise():
    sphere = pygamer.surfacemesh.sphere(3)
    select_all(sphere)
    v = sphere.getVertex([0])
    f = sphere.getFace(next(iter(sphere.faceIDs)).indices())
    sphere.coarse_dense(rate=5)
    assert not v.isValid() and not f.isValid()
    with pytest.raises(RuntimeError, match="out of date"):
        v.data()
    with pytest.raises(RuntimeError, match="out of date"):
        f.data()


def test_root_maps_to_our_domain_settings():
    cube = pygamer.surfacemesh.cube(1)
    root = cube.getRoot()
    assert (root.marker, root.ishole, root.volumeConstraint, root.useVolumeConstraint) == (-1, False, -1.0, False)
    assert (root.regionPoint == np.finfo(float).max).all()
    root.marker, root.ishole = 5, True
    root.volumeConstraint = 0.5
    assert cube.mesh.max_volume is None                  # not used until useVolumeConstraint
    root.useVolumeConstraint = True
    root.regionPoint = [0.1, 0.2, 0.3]
    m = cube.mesh
    assert (m.domain_marker, m.is_hole, m.max_volume, tuple(m.region_point)) == (5, True, 0.5, (0.1, 0.2, 0.3))
    root.regionPoint = np.full(3, np.finfo(float).max)
    root.marker = -1
    assert m.region_point is None and m.domain_marker == 0


def test_orientation_flip_and_correct():
    sphere = pygamer.surfacemesh.sphere(2)
    volume = sphere.getVolume()
    sphere.flipNormals()
    assert sphere.getVolume() == pytest.approx(-volume)
    sphere.correctNormals()
    assert sphere.getVolume() == pytest.approx(volume)
    V, _, F = sphere.to_ndarray()
    F[::2] = F[::2, ::-1]                                  # half the faces turned over
    messy = pygamer.gamer2.SurfaceMesh(pygamer.SurfaceMesh.from_arrays(V, F))
    assert messy.compute_orientation() == (1, True, True)
    messy.correctNormals()
    assert messy.getVolume() == pytest.approx(volume)


def test_measures_and_transforms():
    cube = pygamer.surfacemesh.cube(3)
    cube.translate([1.0, 2.0, 3.0])
    centre, radius = cube.getCenterRadius()
    assert np.allclose(centre, [1, 2, 3]) and radius == pytest.approx(3 ** 0.5)
    cube.translate(-centre)
    cube.scale(2)
    assert cube.getVolume() == pytest.approx(64.0) and cube.get_surface_area() == pytest.approx(96.0)
    cube.scale([1.0, 1.0, 0.5])
    assert cube.getVolume() == pytest.approx(32.0)


@pytest.mark.parametrize("method", ["curvatureViaMDSB", "curvatureViaJets"])
def test_curvature_has_gamer2s_sign(method):
    sphere = pygamer.surfacemesh.sphere(5)
    sphere.scale(2.0)
    kh, kg, k1, k2 = getattr(sphere, method)()
    assert len(kh) == sphere.nVertices
    assert np.median(kh) == pytest.approx(-0.5, rel=0.02)           # GAMer 2: negative on a convex surface
    assert np.median(kg) == pytest.approx(0.25, rel=0.04)
    assert (k1 >= k2 - 1e-12).all() and np.allclose(kh, (k1 + k2) / 2, atol=1e-9)


def test_split_surfaces_largest_first_with_selection_and_markers():
    big, small = pygamer.surfacemesh.sphere(3), pygamer.surfacemesh.sphere(2)
    big.scale(3)
    Vb, _, Fb = big.to_ndarray()
    Vs, _, Fs = small.to_ndarray()
    both = pygamer.gamer2.SurfaceMesh(pygamer.SurfaceMesh.from_arrays(
        np.vstack([Vs, Vb]), np.vstack([Fs, Fb + len(Vs)]), np.r_[np.full(len(Fs), 7), np.full(len(Fb), 9)]))
    for v in both.vertexIDs:
        v.data().selected = v.indices()[0] < len(Vs)       # the small sphere's vertices
    pieces = both.splitSurfaces()
    assert [p.nFaces for p in pieces] == [len(Fb), len(Fs)]
    assert {f.data().marker for f in pieces[0].faceIDs} == {9} and {f.data().marker for f in pieces[1].faceIDs} == {7}
    assert not any(v.data().selected for v in pieces[0].vertexIDs) and all(v.data().selected for v in pieces[1].vertexIDs)
    assert pieces[0].getVolume() > 0 and pieces[1].getVolume() > 0


def test_fill_holes_closes_and_keeps_selection_of_old_vertices():
    sphere = pygamer.surfacemesh.sphere(3)
    V, _, F = sphere.to_ndarray()
    holed = pygamer.gamer2.SurfaceMesh(pygamer.SurfaceMesh.from_arrays(V, F[3:]))
    select_all(holed)
    assert holed.getBettiNumbers()[0] and holed.nFaces == len(F) - 3
    holed.fillHoles()
    assert holed.nFaces >= len(F) - 2 and holed.getBettiNumbers() == (True, 1, 0, 1)
    assert all(v.data().selected for v in holed.vertexIDs if v.indices()[0] < len(V))
    assert holed.nVertices - holed.nEdges + holed.nFaces == 2


def test_normal_smooth_acts_without_selection_as_in_gamer2():
    sphere = pygamer.surfacemesh.sphere(3)
    V, _, F = sphere.to_ndarray()
    noisy = V * (1 + 0.05 * np.sin(np.arange(len(V)))[:, None])
    bumpy = pygamer.gamer2.SurfaceMesh(pygamer.SurfaceMesh.from_arrays(noisy, F))
    bumpy.normalSmooth()
    assert not np.array_equal(bumpy.to_ndarray()[0], noisy)


def test_off_and_obj_round_trip_outward_under_any_name(tmp_path):
    mesh = pygamer.readOFF(str(OFF))
    assert (mesh.nVertices, mesh.nFaces) == (4980, 9956) and mesh.getVolume() > 0
    for f in mesh.faceIDs:
        f.data().marker = 3
    pygamer.writeOFF(str(tmp_path / "a.txt"), mesh)
    pygamer.writeOBJ(str(tmp_path / "b.dat"), mesh)
    again = pygamer.readOFF(str(tmp_path / "a.txt"))
    obj = pygamer.readOBJ(str(tmp_path / "b.dat"))
    assert np.allclose(again.to_ndarray()[0], mesh.to_ndarray()[0])
    assert obj.getVolume() == pytest.approx(mesh.getVolume())          # OBJ outward (GAMer 2's was inward)
    assert {f.data().marker for f in obj.faceIDs} == {3}               # OBJ groups keep markers
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.dat"]
    with pytest.raises(pygamer.FileError):
        pygamer.readOFF(str(tmp_path / "missing.off"))
    with pytest.raises(TypeError, match="writeOFF"):
        pygamer.writeOFF(str(tmp_path / "c.off"), pygamer.makeTetMesh([pygamer.surfacemesh.cube(1)], "pY"))


def test_gaussian_and_pqr_readers(data_dir):
    pdb = pathlib.Path(__file__).resolve().parents[2] / "docs" / "examples" / "data" / "2jho.pdb"
    gauss = pygamer.readPDB_gauss(str(pdb))
    assert gauss.getBettiNumbers()[:2] == (True, 1) and gauss.getVolume() > 10000
    pqr = pygamer.readPQR_molsurf(str(data_dir / "proteins" / "2jho.pqr"))
    assert pqr.compute_orientation()[1:] == (True, True) and pqr.getVolume() > 10000
    assert pygamer.readPQR_gauss(str(data_dir / "proteins" / "2jho.pqr"), isovalue=1.0).getVolume() > gauss.getVolume()


def test_tet_mesh_counts_surface_and_writers(tmp_path):
    meshio = pytest.importorskip("meshio")
    cube = pygamer.surfacemesh.cube(3)
    for f in cube.faceIDs:
        f.data().marker = 6
    cube.getRoot().marker = 2
    tets = pygamer.makeTetMesh([cube], "q1.3/10O8/7AYC")
    assert tets.nCells == tets.mesh.n_cells > 0 and tets.nVertices >= cube.nVertices
    assert tets.nVertices - tets.nEdges + tets.nFaces - tets.nCells == 1
    surface = tets.extractSurface()
    assert surface.nFaces == cube.nFaces and surface.getVolume() == pytest.approx(8.0)
    assert {f.data().marker for f in surface.faceIDs} == {6}
    pygamer.writeVTK(str(tmp_path / "t.vtk"), tets)
    vtk = meshio.read(tmp_path / "t.vtk")
    assert len(vtk.cells_dict["tetra"]) == tets.nCells and set(np.unique(vtk.cell_data["cell_scalars"][0]).tolist()) == {2}
    assert np.array_equal(vtk.points, tets.mesh.vertices)
    pygamer.writeComsol(str(tmp_path / "t.mphtxt"), tets)
    pygamer.writeComsol(str(tmp_path / "s.mphtxt"), [cube, surface])
    text = (tmp_path / "s.mphtxt").read_text()
    assert f"{cube.nVertices + surface.nVertices} # number of mesh vertices" in text
    assert f"{2 * cube.nFaces} # number of elements" in text
    assert "tet" in (tmp_path / "t.mphtxt").read_text()


GAMER2_DOLFIN = """<?xml version="1.0" encoding="UTF-8"?>
<dolfin xmlns:dolfin="http://www.fenicsproject.org">
  <mesh celltype="tetrahedron" dim="3">
    <vertices size="5">
      <vertex index="0" x="0" y="0" z="0"/>
      <vertex index="1" x="1" y="0" z="0"/>
      <vertex index="2" x="0" y="1" z="0"/>
      <vertex index="3" x="0" y="0" z="1"/>
      <vertex index="4" x="1" y="1" z="1"/>
    </vertices>
    <cells size="2">
      <tetrahedron index="0" v0="0" v1="2" v2="1" v3="3"/>
      <tetrahedron index="1" v0="1" v1="2" v2="3" v3="4"/>
    </cells>
    <domains>
      <mesh_value_collection name="m" type="uint" dim="2" size="2">
        <value cell_index="0"  local_entity="3"  value="7" />
        <value cell_index="1"  local_entity="0"  value="-1" />
      </mesh_value_collection>
      <mesh_value_collection name="m" type="uint" dim="3" size="2">
        <value cell_index="0"  local_entity="0"  value="5" />
        <value cell_index="1"  local_entity="0"  value="-1" />
      </mesh_value_collection>
    </domains>
  </mesh>
</dolfin>
"""


def test_read_dolfin_reads_our_writer_and_gamer2s_layout(tmp_path):
    cube = pygamer.surfacemesh.cube(3)
    for f in cube.faceIDs:
        f.data().marker = 4
    cube.getRoot().marker = 3
    tets = pygamer.makeTetMesh([cube], "q1.3AY")
    pygamer.writeDolfin(str(tmp_path / "t.xml"), tets)
    back = pygamer.readDolfin(str(tmp_path / "t.xml")).mesh
    ours = tets.mesh
    assert np.array_equal(back.vertices, ours.vertices)
    assert np.array_equal(np.sort(back.cells, axis=1), np.sort(ours.cells, axis=1))
    assert np.array_equal(back.cell_markers, ours.cell_markers) and set(back.cell_markers.tolist()) == {3}
    assert sorted(map(tuple, np.sort(back.faces, axis=1).tolist())) == sorted(map(tuple, np.sort(ours.faces, axis=1).tolist()))
    assert np.array_equal(back.vertex_markers, ours.vertex_markers)
    (tmp_path / "g2.xml").write_text(GAMER2_DOLFIN)
    g2 = pygamer.readDolfin(str(tmp_path / "g2.xml"))
    assert (g2.nVertices, g2.nCells) == (5, 2)
    assert g2.mesh.cell_markers.tolist() == [5, 0]                      # -1: unmarked
    assert [sorted(f) for f in g2.mesh.faces.tolist()] == [[0, 1, 2]]      # opposite corner 3 of cell 0
    assert g2.mesh.face_markers.tolist() == [7]
    (tmp_path / "bad.xml").write_text(GAMER2_DOLFIN[:300])
    with pytest.raises(pygamer.FileError, match="bad.xml: line"):
        pygamer.readDolfin(str(tmp_path / "bad.xml"))
