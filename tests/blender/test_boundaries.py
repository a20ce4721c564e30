"""Boundary marking: the boundary list, marker values (unique, 0 reserved), Edit-Mode assignment and
selection, the marker colour attribute, and the error paths."""
import bpy
import numpy as np
import pytest

from blendgamer import markers, mesh_io
from blendgamer.markers import UNLISTED_COLOR, UNMARKED_COLOR
from helpers import CUBE_F, CUBE_V, add_object, grid, info_lines

MARKER = mesh_io.MARKER_ATTRIBUTE


def face_markers(obj):
    was_edit = obj.mode == 'EDIT'
    if was_edit:
        bpy.ops.object.mode_set(mode='OBJECT')
    out = mesh_io.read_markers(obj.data)
    if was_edit:
        bpy.ops.object.mode_set(mode='EDIT')
    return out


def face_selection(obj):
    bpy.ops.object.mode_set(mode='OBJECT')
    me = obj.data
    f = np.empty(len(me.polygons), dtype=bool)
    me.polygons.foreach_get("select", f)
    v = np.empty(len(me.vertices), dtype=bool)
    me.vertices.foreach_get("select", v)
    bpy.ops.object.mode_set(mode='EDIT')
    return f, v


def edit_with_faces_selected(obj, mask):
    """Object Mode: select exactly the faces in mask (with their vertices, edges); Edit Mode."""
    if obj.mode == 'EDIT':
        bpy.ops.object.mode_set(mode='OBJECT')
    bpy.context.tool_settings.mesh_select_mode = (False, False, True)
    markers.apply_face_selection(obj, np.asarray(mask, dtype=bool), 'SET')
    bpy.ops.object.mode_set(mode='EDIT')


def make_grid(n=4):
    V, F = grid(n)
    return add_object("grid", V, F), V, F


def add_boundary(obj, name=None):
    assert bpy.ops.gamer.boundary_add() == {'FINISHED'}
    b = obj.gamer.boundaries[obj.gamer.active_boundary_index]
    if name:
        b.name = name
    return b


def set_active(obj, b):
    obj.gamer.active_boundary_index = list(obj.gamer.boundaries).index(b)


def test_add_gives_unique_increasing_markers_names_and_colours():
    obj, _, _ = make_grid()
    bs = [add_boundary(obj) for _ in range(3)]
    assert [b.marker for b in obj.gamer.boundaries] == [1, 2, 3]
    assert [b.name for b in obj.gamer.boundaries] == ["Boundary 1", "Boundary 2", "Boundary 3"]
    colours = {tuple(round(c, 3) for c in b.color) for b in obj.gamer.boundaries}
    assert len(colours) == 3
    assert obj.gamer.active_boundary_index == 2
    assert len(bs) == 3 and obj.gamer.schema_version == 1


def test_add_after_a_large_marker_uses_the_next_value():
    obj, _, _ = make_grid()
    b = add_boundary(obj)
    b.marker = 30
    assert add_boundary(obj).marker == 31


def test_duplicate_marker_is_refused_with_a_clear_message():
    obj, _, _ = make_grid()
    a, b = add_boundary(obj, "inner"), add_boundary(obj, "outer")
    b.marker = a.marker
    assert b.marker == 2 and b.applied_marker == 2
    msg = obj.gamer.boundary_message
    assert "marker value 1 is already used by boundary 'inner'" in msg
    assert "'outer' keeps 2" in msg


def test_marker_zero_is_reserved_for_unmarked():
    obj, _, _ = make_grid()
    b = add_boundary(obj)
    b.marker = 0
    assert b.marker == 1
    assert "reserved for unmarked" in obj.gamer.boundary_message


def test_assign_marks_exactly_the_selected_faces():
    obj, V, F = make_grid()
    b = add_boundary(obj)
    b.marker = 30
    sel = np.zeros(len(F), dtype=bool)
    sel[[0, 3, 5, 17]] = True
    edit_with_faces_selected(obj, sel)
    assert bpy.ops.gamer.boundary_assign() == {'FINISHED'}
    assert obj.mode == 'EDIT'
    mk = face_markers(obj)
    assert np.array_equal(mk, np.where(sel, 30, 0))
    attr = obj.data.attributes[MARKER]
    assert (attr.domain, attr.data_type) == ('FACE', 'INT')


