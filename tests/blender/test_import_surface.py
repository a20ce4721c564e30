"""File > Import > Surface mesh as GAMer (import_scene.gamer_surface) in headless Blender.

Expected counts come from the files themselves (OFF header, STL size, the lines of OBJ and Stiles
.mesh files), markers from files written by hand or with known markers, not from the reader."""
import os

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, markers
from helpers import check_closed_oriented, np_markers, scene_snapshot


def _import(path, **options):
    assert bpy.ops.import_scene.gamer_surface(filepath=str(path), **options) == {'FINISHED'}
    obj = bpy.context.active_object
    assert obj.select_get() and obj.matrix_world == obj.matrix_world.Identity(4)
    return obj


def _counts(obj):
    return len(obj.data.vertices), len(obj.data.polygons)


def _boundaries(obj):
    return [(b.name, b.marker) for b in obj.gamer.boundaries]


def test_off_from_the_examples_imports_with_the_header_counts():
    path = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "examples", "data",
                        "single-TT.off")
    with open(path) as f:
        assert f.readline().strip() == "OFF"
        n_v, n_f, _ = (int(t) for t in f.readline().split())
    obj = _import(path)
    assert obj.name == "single-TT" and _counts(obj) == (n_v, n_f) == (4980, 9956)
    check_closed_oriented(obj)
    assert "gamer_marker" not in obj.data.attributes and _boundaries(obj) == []
    # Coordinates are the file's: the first vertex line is vertex 0.
    with open(path) as f:
        first = [float(t) for t in f.readlines()[2].split()]
    assert tuple(obj.data.vertices[0].co) == pytest.approx(first, rel=1e-6)


def test_binary_stl_welds_to_a_closed_sphere(data_dir):
    path = os.path.join(data_dir, "test_meshes", "classic", "trimesh_unit_sphere.stl")
    n_f = (os.path.getsize(path) - 84) // 50            # binary STL: 84-byte header, 50 per face
    obj = _import(path)
    assert len(obj.data.polygons) == n_f == 1280
    # Closed genus-0 triangle mesh: V = F / 2 + 2 (Euler), only true if the corners were welded.
    assert len(obj.data.vertices) == n_f // 2 + 2
    arrays, vol = check_closed_oriented(obj)
    assert np.linalg.norm(arrays.vertices, axis=1) == pytest.approx(1.0, abs=1e-4)
    assert vol == pytest.approx(4 / 3 * np.pi, rel=0.02)


def test_ply_and_stiles_mesh_counts(data_dir):
    ply = os.path.join(data_dir, "test_meshes", "classic", "trimesh_fixed_top.ply")
    with open(ply, "rb") as f:
        header = f.read(400).split(b"end_header")[0].decode()
    n_v = int(header.split("element vertex ")[1].split()[0])
    n_f = int(header.split("element face ")[1].split()[0])
    assert _counts(_import(ply)) == (n_v, n_f)
    stiles = os.path.join(data_dir, "reference", "meshheal", "meshheal_a001_healed.mesh")
    with open(stiles) as f:
        words = [line.split(None, 1)[0] for line in f if line.strip()]
    obj = _import(stiles)
    assert _counts(obj) == (words.count("Vertex"), words.count("Face"))


def test_obj_groups_become_named_boundaries(tmp_path):
    # A tetrahedron in two groups by hand: the bottom face unmarked (no group yet), two faces
    # in "membrane", one in "cap".
    path = tmp_path / "tet.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                    "f 1 3 2\ng membrane\nf 1 2 4\nf 1 4 3\nusemtl cap\nf 2 3 4\n")
    obj = _import(path)
    assert _counts(obj) == (4, 4)
    check_closed_oriented(obj)
    assert np_markers(obj).tolist() == [0, 1, 1, 2]
    assert _boundaries(obj) == [("membrane", 1), ("cap", 2)]
    # They are ordinary boundaries: their colours are on the faces, the panel can select them.
    colors = obj.data.color_attributes[markers.COLOR_ATTRIBUTE]
    assert tuple(colors.data[obj.data.polygons[3].loop_start].color) == pytest.approx(
        obj.gamer.boundaries[1].color, abs=0.01)
    # Without groups as markers the same file is unmarked.
    plain = _import(path, groups_as_markers=False)
    assert not np_markers(plain).any() and _boundaries(plain) == []


