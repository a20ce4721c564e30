"""What pygamer writes, other programs read (issue 20, section 4): Debian's `tetgen` command reads
the OFF surface and the TetGen export (.node/.ele/.face), meshio (python3-meshio) reads PLY, OBJ
and STL. Blender's own importers are tried in tests/blender/test_foreign_importers.py.

Each test compares what the other program read with the mesh written: counts, coordinates, faces
in their order, and the markers where the format carries them. We write no TetGen .poly file (a
surface goes to TetGen as OFF, or through pygamer.tetrahedralize), so there is no .poly to read."""
import shutil
import subprocess

import meshio
import numpy as np
import pytest

import pygamer
from pygamer import _core

TETGEN = shutil.which("tetgen")


@pytest.fixture
def marked_icosahedron(data_dir):
    """The icosahedron of the test data moved off the axes (coordinates that are not short
    decimals), faces 0-4 marker 7, 5-9 marker -3, the rest 0: runs of markers, as OBJ groups."""
    src = pygamer.read(data_dir / "test_meshes" / "gamer_small" / "icosa.off")
    V = src.vertices * 1.3 + [0.1, -2.5, 3.7]
    markers = np.zeros(src.n_faces, dtype=np.int32)
    markers[0:5], markers[5:10] = 7, -3
    return pygamer.SurfaceMesh.from_arrays(V, src.faces, markers)


def _tetgen(args, cwd):
    assert TETGEN, "the tetgen command is missing: install the Debian package tetgen (.ci/packages.txt)"
    run = subprocess.run([TETGEN, *args], cwd=cwd, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, f"tetgen {' '.join(args)} failed ({run.returncode}): {run.stderr}"


def _table(path):
    """The rows of a TetGen output file (.node/.ele/.face) after its count line, as floats."""
    rows = [line.split("#")[0].split() for line in path.read_text().splitlines()]
    rows = [r for r in rows if r]
    count = int(rows[0][0])
    assert len(rows) == count + 1
    return np.array(rows[1:], dtype=float).reshape(count, -1)


def test_tetgen_tetrahedralizes_the_off_we_write(marked_icosahedron, tmp_path):
    mesh = marked_icosahedron
    mesh.write(str(tmp_path / "ico.off"))
    _tetgen(["-pzQ", "ico.off"], tmp_path)            # -p: a surface (PLC); -z: count from 0
    node = _table(tmp_path / "ico.1.node")
    # TetGen keeps the input points first, in order, and prints them with 17 digits.
    assert node[:mesh.n_vertices, 1:4] == pytest.approx(mesh.vertices, rel=1e-15, abs=1e-15)
    faces = _table(tmp_path / "ico.1.face")[:, 1:4].astype(int)
    assert sorted(map(tuple, np.sort(faces, axis=1))) == sorted(map(tuple, np.sort(mesh.faces, axis=1)))
    ele = _table(tmp_path / "ico.1.ele")[:, 1:5].astype(int)
    P = node[:, 1:4]
    a, b, c, d = (P[ele[:, k]] for k in range(4))
    volume = np.abs(np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a))).sum() / 6
    enclosed = np.einsum("ij,ij->i", mesh.vertices[mesh.faces[:, 0]],
                         np.cross(mesh.vertices[mesh.faces[:, 1]], mesh.vertices[mesh.faces[:, 2]])).sum() / 6
    assert volume == pytest.approx(enclosed, rel=1e-12)


def test_tetgen_reconstructs_our_tetgen_export(marked_icosahedron, tmp_path):
    tets, _ = pygamer.tetrahedralize([marked_icosahedron])
    pygamer.write_tet(tets, str(tmp_path / "ico"), ["tetgen"])
    _tetgen(["-rzQ", "ico"], tmp_path)                # -r: read .node/.ele/.face back as a mesh
    node = _table(tmp_path / "ico.1.node")
    assert node[:, 1:4] == pytest.approx(tets.vertices, rel=1e-15, abs=1e-15)
    ele = _table(tmp_path / "ico.1.ele")
    assert (ele[:, 1:5].astype(int) == tets.cells).all()
    assert (ele[:, 5].astype(int) == tets.cell_markers).all()     # region attribute = cell marker


def _meshio(path):
    """(points, triangles in file order, cell data) as meshio reads them."""
    m = meshio.read(str(path))
    assert {block.type for block in m.cells} == {"triangle"}
    return m.points, np.concatenate([block.data for block in m.cells]), m.cell_data


def test_meshio_reads_ascii_ply_with_markers(marked_icosahedron, tmp_path):
    mesh = marked_icosahedron
    mesh.write(str(tmp_path / "ico.ply"), binary=False)
    points, triangles, data = _meshio(tmp_path / "ico.ply")
    assert (points == mesh.vertices).all() and (triangles == mesh.faces).all()
    assert (np.concatenate(data["marker"]) == mesh.markers).all()


def test_meshio_reads_binary_ply_without_markers(marked_icosahedron, tmp_path):
    # meshio 5.0 (Debian 12) reads the properties of a binary face element as if each were stored
    # apart, so a binary PLY with a face marker fails there ("buffer size must be a multiple of
    # element size"); Blender reads it. Without markers, binary PLY is read exactly.
    mesh = marked_icosahedron
    _core.write_surface_arrays(str(tmp_path / "ico.ply"), mesh.vertices, mesh.faces, None, True)
    points, triangles, _ = _meshio(tmp_path / "ico.ply")
    assert (points == mesh.vertices).all() and (triangles == mesh.faces).all()


def test_meshio_reads_obj_with_its_marker_groups(marked_icosahedron, tmp_path):
    mesh = marked_icosahedron
    mesh.write(str(tmp_path / "ico.obj"))
    points, triangles, data = _meshio(tmp_path / "ico.obj")
    assert (points == mesh.vertices).all() and (triangles == mesh.faces).all()
    # meshio numbers the groups (g marker_7, g marker_-3, g marker_0) 0, 1, 2 in file order.
    groups = np.concatenate(data["obj:group_ids"])
    assert groups.tolist() == [0] * 5 + [1] * 5 + [2] * 10


@pytest.mark.parametrize("binary", [True, False])
def test_meshio_reads_stl(marked_icosahedron, tmp_path, binary):
    mesh = marked_icosahedron
    mesh.write(str(tmp_path / "ico.stl"), binary=binary)
    points, triangles, _ = _meshio(tmp_path / "ico.stl")
    assert len(points) == mesh.n_vertices and len(triangles) == mesh.n_faces
    # STL stores the corners of each face; binary STL in float32 by definition.
    corners = mesh.vertices[mesh.faces]
    expected = corners.astype(np.float32) if binary else corners
    assert (points[triangles] == expected).all()
