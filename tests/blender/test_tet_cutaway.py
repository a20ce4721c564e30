"""The cut-away of the Tetrahedralization panel (gamer.tet_cutaway, gamer.tet_cutaway_update and the
live update), on a cube split into 384 tetrahedra with known regions and on a real TetGen result.

Expected values are computed here, independently of blendgamer.tet_cutaway: which tets are behind
the plane from each centroid (or corner) in the Empty's own coordinates (Blender's inverted
matrix_world), volumes from the corners, dihedral angles from the face normals, and the shown
surface's closedness from its directed edges."""
import os
import sys

import bpy
import numpy as np
import pytest
from mathutils import Vector

from blendgamer import _pygamer, mesh_io, tet_cutaway_live, tet_cutaway_ops, tet_cutaway_panel, tet_ops

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "python"))
from helpers import LayoutRecorder  # noqa: E402
from tet_meshes import box, cube_grid_tets, icosphere, tet_volumes  # noqa: E402

pygamer = _pygamer.load()


@pytest.fixture
def cube_result():
    """The unit cube as 4^3 small cubes of 6 tets, region 1 where x < 0.5 and 2 elsewhere, as the
    last Tetrahedralize result; cleared afterwards so no other test sees it."""
    V, T = cube_grid_tets(4)
    markers = np.where(V[T].mean(axis=1)[:, 0] < 0.5, 1, 2).astype(np.int32)
    tet_ops.last_result = {"mesh": pygamer.TetMesh.from_arrays(V, T, markers), "stats": {},
                           "quality": {}, "files": [], "object": None}
    yield V, T, markers
    tet_ops.last_result = None


def settings():
    return bpy.context.scene.gamer_cutaway


def behind(plane, points):
    """Points behind the Empty's XY plane: z <= 0 in its own coordinates."""
    inverse = plane.matrix_world.inverted()
    return np.array([(inverse @ Vector(p)).z <= 1e-9 for p in points])


def expected_kept(plane, V, T, rule="CENTROID"):
    if rule == "CENTROID":
        return np.flatnonzero(behind(plane, V[T].mean(axis=1)))
    corners = behind(plane, V[T].reshape(-1, 3)).reshape(-1, 4)
    return np.flatnonzero(corners.all(axis=1))


def shown(obj):
    """(V, F, per-face attribute arrays) of the cut-away object."""
    a = mesh_io.read_mesh(obj)
    n = len(a.faces)
    attrs = {}
    for name, dtype in (("gamer_cell", np.int32), ("gamer_region", np.int32),
                        ("gamer_min_dihedral", np.float32)):
        buf = np.empty(n, dtype=dtype)
        obj.data.attributes[name].data.foreach_get("value", buf)
        attrs[name] = buf
    colors = np.empty(3 * n * 4, dtype=np.float32)
    obj.data.color_attributes[tet_cutaway_ops.COLOR_ATTRIBUTE].data.foreach_get("color", colors)
    attrs["color"] = colors.reshape(n, 3, 4)
    return a.vertices, a.faces, attrs


def assert_closed_surface_of(V, F, volume):
    """Every directed edge has its reverse as often as itself (closed, consistently wound), and
    the enclosed volume (divergence theorem) is `volume` (complete, wound outward)."""
    edges = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    forward = {}
    for a, b in edges.tolist():
        forward[(a, b)] = forward.get((a, b), 0) + 1
    assert all(forward.get((b, a), 0) == n for (a, b), n in forward.items())
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 == pytest.approx(volume, rel=1e-5)


def min_dihedral(V, tet):
    """Smallest dihedral angle of one tetrahedron (degrees), from its outward face normals."""
    p = V[tet]
    normals = []
    for k in range(4):
        a, b, c = p[[i for i in range(4) if i != k]]
        n = np.cross(b - a, c - a)
        n /= np.linalg.norm(n)
        normals.append(n if np.dot(n, p[k] - a) < 0 else -n)
    return min(180 - np.degrees(np.arccos(np.clip(np.dot(normals[i], normals[j]), -1, 1)))
               for i in range(4) for j in range(i + 1, 4))