@pytest.mark.parametrize("ext", [".ply", ".vtk", ".obj"])
def test_markers_survive_a_file_written_by_pygamer(data_dir, tmp_path, ext):
    # The icosahedron of the test data, marked by hand: faces 0-4 marker 7, 5-9 marker -3.
    pygamer = _pygamer.load()
    src = pygamer.read(os.path.join(data_dir, "test_meshes", "gamer_small", "icosa.off"))
    markers = np.zeros(src.n_faces, dtype=np.int32)
    markers[0:5], markers[5:10] = 7, -3
    path = tmp_path / f"marked{ext}"
    pygamer.SurfaceMesh.from_arrays(src.vertices, src.faces, markers).write(str(path))
    obj = _import(path)
    assert _counts(obj) == (12, 20)
    assert np_markers(obj).tolist() == markers.tolist()
    assert sorted(_boundaries(obj), key=lambda b: b[1]) == [
        (("marker_-3" if ext == ".obj" else "Marker -3"), -3),
        (("marker_7" if ext == ".obj" else "Marker 7"), 7)]


def test_malformed_file_names_file_and_line_and_adds_nothing(tmp_path):
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 x\n3 0 1 2\n")
    before = scene_snapshot()
    with pytest.raises(RuntimeError, match=r"Import surface: .*bad\.off:5: "):
        bpy.ops.import_scene.gamer_surface(filepath=str(bad))
    assert scene_snapshot() == before
    empty = tmp_path / "empty.off"
    empty.write_text("OFF\n0 0 0\n")
    with pytest.raises(RuntimeError, match=r"empty\.off: no triangles in the file"):
        bpy.ops.import_scene.gamer_surface(filepath=str(empty))
    with pytest.raises(RuntimeError, match=r"Import surface: .*missing\.stl"):
        bpy.ops.import_scene.gamer_surface(filepath=str(tmp_path / "missing.stl"))
    assert scene_snapshot() == before


def test_menu_entry_and_file_filter():
    from blendgamer import import_ops
    assert bpy.ops.import_scene.gamer_surface.get_rna_type().name == "Import Surface Mesh as GAMer"
    glob = import_ops.GAMER_OT_import_surface.__annotations__["filter_glob"].keywords["default"]
    assert set(glob.split(";")) == {"*.off", "*.obj", "*.ply", "*.stl", "*.mesh", "*.vtk"}


@pytest.mark.parametrize("op,what", [("gamer_surface", "surface"), ("gamer_molecule", "molecule"),
                                     ("gamer_volume", "volume")])
def test_every_importer_reports_a_missing_pygamer_and_adds_nothing(monkeypatch, tmp_path, op, what):
    def unavailable():
        raise _pygamer.PygamerUnavailable("pygamer is not available (test)")
    monkeypatch.setattr(_pygamer, "load", unavailable)
    before = scene_snapshot()
    with pytest.raises(RuntimeError, match=rf"Import {what}: pygamer is not available \(test\)"):
        getattr(bpy.ops.import_scene, op)(filepath=str(tmp_path / "any.file"))
    assert scene_snapshot() == before


def test_keep_cavities_defaults_equal_pygamer_and_the_option_reads_the_same_in_both_dialogs():
    pygamer = _pygamer.load()
    rna = {op: getattr(bpy.ops.import_scene, op).get_rna_type().properties["keep_cavities"]
           for op in ("gamer_molecule", "gamer_volume")}
    for op, defaults in (("gamer_molecule", pygamer._core.MolecularSurfaceOptions()),
                         ("gamer_volume", pygamer._core.VolumeSurfaceOptions())):
        assert defaults.keep_cavities == rna[op].default, op
    assert rna["gamer_molecule"].default != rna["gamer_volume"].default
    assert rna["gamer_molecule"].name == rna["gamer_volume"].name == "Keep Cavities"
    assert rna["gamer_molecule"].description == rna["gamer_volume"].description