def test_assign_takes_faces_from_another_boundary_and_unassign_only_touches_the_active(capfd):
    obj, V, F = make_grid()
    a, b = add_boundary(obj, "a"), add_boundary(obj, "b")
    first = np.zeros(len(F), dtype=bool)
    first[:10] = True
    set_active(obj, a)
    edit_with_faces_selected(obj, first)
    bpy.ops.gamer.boundary_assign()
    second = np.zeros(len(F), dtype=bool)
    second[5:15] = True
    set_active(obj, b)
    edit_with_faces_selected(obj, second)
    capfd.readouterr()
    bpy.ops.gamer.boundary_assign()
    assert info_lines(capfd) == [f"{obj.name}: 10 faces assigned to 'b' (marker 2), 5 of them taken "
                                 "from other boundaries"]
    expect = np.zeros(len(F), dtype=np.int32)
    expect[:5] = 1
    expect[5:15] = 2
    assert np.array_equal(face_markers(obj), expect)
    # Unassign with faces 0..7 selected and 'a' active: only a's faces 0..4 lose their marker.
    set_active(obj, a)
    sel = np.zeros(len(F), dtype=bool)
    sel[:8] = True
    edit_with_faces_selected(obj, sel)
    capfd.readouterr()
    assert bpy.ops.gamer.boundary_unassign() == {'FINISHED'}
    assert info_lines(capfd) == [f"{obj.name}: 5 selected faces removed from 'a' (now unmarked)"]
    expect[:5] = 0
    assert np.array_equal(face_markers(obj), expect)


def test_select_and_deselect_the_faces_of_a_boundary():
    obj, V, F = make_grid()
    a = add_boundary(obj)
    mask = np.zeros(len(F), dtype=bool)
    mask[[1, 2, 20, 31]] = True
    edit_with_faces_selected(obj, mask)
    bpy.ops.gamer.boundary_assign()
    other = np.zeros(len(F), dtype=bool)
    other[[7]] = True
    edit_with_faces_selected(obj, other)
    assert bpy.ops.gamer.boundary_select() == {'FINISHED'}       # extends the selection
    fsel, vsel = face_selection(obj)
    assert np.array_equal(fsel, mask | other)
    assert np.array_equal(vsel, np.isin(np.arange(len(V)), F[mask | other].ravel()))
    assert bpy.ops.gamer.boundary_select(deselect=True) == {'FINISHED'}
    fsel, vsel = face_selection(obj)
    assert np.array_equal(fsel, other)
    assert np.array_equal(vsel, np.isin(np.arange(len(V)), F[other].ravel()))
    assert a.marker == 1


def test_select_all_marked_and_all_unmarked():
    obj, V, F = make_grid()
    add_boundary(obj)
    add_boundary(obj)
    m1 = np.arange(len(F)) < 6
    edit_with_faces_selected(obj, m1)
    bpy.ops.gamer.boundary_assign()
    m2 = (np.arange(len(F)) >= 10) & (np.arange(len(F)) < 13)
    set_active(obj, obj.gamer.boundaries[0])
    edit_with_faces_selected(obj, m2)
    bpy.ops.gamer.boundary_assign()
    assert bpy.ops.gamer.select_marked_faces() == {'FINISHED'}
    fsel, _ = face_selection(obj)
    assert np.array_equal(fsel, m1 | m2)
    assert bpy.ops.gamer.select_marked_faces(unmarked=True) == {'FINISHED'}
    fsel, _ = face_selection(obj)
    assert np.array_equal(fsel, ~(m1 | m2))
    assert tuple(bpy.context.tool_settings.mesh_select_mode) == (False, False, True)


def test_changing_the_marker_relabels_the_faces_in_both_modes():
    obj, V, F = make_grid()
    b = add_boundary(obj)
    other = add_boundary(obj)
    mask = np.arange(len(F)) % 3 == 0
    set_active(obj, b)
    edit_with_faces_selected(obj, mask)
    bpy.ops.gamer.boundary_assign()
    other.marker = 1                                 # b has 1: refused
    assert "already used" in obj.gamer.boundary_message
    b.marker = 40                                    # Edit Mode: through bmesh
    assert obj.gamer.boundary_message == ""          # accepted: the old complaint is cleared
    bpy.ops.object.mode_set(mode='OBJECT')
    assert np.array_equal(face_markers(obj), np.where(mask, 40, 0))
    b.marker = 41                                    # Object Mode: through the attribute
    assert np.array_equal(face_markers(obj), np.where(mask, 41, 0))
    assert other.marker == 2 and b.applied_marker == 41


def test_remove_unmarks_its_faces_and_remove_all_unmarks_every_listed_boundary():
    obj, V, F = make_grid()
    a, b = add_boundary(obj, "a"), add_boundary(obj, "b")
    for bnd, lo, hi in ((a, 0, 8), (b, 8, 20)):
        set_active(obj, bnd)
        m = np.zeros(len(F), dtype=bool)
        m[lo:hi] = True
        edit_with_faces_selected(obj, m)
        bpy.ops.gamer.boundary_assign()
    bpy.ops.object.mode_set(mode='OBJECT')
    set_active(obj, a)
    assert bpy.ops.gamer.boundary_remove() == {'FINISHED'}
    expect = np.zeros(len(F), dtype=np.int32)
    expect[8:20] = 2
    assert np.array_equal(face_markers(obj), expect)
    assert [x.name for x in obj.gamer.boundaries] == ["b"]
    assert bpy.ops.gamer.boundary_remove_all() == {'FINISHED'}
    assert not face_markers(obj).any() and len(obj.gamer.boundaries) == 0
    assert not bpy.ops.gamer.boundary_remove_all.poll()


