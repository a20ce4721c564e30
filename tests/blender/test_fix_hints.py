"""An error that has a fix in the add-on names it (issue 20): each case provokes the pygamer error
through the real operator, checks that the Blender message names the panel and button
(blendgamer/fix_hints.py), and where the hint names a button, follows it and checks that it does
what the message says (selects the faces, fixes the mesh). The expected texts are written out here,
not taken from fix_hints, and the names they use are checked against what the panels draw."""
import os
import re
import types

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, coarsen_ops, import_ops, panels, quality_panels, smooth_ops, topology_ops
from helpers import LayoutRecorder, add_object, icosphere, snapshot

pygamer = _pygamer.load()

INTERSECTIONS_HINT = ("Mesh Quality > Quality Checks > Intersections selects these faces; "
                      "Surface Mesh Conditioning > Repair Self-Intersections repairs them")
TOPOLOGY = "Mesh Quality > Check Topology (with Select Problems, in Edit Mode)"
NOT_CLOSED_HINT = f"{TOPOLOGY} selects the boundary edges; Surface Mesh Conditioning > Fill Holes closes the holes"
NOT_MANIFOLD_HINT = f"{TOPOLOGY} selects the non-manifold edges; delete or separate the extra faces"
WINDING = "(Edit Mode: Mesh > Normals > Recalculate Outside, or Smooth with Fix Orientation First)"
NOT_ORIENTED_HINT = f"Make the normals consistent {WINDING}"
REGION_POINT_HINT = ("Move the domain's Region Point Empty inside the region, or clear Region Point in the "
                     "Tetrahedralization panel to let GAMer choose one")
TETGEN_HINT = ("Condition the domains first (Surface Mesh Conditioning: Smooth, Coarse Dense) or relax "
               "Tetrahedralization > Quality")
TIME_LIMIT_HINT = "Raise Time Limit in the Tetrahedralization panel (0 = no limit)"

TET_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TET_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])   # the outward unit tetrahedron


def domain(name, V, F, tmp_path):
    """A mesh object that is the scene's only domain; no file format chosen, so nothing is written."""
    obj = add_object(name, V, F)
    obj.gamer.domain.is_domain = True
    tet = bpy.context.scene.gamer.tet
    tet.output_dir, tet.file_name = str(tmp_path), "cell"
    return obj


def tet_error():
    """The ERROR text of a failing gamer.tetrahedralize, without Blender's "Error: " framing."""
    with pytest.raises(RuntimeError) as err:
        bpy.ops.gamer.tetrahedralize()
    return str(err.value).strip().removeprefix("Error: ")


def pierced_sphere(tmp_path):
    V, F = icosphere(2)
    V = V.copy()
    V[0] *= -1.5                       # one vertex pushed out through the far side
    return domain("Sphere", V, F, tmp_path)


def test_self_intersecting_names_the_check_that_selects_and_the_repair_that_fixes(tmp_path):
    obj = pierced_sphere(tmp_path)
    message = tet_error()
    assert re.match(r"Tetrahedralize: domain 0 \('Sphere'\) is self-intersecting: faces \d+ and \d+", message)
    assert message.endswith(". " + INTERSECTIONS_HINT)
    assert bpy.context.scene.gamer.tet.status.endswith(INTERSECTIONS_HINT)   # the panel's status line too
    named = {int(f) for pair in re.findall(r"faces (\d+) and (\d+)", message) for f in pair}
    # Intersections selects these faces ...
    assert bpy.ops.gamer.quality_check(check='INTERSECTIONS') == {'FINISHED'}
    (finding,) = [f for f in obj.gamer_findings.items if f.check == 'INTERSECTIONS']
    assert named <= {int(i) for i in finding.indices.split()}
    # ... and Repair Self-Intersections repairs them: the same domain then tetrahedralizes.
    assert bpy.ops.gamer.repair_self_intersections() == {'FINISHED'}
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}


def test_open_domain_names_check_topology_and_fill_holes(tmp_path):
    obj = domain("Tet", TET_V, TET_F[:3], tmp_path)
    message = tet_error()
    assert message.startswith("Tetrahedralize: domain 0 ('Tet') is not closed: boundary edge ")
    assert message.endswith(". " + NOT_CLOSED_HINT)
    # Check Topology with Select Problems selects the three edges of the missing face ...
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='DESELECT')
    assert bpy.ops.gamer.check_topology(select_offenders=True) == {'FINISHED'}
    bpy.ops.object.mode_set(mode='OBJECT')
    assert sorted(tuple(sorted(e.vertices)) for e in obj.data.edges if e.select) == [(1, 2), (1, 3), (2, 3)]
    # ... and Fill Holes closes it.
    assert bpy.ops.gamer.fill_holes() == {'FINISHED'}
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}


def test_non_manifold_domain_names_check_topology(tmp_path):
    V = np.vstack([TET_V, [[0, -1, 0], [0, 0, -1]]])      # a second tetrahedron on edge (0, 1)
    domain("Glued", V, np.vstack([TET_F, [[0, 1, 4], [0, 5, 1], [0, 4, 5], [1, 5, 4]]]), tmp_path)
    message = tet_error()
    assert message.startswith("Tetrahedralize: domain 0 ('Glued') is not manifold: edge (0, 1) of faces ")
    assert message.endswith(". " + NOT_MANIFOLD_HINT)


