"""pygamer.repair_self_intersections: the tangled bouton repaired (closed, manifold, oriented, no
pair left, volume kept, one marker kept), a clean surface left bit for bit, option checks, and every
error path with the mesh unchanged."""
import os
import pathlib

import numpy as np
import pytest

import pygamer

DATA = pathlib.Path(os.environ.get("GAMER_DATA_DIR", "/work/shared/data"))
BOUTON = DATA / "cell_meshes/bouton_1_scholl.obj"
SPINE = DATA / "cell_meshes/spines/mushroom_spine.stl"


def volume(mesh):
    """Signed volume by the divergence theorem, computed here from the arrays."""
    P = mesh.vertices[mesh.faces]
    return float(np.einsum("ij,ij->i", P[:, 0], np.cross(P[:, 1], P[:, 2])).sum() / 6)


def arrays(mesh):
    return mesh.vertices.copy(), mesh.faces.copy(), mesh.markers.copy()


def same(mesh, saved):
    return all(np.array_equal(a, b) for a, b in zip(arrays(mesh), saved))


@pytest.fixture(scope="module")
def repaired():
    mesh = pygamer.read(BOUTON)
    mesh.set_markers(np.full(mesh.n_faces, 7))
    before = mesh.copy()
    stats = pygamer.repair_self_intersections(mesh)
    return before, mesh, stats


def test_bouton_has_no_intersection_left_and_stays_a_closed_oriented_manifold(repaired):
    before, mesh, s = repaired
    assert s["pairs_before"] == len(pygamer.self_intersections(before)) > 0
    assert s["pairs_after"] == 0 and len(pygamer.self_intersections(mesh)) == 0
    assert s["faces_left"].dtype == np.int32 and s["faces_left"].size == 0
    t = pygamer.topology_summary(mesh)
    assert t["solid"], t
    assert t["n_components"] == 1
    assert volume(mesh) > 0
    assert volume(mesh) == pytest.approx(volume(before), rel=0.01)
    assert s["volume_before"] == pytest.approx(volume(before), rel=1e-9)
    assert s["volume_after"] == pytest.approx(volume(mesh), rel=1e-9)
    mesh.validate()


def test_bouton_statistics_add_up(repaired):
    before, mesh, s = repaired
    assert s["faces_before"] == before.n_faces and s["faces_after"] == mesh.n_faces
    assert s["faces_before"] - s["faces_removed"] + s["faces_added"] == s["faces_after"]
    assert s["holes_filled"] >= 1 and 1 <= s["iterations"] <= pygamer.RepairIntersectionsOptions().max_iterations
    assert s["euler_before"] == s["euler_after"] == 2


def test_one_marker_everywhere_is_kept_on_the_new_faces(repaired):
    _, mesh, s = repaired
    assert s["faces_added"] > 0
    assert np.all(mesh.markers == 7)


def test_clean_surface_is_returned_bit_for_bit():
    mesh = pygamer.read(SPINE)
    saved = arrays(mesh)
    s = pygamer.repair_self_intersections(mesh)
    assert same(mesh, saved)
    assert s["pairs_before"] == s["pairs_after"] == 0 and s["iterations"] == 0
    assert s["faces_removed"] == s["faces_added"] == 0


def test_one_iteration_reports_what_is_left_as_face_rows():
    mesh = pygamer.read(DATA / "cell_meshes/d001_dendrite.obj")
    s = pygamer.repair_self_intersections(mesh, max_iterations=1, rings=0)
    assert s["iterations"] == 1
    pairs = pygamer.self_intersections(mesh)
    assert s["pairs_after"] == len(pairs) > 0
    assert np.array_equal(s["faces_left"], np.unique(pairs))