def corner_colors(obj):
    attr = obj.data.color_attributes[markers.COLOR_ATTRIBUTE]
    assert (attr.domain, attr.data_type) == ('CORNER', 'BYTE_COLOR')
    c = np.empty(len(obj.data.loops) * 4, dtype=np.float32)
    attr.data.foreach_get("color", c)
    return c.reshape(-1, 4)


def test_colour_attribute_follows_boundaries_and_leaves_materials_alone():
    obj, V, F = make_grid()
    mat = bpy.data.materials.new("user_material")
    obj.data.materials.append(mat)
    b = add_boundary(obj)
    b.color = (0.0, 0.0, 1.0, 1.0)
    mask = np.arange(len(F)) < 4
    edit_with_faces_selected(obj, mask)
    bpy.ops.gamer.boundary_assign()
    bpy.ops.object.mode_set(mode='OBJECT')
    cols = corner_colors(obj)
    lp = markers.loop_polygons(obj.data)
    assert np.allclose(cols[mask[lp]], (0, 0, 1, 1), atol=0.01)
    assert np.allclose(cols[~mask[lp]], UNMARKED_COLOR, atol=0.01)
    b.color = (1.0, 0.0, 0.0, 1.0)                  # update callback rewrites the attribute
    assert np.allclose(corner_colors(obj)[mask[lp]], (1, 0, 0, 1), atol=0.01)
    assert [m.name for m in obj.data.materials] == ["user_material"]
    mi = np.empty(len(F), dtype=np.int32)
    obj.data.polygons.foreach_get("material_index", mi)
    assert not mi.any()


def test_show_marker_colours_sets_attribute_shading_on_3d_views():
    obj, V, F = make_grid()
    add_boundary(obj)
    screen = bpy.data.screens[0]
    assert bpy.ops.gamer.show_marker_colors() == {'FINISHED'}
    assert obj.data.color_attributes.active_color.name == markers.COLOR_ATTRIBUTE
    spaces = [s for scr in ([bpy.context.screen] if bpy.context.screen else bpy.data.screens)
              for a in scr.areas if a.type == 'VIEW_3D' for s in a.spaces if s.type == 'VIEW_3D']
    assert spaces and all(s.shading.type == 'SOLID' and s.shading.color_type == 'VERTEX'
                          for s in spaces)
    assert screen is not None


def test_unlisted_marker_values_get_the_unlisted_colour():
    obj = add_object("cube", CUBE_V, CUBE_F)
    markers.write_face_markers(obj, np.array([7] * 6 + [0] * 6, dtype=np.int32))
    markers.update_marker_colors(obj)
    cols = corner_colors(obj)
    lp = markers.loop_polygons(obj.data)
    assert np.allclose(cols[lp < 6], UNLISTED_COLOR, atol=0.01)


# ---- error paths -------------------------------------------------------------------------------

def test_assign_needs_edit_mode_a_boundary_and_a_selection():
    obj, V, F = make_grid()
    assert not bpy.ops.gamer.boundary_assign.poll()           # Object Mode
    bpy.ops.object.mode_set(mode='EDIT')
    assert not bpy.ops.gamer.boundary_assign.poll()           # no boundary
    bpy.ops.object.mode_set(mode='OBJECT')
    add_boundary(obj)
    edit_with_faces_selected(obj, np.zeros(len(F), dtype=bool))
    assert bpy.ops.gamer.boundary_assign() == {'CANCELLED'}
    assert not face_markers(obj).any()


def test_operators_refuse_non_mesh_objects():
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.view_layer.objects.active = cam
    for op in (bpy.ops.gamer.boundary_add, bpy.ops.gamer.show_marker_colors,
               bpy.ops.gamer.select_marked_faces):
        assert not op.poll()
    with pytest.raises(RuntimeError, match="Select a mesh object"):
        bpy.ops.gamer.boundary_add()


def test_write_face_markers_checks_the_shape():
    obj, V, F = make_grid()
    with pytest.raises(mesh_io.MeshIOError, match="must have shape"):
        markers.write_face_markers(obj, np.zeros(3, dtype=np.int32))


def test_every_property_of_the_boundary_domain_and_import_groups_is_described_and_bounded():
    from blendgamer.boundary_props import GAMerBoundary
    from blendgamer.domain_props import GAMerDomain
    from blendgamer.migrate_blendgamer2 import GAMerBlendGAMer2Settings
    for cls in (GAMerBoundary, GAMerDomain, GAMerBlendGAMer2Settings):
        for prop in cls.bl_rna.properties:
            if prop.identifier in ("rna_type", "name"):
                continue
            assert prop.name and prop.description, (cls.__name__, prop.identifier)
            if prop.type == 'INT':
                assert prop.hard_min > -2**31, (cls.__name__, prop.identifier)