def test_the_cut_keeps_exactly_the_tets_behind_the_plane_and_shows_their_closed_surface(cube_result):
    V, T, _ = cube_result
    assert bpy.ops.gamer.tet_cutaway() == {'FINISHED'}
    s = settings()
    plane, obj = s.plane, s.cut_object
    assert plane.type == 'EMPTY' and bpy.context.active_object is plane and plane.select_get()
    assert obj.name in bpy.data.collections[tet_ops.RESULT_COLLECTION].objects
    # The new plane goes through the middle with its arrow to the front: about half is kept.
    kept = expected_kept(plane, V, T)
    assert 0 < len(kept) < len(T) and s.kept_cells == len(kept)
    # The last under an unevenly scaled parent, which shears it: its XY plane still cuts, though
    # its Z axis is no longer the plane's normal.
    parent = bpy.data.objects.new("parent", None)
    bpy.context.scene.collection.objects.link(parent)
    parent.scale = (1.0, 4.0, 0.3)
    for location, rotation, parented, rule in (
            ((0.37, 0.2, 0.6), (0.3, 1.1, 0.2), False, "CENTROID"),
            ((0.5, 0.5, 0.55), (0.0, 0.0, 0.0), False, "ALL_VERTICES"),
            ((0.61, 0.4, 0.3), (2.0, 0.4, -0.7), False, "ALL_VERTICES"),
            ((0.45, 0.12, 1.6), (0.7, 0.0, 0.6), True, "CENTROID")):
        plane.parent = parent if parented else None
        plane.location, plane.rotation_euler = location, rotation
        s.keep_rule = rule
        bpy.context.view_layer.update()
        assert bpy.ops.gamer.tet_cutaway_update() == {'FINISHED'}
        kept = expected_kept(plane, V, T, rule)
        assert s.kept_cells == len(kept) and s.status == \
            f"{len(kept)} of {len(T)} tets behind the plane, {len(obj.data.polygons)} faces"
        Vs, Fs, attrs = shown(obj)
        # Whole cells: every shown face is a face of a kept tet, and every kept tet on the
        # surface of the kept set (a face not shared with another kept one) shows.
        faces_of = {tuple(sorted(T[c][[i for i in range(4) if i != k]])): c
                    for c in kept for k in range(4)}
        counts = {}
        for c in kept:
            for k in range(4):
                key = tuple(sorted(T[c][[i for i in range(4) if i != k]]))
                counts[key] = counts.get(key, 0) + 1
        surface = {key for key, n in counts.items() if n == 1}
        assert set(attrs["gamer_cell"].tolist()) == {faces_of[key] for key in surface}
        assert len(Fs) == len(surface)
        assert_closed_surface_of(Vs, Fs, tet_volumes(V, T[kept]).sum())


def test_regions_colour_and_legend(cube_result):
    V, T, markers = cube_result
    s = settings()
    s.color_by = 'REGION'
    assert bpy.ops.gamer.tet_cutaway() == {'FINISHED'}
    _, _, attrs = shown(s.cut_object)
    assert np.array_equal(attrs["gamer_region"], markers[attrs["gamer_cell"]])
    legend = {row.label: (tuple(row.color), row.count) for row in s.legend}
    assert {k: v[1] for k, v in legend.items()} == {"region 1": int((markers == 1).sum()),
                                                     "region 2": int((markers == 2).sum())}
    assert legend["region 1"][0] != legend["region 2"][0]
    for region in (1, 2):
        faces = attrs["color"][attrs["gamer_region"] == region]
        assert len(faces) and np.allclose(faces, legend[f"region {region}"][0], atol=1e-6)
    assert s.legend_title == f"All {len(T)} tets:"


def test_show_reports_each_step_of_the_first_build_and_only_the_cut_after_it(cube_result):
    steps = []
    record = lambda fraction, text: steps.append((fraction, text))    # noqa: E731
    tet_cutaway_ops.show(bpy.context, record)
    fractions = [f for f, _ in steps]
    assert fractions[0] == 0.0 and fractions[-1] == 1.0 and fractions == sorted(fractions)
    assert "measuring the dihedral angles of each tetrahedron" in [text for _, text in steps]
    steps.clear()
    tet_cutaway_ops.show(bpy.context, record)         # the prepared mesh is kept: no build steps
    assert [text for _, text in steps] == ["cutting", "drawing the quality histogram", "done"]