def test_inconsistent_winding_names_recalculate_outside_which_fixes_it(tmp_path):
    F = TET_F.copy()
    F[3] = F[3][::-1]
    domain("Flipped", TET_V, F, tmp_path)
    message = tet_error()
    assert message.startswith("Tetrahedralize: domain 0 ('Flipped') is not consistently oriented: ")
    assert message.endswith(". " + NOT_ORIENTED_HINT)
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.mesh.normals_make_consistent(inside=False)      # Mesh > Normals > Recalculate Outside
    bpy.ops.object.mode_set(mode='OBJECT')
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}


def test_region_point_outside_names_the_field_and_clearing_it_works(tmp_path):
    obj = domain("Tet", TET_V, TET_F, tmp_path)
    empty = bpy.data.objects.new("Point", None)
    bpy.context.scene.collection.objects.link(empty)
    empty.location = (5, 5, 5)
    obj.gamer.domain.region_point = empty
    bpy.context.view_layer.update()
    message = tet_error()
    assert message.startswith("Tetrahedralize: region point (5.000000, 5.000000, 5.000000) of domain 0 ")
    assert message.endswith(". " + REGION_POINT_HINT)
    obj.gamer.domain.region_point = None
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}


@pytest.mark.parametrize("fault, start, hint", [
    ("segfault", "TetGen crashed (signal 11", TETGEN_HINT),
    ("throw", "TetGen hit an internal error", TETGEN_HINT),
    ("oom", "TetGen ran out of memory", TETGEN_HINT),
    ("hang", "TetGen exceeded the time limit of 0.5 s", TIME_LIMIT_HINT)])
def test_tetgen_failures_name_what_to_try(tmp_path, fault, start, hint):
    domain("Tet", TET_V, TET_F, tmp_path)
    bpy.context.scene.gamer.tet.time_limit = 0.5
    try:   # the test hook stays set in this process until it is reset
        pygamer._core._set_tetgen_child_fault(fault)
        message = tet_error()
    finally:
        pygamer._core._set_tetgen_child_fault("none")
    assert message.startswith("Tetrahedralize: " + start)
    assert message.endswith(". " + hint)


def test_label_volume_without_labels_names_the_dialog_modes(tmp_path):
    path = tmp_path / "grey.npy"
    np.save(path, np.zeros((2, 3, 4)))
    with pytest.raises(RuntimeError) as err:
        bpy.ops.import_scene.gamer_volume(filepath=str(path), mode='LABELS')
    message = str(err.value)
    assert "no voxel of the 4 x 3 x 2 volume carries a label" in message
    assert message.strip().endswith("check that this is the label image, or import a grey-level image with "
                                    "Mode Grey Level or Threshold Mask")
    assert len(bpy.data.objects) == 0


def test_enclosing_a_point_names_the_operator_options(tmp_path):
    obj = add_object("Point", 0 * TET_V, TET_F)
    before = snapshot(obj)
    with pytest.raises(RuntimeError) as err:
        bpy.ops.gamer.add_enclosing_domain()
    message = str(err.value)
    assert "Add Enclosing Domain: enclosing_domain: the surfaces have no size" in message
    assert message.strip().endswith("or set Edge Length > 0 and turn Relative Margin off (the operator's redo "
                                    "panel) to box the point")
    assert snapshot(obj) == before and len(bpy.data.objects) == 1


def _drawn(panel_cls):
    log = []
    panel_cls.draw(types.SimpleNamespace(layout=LayoutRecorder(log)), bpy.context)
    return log


def test_the_names_in_the_hints_are_what_the_add_on_shows(tmp_path):
    """Each name a hint uses is a panel's title, an operator's label, a button's text, a setting's name or
    a choice of a setting, so a renamed button fails here."""
    domain("Tet", TET_V, TET_F, tmp_path)
    shown = {p.bl_label for p in (panels.GAMER_PT_mesh_quality, panels.GAMER_PT_surface_conditioning,
                                  panels.GAMER_PT_tetrahedralization, quality_panels.GAMER_PT_quality_checks)}
    shown |= {c.bl_label for c in (smooth_ops.GAMER_OT_smooth_surface, coarsen_ops.GAMER_OT_coarsen_dense,
                                   coarsen_ops.GAMER_OT_fill_holes, topology_ops.GAMER_OT_check_topology)}
    shown.add(bpy.ops.gamer.repair_self_intersections.get_rna_type().name)
    for panel in (quality_panels.GAMER_PT_quality_checks, panels.GAMER_PT_tetrahedralization):
        shown |= {c[2]["text"] for c in _drawn(panel) if c[0] != "set" and "text" in c[2]}
    settings = {
        "Select Problems": bpy.context.scene.gamer.bl_rna.properties["select_offenders"],
        "Fix Orientation First": bpy.ops.gamer.smooth_surface.get_rna_type().properties["fix_orientation"],
        "Time Limit": bpy.context.scene.gamer.tet.bl_rna.properties["time_limit"],
        "Region Point": bpy.context.active_object.gamer.domain.bl_rna.properties["region_point"],
        "Edge Length": bpy.ops.gamer.add_enclosing_domain.get_rna_type().properties["edge_length"],
        "Relative Margin": bpy.ops.gamer.add_enclosing_domain.get_rna_type().properties["relative"],
    }
    assert all(prop.name == name for name, prop in settings.items())
    modes = {item[1] for item in import_ops.VOLUME_MODES}
    used = {"Mesh Quality", "Quality Checks", "Intersections", "Surface Mesh Conditioning",
            "Repair Self-Intersections", "Check Topology", "Fill Holes", "Smooth", "Coarse Dense",
            "Tetrahedralization", "Quality"}
    assert used <= shown, used - shown
    assert {"Grey Level", "Threshold Mask"} <= modes