def test_options_defaults_and_checks():
    o = pygamer.RepairIntersectionsOptions()
    assert (o.rings, o.pleat_angle, o.max_iterations, o.max_growth, o.max_speck_faces) == (1, 120.0, 8, 4, 50)
    assert "pleat_angle=120.0" in pygamer.repair_self_intersections.__doc__
    mesh = pygamer.read(SPINE)
    valid = "max_growth, max_hole_edges, max_iterations, max_speck_faces, pleat_angle, rings"
    with pytest.raises(ValueError, match=rf"^repair_self_intersections: unknown option 'ring' \(valid: "
                                         rf"{valid}\)$"):
        pygamer.repair_self_intersections(mesh, ring=2)
    with pytest.raises(ValueError, match="^repair_self_intersections: option 'rings' must be an integer, got 'two'$"):
        pygamer.repair_self_intersections(mesh, rings="two")
    with pytest.raises(ValueError, match=r"^repair_self_intersections: rings must be in 0\.\.10, got 12$"):
        pygamer.repair_self_intersections(mesh, rings=12)
    with pytest.raises(TypeError, match="needs a pygamer.SurfaceMesh"):
        pygamer.repair_self_intersections(np.zeros((3, 3)))
    with pytest.raises(TypeError, match="progress must be callable"):
        pygamer.repair_self_intersections(mesh, progress=3)


def test_hole_that_cannot_be_filled_leaves_the_mesh_unchanged():
    mesh = pygamer.read(BOUTON)
    saved = arrays(mesh)
    with pytest.raises(pygamer.MeshError, match=r"^repair_self_intersections: the result would not be closed: a hole "
                                                r"of \d+ edges near \(.*\) could not be filled \(too_large\); the mesh "
                                                r"is unchanged$"):
        pygamer.repair_self_intersections(mesh, max_hole_edges=3, max_growth=0)
    assert same(mesh, saved)


def test_input_with_a_hole_is_refused():
    mesh = pygamer.read(BOUTON)
    open_mesh = pygamer.SurfaceMesh.from_arrays(mesh.vertices, mesh.faces[1:])
    saved = arrays(open_mesh)
    with pytest.raises(pygamer.MeshError, match=r"^repair_self_intersections: the input is not closed: 3 boundary "
                                                r"edges \(e\.g\. edge .*\); fill its holes first$"):
        pygamer.repair_self_intersections(open_mesh)
    assert same(open_mesh, saved)


def test_progress_cancel_and_errors_leave_the_mesh_unchanged():
    mesh = pygamer.read(BOUTON)
    saved = arrays(mesh)
    calls = []
    with pytest.raises(pygamer.Cancelled):
        pygamer.repair_self_intersections(mesh, progress=lambda f, m: calls.append((f, m)) or False)
    assert calls == [(0.0, "iteration 1: 14 intersecting pairs")]
    assert same(mesh, saved)

    def broken(fraction, message):
        raise RuntimeError("callback failed")
    with pytest.raises(RuntimeError, match="callback failed"):
        pygamer.repair_self_intersections(mesh, progress=broken)
    assert same(mesh, saved)
    seen = []
    pygamer.repair_self_intersections(mesh, progress=lambda f, m: seen.append(f))
    assert seen[0] == 0.0 and seen[-1] == 1.0 and seen == sorted(seen)


def test_tetrahedralize_refuses_the_tangled_bouton_and_accepts_it_repaired_and_conditioned():
    mesh = pygamer.read(BOUTON)
    with pytest.raises(pygamer.MeshError, match="domain 0 is self-intersecting"):
        pygamer.tetrahedralize(mesh.copy())
    pygamer.repair_self_intersections(mesh)
    pygamer.smooth_surface(mesh, iterations=10)
    pygamer.coarsen_dense(mesh, iterations=3)
    pygamer.smooth_surface(mesh, iterations=10)
    pygamer.normal_smooth(mesh)
    tets, stats = pygamer.tetrahedralize(mesh)
    assert tets.n_cells > 0 and stats["num_regions"] == 1
    assert stats["input_faces"] == mesh.n_faces          # the surface went in as it is