def test_moving_the_empty_updates_the_cut_through_the_live_handler(cube_result):
    V, T, _ = cube_result
    assert bpy.ops.gamer.tet_cutaway() == {'FINISHED'}
    s = settings()
    before = s.kept_cells
    s.plane.location.x += 0.23
    s.plane.rotation_euler = (0.2, 1.3, 0.0)
    bpy.context.view_layer.update()       # the depsgraph update a drag in the viewport makes
    # The handler only schedules the cut; timers do not run inside a script, so run it here.
    assert bpy.app.timers.is_registered(tet_cutaway_live._cut_now)
    bpy.app.timers.unregister(tet_cutaway_live._cut_now)
    tet_cutaway_live._cut_now()
    kept = expected_kept(s.plane, V, T)
    assert s.kept_cells == len(kept) != before
    _, _, attrs = shown(s.cut_object)
    assert set(attrs["gamer_cell"].tolist()) <= set(kept.tolist())
    # Nothing moved: another depsgraph update schedules nothing.
    bpy.context.view_layer.update()
    assert not bpy.app.timers.is_registered(tet_cutaway_live._cut_now)
    # Follow Plane off: moving schedules nothing either.
    s.live = False
    s.plane.location.x -= 0.4
    bpy.context.view_layer.update()
    assert not bpy.app.timers.is_registered(tet_cutaway_live._cut_now)


def test_unregister_removes_the_handler():
    import blendgamer
    assert tet_cutaway_live.on_depsgraph_update in bpy.app.handlers.depsgraph_update_post
    blendgamer.unregister()
    try:
        assert tet_cutaway_live.on_depsgraph_update not in bpy.app.handlers.depsgraph_update_post
    finally:
        blendgamer.register()


def test_no_result_is_a_clear_error_and_changes_nothing():
    tet_ops.last_result = None
    objects = set(bpy.data.objects.keys())
    with pytest.raises(RuntimeError, match="no tetrahedral mesh in memory: run Tetrahedralize first"):
        bpy.ops.gamer.tet_cutaway()
    with pytest.raises(RuntimeError, match="run Tetrahedralize first"):
        bpy.ops.gamer.tet_cutaway_update()
    assert set(bpy.data.objects.keys()) == objects and settings().status_error


def test_deleted_plane_or_cut_object_gives_a_clear_message(cube_result):
    assert bpy.ops.gamer.tet_cutaway() == {'FINISHED'}
    s = settings()
    # Deleted in the viewport: unlinked, but still held by the pointer.
    for obj in bpy.context.view_layer.objects.selected:
        obj.select_set(obj == s.plane)
    assert bpy.ops.object.delete() == {'FINISHED'}
    with pytest.raises(RuntimeError, match="cut plane 'GAMer Cut Plane' is no longer in the scene"):
        bpy.ops.gamer.tet_cutaway_update()
    bpy.context.view_layer.update()       # the live handler shrugs it off
    assert bpy.ops.gamer.tet_cutaway() == {'FINISHED'}        # a new plane
    assert s.plane.name in bpy.context.scene.objects
    # Removed from the file altogether: the pointer is cleared.
    bpy.data.objects.remove(s.plane)
    bpy.context.view_layer.update()
    assert s.plane is None
    with pytest.raises(RuntimeError, match="no cut plane: press Show Cut-Away"):
        bpy.ops.gamer.tet_cutaway_update()
    assert bpy.ops.gamer.tet_cutaway() == {'FINISHED'}
    # The cut-away object deleted: the live update says so, Update Cut makes it again.
    cut_name = s.cut_object.name
    bpy.data.objects.remove(s.cut_object)
    bpy.context.view_layer.update()
    assert bpy.ops.gamer.tet_cutaway_update() == {'FINISHED'}
    assert s.cut_object.name == cut_name and len(s.cut_object.data.polygons) > 0
    s.cut_object.users_collection[0].objects.unlink(s.cut_object)
    s.plane.location.z += 0.1
    tet_cutaway_ops.refresh(bpy.context.scene)
    assert s.status_error and "the cut-away object was deleted" in s.status
    # The result gone (a new session or file): a clear message, the cut object left as it was.
    assert bpy.ops.gamer.tet_cutaway_update() == {'FINISHED'}
    faces = len(s.cut_object.data.polygons)
    tet_ops.last_result = None
    with pytest.raises(RuntimeError, match="no tetrahedral mesh in memory"):
        bpy.ops.gamer.tet_cutaway_update()
    assert len(s.cut_object.data.polygons) == faces


