"""pygamer._core.read_surface_arrays / write_surface_arrays and pygamer.read / SurfaceMesh.write."""
import pathlib

import numpy as np
import pytest

import pygamer
from pygamer import _core


def bits(a):
    """The exact bit patterns of a float64 array (so -0.0 != 0.0 and every last bit counts)."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.fixture
def marked_tetra():
    V = np.array([[0.1, 1 / 3, -0.0], [1e308, -5e-324, 2.2250738585072014e-308],
                  [np.pi, np.e, -np.sqrt(2)], [123456789.123456789, 1 + 2**-52, -1e-300]])
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int32)
    markers = np.array([1, 2, -7, 2], dtype=np.int32)
    return V, F, markers


def test_read_returns_arrays_and_report(data_dir):
    V, F, markers, report = _core.read_surface_arrays(str(data_dir / "test_meshes/gamer_small/icosa.off"))
    assert V.dtype == np.float64 and V.shape == (12, 3)
    assert F.dtype == np.int32 and F.shape == (20, 3)
    assert markers.dtype == np.int32 and markers.shape == (20,) and not markers.any()
    assert report["format"] == "off" and report["encoding"] == "ascii"
    assert report["input_faces"] == 20 and report["markers_in_file"] is False
    # an icosahedron: every vertex on 5 faces, all at the same distance from the centre
    assert np.bincount(F.ravel()).tolist() == [5] * 12
    r = np.linalg.norm(V, axis=1)
    assert np.allclose(r, r[0], rtol=1e-5)


def test_read_reports_triangulation_welding_and_drops(data_dir):
    _, F, _, rep = _core.read_surface_arrays(data_dir / "test_meshes/classic/suzanne.obj")  # PathLike works
    assert rep["input_faces"] == 500 and rep["polygons_triangulated"] == 468
    assert F.shape[0] == 500 + 468  # a quad gives two triangles
    V, F, _, rep = _core.read_surface_arrays(str(data_dir / "test_meshes/defects/trimesh_soup.stl"))
    assert rep["encoding"] == "binary_little_endian"  # 5084 bytes = 84 + 50 * 100
    assert V.shape[0] == 300 and F.shape[0] == 100 and rep["welded_vertices"] == 0
    V, F, _, rep = _core.read_surface_arrays(str(data_dir / "test_meshes/classic/trimesh_unit_sphere.stl"))
    assert V.shape[0] == 642 and rep["welded_vertices"] == 3 * 1280 - 642
    _, F, _, rep = _core.read_surface_arrays(str(data_dir / "test_meshes/defects/trimesh_notenoughindices.obj"))
    assert F.shape[0] == 1 and rep["degenerate_faces_dropped"] == 1 and rep["first_degenerate_line"] == 9


def test_obj_groups_as_markers(tmp_path):
    p = tmp_path / "groups.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\ng lid\nf 1 3 2\ng side\nf 1 2 4\nusemtl lid\nf 1 4 3\nf 2 3 4\n")
    _, F, markers, rep = _core.read_surface_arrays(str(p))
    assert markers.tolist() == [1, 2, 1, 1]
    assert rep["group_names"] == ["lid", "side"] and rep["group_markers"] == [1, 2]
    _, _, markers, rep = _core.read_surface_arrays(str(p), groups_as_markers=False)
    assert markers.tolist() == [0, 0, 0, 0] and rep["markers_in_file"] is False


@pytest.mark.parametrize("ext,binary,keeps_markers", [
    ("off", False, False), ("obj", False, True), ("ply", True, True), ("ply", False, True)])
def test_round_trip_is_bit_exact(tmp_path, marked_tetra, ext, binary, keeps_markers):
    V, F, markers = marked_tetra
    p = tmp_path / f"t.{ext}"
    _core.write_surface_arrays(str(p), V, F, markers, binary)
    V2, F2, m2, rep = _core.read_surface_arrays(str(p))
    assert np.array_equal(bits(V2), bits(V))
    assert np.array_equal(F2, F)
    assert rep["markers_in_file"] is keeps_markers
    assert m2.tolist() == (markers.tolist() if keeps_markers else [0, 0, 0, 0])


@pytest.mark.parametrize("binary", [False, True])
def test_stl_round_trip(tmp_path, marked_tetra, binary):
    V, F, _ = marked_tetra
    V = V.copy()
    if binary:  # binary STL holds float32: use values float32 can hold
        V[1] = [1.0, 2.0, 3.0]
        V = V.astype(np.float32).astype(np.float64)
    p = tmp_path / "t.stl"
    _core.write_surface_arrays(str(p), V, F, None, binary)
    V2, F2, _, rep = _core.read_surface_arrays(str(p))
    assert rep["encoding"] == ("binary_little_endian" if binary else "ascii")
    # same corners for every face (vertices are renumbered in order of first use)
    assert np.array_equal(bits(V2[F2]), bits(V[F]))


def test_file_error_type_and_message(data_dir, tmp_path):
    path = str(data_dir / "test_meshes/gamer_small/projective.off")
    with pytest.raises(pygamer.FileError) as e:
        _core.read_surface_arrays(path)
    assert isinstance(e.value, OSError) and isinstance(e.value, pygamer.MeshError)
    assert f"{path}:28: expected face 17 of 20" in str(e.value)
    with pytest.raises(pygamer.FileError, match="cannot open for reading"):
        _core.read_surface_arrays(str(tmp_path / "missing.ply"))
    with pytest.raises(pygamer.FileError, match=r"unknown surface mesh format '\.vtu'"):
        _core.read_surface_arrays(str(tmp_path / "x.vtu"))
    junk = tmp_path / "junk.ply"
    junk.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(pygamer.FileError, match=r"junk\.ply:1: expected 'ply'"):
        _core.read_surface_arrays(str(junk))
    with pytest.raises(pygamer.FileError, match="cannot open for writing"):
        _core.write_surface_arrays(str(tmp_path / "no_dir" / "x.off"), np.zeros((3, 3)), np.array([[0, 1, 2]]))


def test_write_rejects_bad_arrays(tmp_path, marked_tetra):
    V, F, markers = marked_tetra
    p = str(tmp_path / "bad.ply")
    with pytest.raises(ValueError, match=r"V must have shape \(n, 3\), got shape \(4, 2\)"):
        _core.write_surface_arrays(p, V[:, :2], F)
    with pytest.raises(ValueError, match="F must be an integer array, got dtype float64"):
        _core.write_surface_arrays(p, V, F.astype(float))
    with pytest.raises(ValueError, match="F row 1 refers to vertex 4, but there are 4 vertices"):
        _core.write_surface_arrays(p, V, np.array([[0, 1, 2], [1, 2, 4]]))
    with pytest.raises(ValueError, match=r"markers must have shape \(4,\)"):
        _core.write_surface_arrays(p, V, F, markers[:3])
    bad = V.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="V row 2 is not finite"):
        _core.write_surface_arrays(p, bad, F)
    with pytest.raises(ValueError, match="V must hold real numbers"):
        _core.write_surface_arrays(p, np.array([["a", "b", "c"]]), np.zeros((0, 3), dtype=int))
    assert not pathlib.Path(p).exists()  # nothing was written


def test_pygamer_read_and_write(data_dir, tmp_path, marked_tetra):
    mesh = pygamer.read(data_dir / "test_meshes/gamer_small/tetra.off")
    assert mesh.vertices.shape == (4, 3) and mesh.faces.shape == (4, 3)
    V, F, markers = marked_tetra
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    mesh = pygamer.SurfaceMesh.from_arrays(V, F, markers)
    for ext in ("ply", "obj"):
        mesh.write(tmp_path / f"m.{ext}")
        back = pygamer.read(tmp_path / f"m.{ext}")
        assert back.markers.tolist() == markers.tolist()
        assert np.array_equal(back.faces, F) and np.array_equal(back.vertices, V)


def test_mesh_and_vtk_round_trip(tmp_path, marked_tetra):
    V, F, markers = marked_tetra
    for name, binary, keeps_markers in [("m.vtk", True, True), ("a.vtk", False, True), ("m.mesh", False, False)]:
        _core.write_surface_arrays(str(tmp_path / name), V, F, markers, binary)
        V2, F2, M2, report = _core.read_surface_arrays(str(tmp_path / name))
        assert np.array_equal(bits(V2), bits(V)) and np.array_equal(F2, F)
        assert report["format"] == name.split(".")[1]
        assert report["markers_in_file"] == keeps_markers
        assert M2.tolist() == (markers.tolist() if keeps_markers else [0] * 4)


def test_mesh_missing_vertex_ids_reported(data_dir):
    mesh, report = pygamer.read(data_dir / "cell_meshes/neuropil_mesh_tools/meshalyzer_bad_mesh_too.mesh",
                                return_report=True)
    assert report["missing_vertex_ids"] == 139          # README: faces reference 139 missing vertex ids
    assert report["missing_vertex_faces_dropped"] == 267  # awk count of Face lines naming such ids
    assert report["first_missing_vertex_line"] == 762
    assert report["unrecognized_lines_skipped"] == 1 and report["first_unrecognized_line"] == 550
    assert mesh.vertices.shape == (760, 3)