def test_a_flat_or_mirrored_plane_cuts_and_one_scaled_to_a_line_is_refused(cube_result):
    V, T, _ = cube_result
    assert bpy.ops.gamer.tet_cutaway() == {'FINISHED'}
    s = settings()
    s.plane.location, s.plane.rotation_euler = (0.4, 0.55, 0.3), (0.4, 0.9, 0.0)
    bpy.context.view_layer.update()
    kept = expected_kept(s.plane, V, T)
    for scale in ((1, 1, 0), (-1, 1, 1)):      # Z scaled to 0; X mirrored (its +Z then flips)
        s.plane.scale = scale
        assert bpy.ops.gamer.tet_cutaway_update() == {'FINISHED'}
        if scale[2]:
            kept = expected_kept(s.plane, V, T)
        assert s.kept_cells == len(kept)
    s.plane.scale = (0, 1, 1)
    with pytest.raises(RuntimeError, match="scaled to 0 along its X or Y axis"):
        bpy.ops.gamer.tet_cutaway_update()


def test_a_plane_that_misses_the_mesh_warns(cube_result):
    V, T, _ = cube_result
    assert bpy.ops.gamer.tet_cutaway() == {'FINISHED'}
    s = settings()
    s.plane.rotation_euler = (0, 0, 0)          # arrow up: what is above the plane goes
    s.plane.location = (0.5, 0.5, 5.0)
    bpy.context.view_layer.update()
    assert bpy.ops.gamer.tet_cutaway_update() == {'FINISHED'}
    assert s.kept_cells == len(T) and not s.status_error
    assert s.status.startswith(f"the plane misses the mesh: all {len(T)} tets are behind it")
    s.plane.location = (0.5, 0.5, -5.0)
    bpy.context.view_layer.update()
    assert bpy.ops.gamer.tet_cutaway_update() == {'FINISHED'}
    assert s.kept_cells == 0 and len(s.cut_object.data.polygons) == 0
    assert s.status.startswith("the plane leaves no tetrahedra behind it")


def test_after_a_tetgen_run_colours_follow_the_legend_and_the_min_dihedral(tmp_path):
    b = box((-2, -2, -2), (2, 2, 2), 10)
    ball = icosphere((0.2, 0, 0), 1.0, 2, 20)
    for name, d, marker in (("Box", b, 1), ("Ball", ball, 2)):
        obj = mesh_io.new_object(name, d["V"], d["F"], d["markers"])
        obj.gamer.domain.is_domain = True
        obj.gamer.domain.region_marker = marker
    tet = bpy.context.scene.gamer.tet
    tet.output_dir, tet.file_name, tet.write_dolfin = str(tmp_path), "cell", False
    settings().after_run = True
    try:
        assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
        mesh = tet_ops.last_result["mesh"]
        s = settings()
        assert s.cut_object.name == "cell_cutaway" and not s.status_error
        assert not bpy.data.objects["cell_boundary"].visible_get()    # hidden behind the cut
        V, T = mesh.vertices, mesh.cells
        _, _, attrs = shown(s.cut_object)
        angles = np.array([min_dihedral(V, T[c]) for c in attrs["gamer_cell"]])
        assert angles.min() > 0
        assert np.allclose(attrs["gamer_min_dihedral"], angles, atol=1e-3)
        # Each legend row "lo–hi°" (the last "≥ 60°") has the colour of exactly the faces whose tet
        # lies in it.
        edges = [0, 5, 10, 15, 20, 30, 40, 50, 60, 70.53]
        rows = list(s.legend)
        assert [r.label for r in rows] == [f"{lo:g}–{hi:g}°" for lo, hi in zip(edges, edges[1:-1])] \
            + ["≥ 60°"]
        assert len({tuple(r.color) for r in rows}) == len(rows)
        for r, lo, hi in zip(rows, edges, edges[1:]):
            inside = (attrs["gamer_min_dihedral"] >= lo) & (attrs["gamer_min_dihedral"] < hi)
            assert np.allclose(attrs["color"][inside], tuple(r.color), atol=1e-6)
            assert np.all(np.abs(attrs["color"][~inside] - tuple(r.color)).max(axis=(1, 2)) > 1e-3)
        all_angles = np.array([min_dihedral(V, t) for t in T])
        assert [r.count for r in rows] == np.histogram(all_angles, bins=edges)[0].tolist()
        assert s.legend_title == f"All {len(T)} tets:"
        image = bpy.data.images[tet_cutaway_ops.HISTOGRAM_IMAGE]
        assert image.size[0] > 100 and image.packed_file is not None
        # By region, each row names the domain objects of its marker.
        s.color_by = 'REGION'
        markers = np.asarray(mesh.cell_markers)
        assert [(r.label, r.count) for r in s.legend] == [("region 1: Box", int((markers == 1).sum())),
                                                         ("region 2: Ball", int((markers == 2).sum()))]
        # The regions' names do not fit beside their bars on the default sidebar (the real window's
        # screenshot cut them to "region ..."): rows of their own; the angle ranges do.
        for color_by, own_rows in (('MIN_DIHEDRAL', False), ('REGION', True)):
            s.color_by = color_by
            log = []
            tet_cutaway_panel.draw_legend(LayoutRecorder(log), bpy.context, s)
            assert {r.label for r in s.legend} <= {k.get("text") for n, a, k in log if n == "label"}
            beside = [k for n, a, k in log if n == "split" and k.get("factor") == tet_cutaway_panel.LABEL_SHARE]
            assert len(beside) == (0 if own_rows else len(s.legend)), color_by
    finally:
        tet_ops.last_result = None


def test_after_reopening_the_file_the_tets_are_read_back_from_the_dolfin_file(tmp_path):
    meshio = pytest.importorskip("meshio")
    for name, d, marker in (("Box", box((-2, -2, -2), (2, 2, 2), 10), 1),
                            ("Ball", icosphere((0.2, 0, 0), 1.0, 2, 20), 2)):
        obj = mesh_io.new_object(name, d["V"], d["F"], d["markers"])
        obj.gamer.domain.is_domain = True
        obj.gamer.domain.region_marker = marker
    tet = bpy.context.scene.gamer.tet
    tet.output_dir, tet.file_name = str(tmp_path), "cell"          # DOLFIN XML is on by default
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    assert bpy.ops.gamer.tet_cutaway() == {'FINISHED'}
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "cell.blend"))
    tet_ops.last_result = None                    # a new Blender session: nothing in memory
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "cell.blend"))
    s = settings()
    s.plane.location.x -= 0.3
    bpy.context.view_layer.update()
    assert bpy.ops.gamer.tet_cutaway_update() == {'FINISHED'}
    m = meshio.read(str(tmp_path / "cell.xml"))
    V, T = m.points, m.cells_dict["tetra"]
    kept = expected_kept(s.plane, V, T)
    assert s.kept_cells == len(kept) and s.status.endswith("(tets read back from cell.xml)")
    assert_closed_surface_of(*shown(s.cut_object)[:2], abs(tet_volumes(V, T[kept])).sum())
    # The legend names the regions after the scene's domains, the run's being gone from memory.
    bpy.data.objects["Ball"].name = "Nucleus"
    s.color_by = 'REGION'
    assert [r.label for r in s.legend] == ["region 1: Box", "region 2: Nucleus"]
    # The file gone too: the message says what to do.
    os.remove(tmp_path / "cell.xml")
    with pytest.raises(RuntimeError, match="no tetrahedral mesh in memory: run Tetrahedralize"):
        bpy.ops.gamer.tet_cutaway_update()
