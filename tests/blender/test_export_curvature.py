"""Export Curvature (Tetrahedralization panel): the operator writes the curvature of the domain surfaces
on the mesh's vertices next to the mesh, the same files as the pygamer call on the same arrays."""
import os

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, tet_ops
from test_tetrahedralize import nested_scene, world

pygamer = _pygamer.load()
FORMATS = ("dolfin_xml", "xdmf", "vtu", "gmsh")


def run(tmp_path, method):
    cube, ball = nested_scene(tmp_path / "op")
    tet = bpy.context.scene.gamer.tet
    tet.write_dolfin = tet.write_xdmf = tet.write_vtu = tet.write_gmsh = True
    tet.load_result = False
    tet.export_curvature = method
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    return cube, ball, tet_ops.last_result


def surfaces_of(*objs):
    out = []
    for obj in objs:
        V, F, M = world(obj)
        out.append(pygamer.SurfaceMesh.from_arrays(V, F, M))
    return out


@pytest.mark.parametrize("method, key", [('MDSB', "mdsb"), ('JET', "jet")])
def test_operator_files_equal_the_pygamer_call(tmp_path, method, key):
    cube, ball, result = run(tmp_path, method)
    mesh = result["mesh"]
    kh = pygamer.boundary_vertex_curvature(mesh, surfaces_of(cube, ball), method=key)   # domain list order
    os.makedirs(tmp_path / "ref")
    expected = pygamer.write_tet(mesh, str(tmp_path / "ref" / "cell"), formats=FORMATS,
                                 point_data={"curvature": kh})
    names = sorted(os.path.basename(p) for p in result["files"])
    assert names == sorted(os.path.basename(p) for p in expected)
    assert {"cell_curvature.xml", "cell_curvature.xdmf"} <= set(names)
    for name in names:
        if name.endswith((".xml", ".xdmf", ".vtu")):
            assert (tmp_path / "op" / name).read_bytes() == (tmp_path / "ref" / name).read_bytes(), name

    # The sphere (radius 1 in world space) gets about 1/R, the vertices on no surface 0.
    on_surface = {tuple(v) for obj in (cube, ball) for v in world(obj)[0].tolist()}
    on_sphere = {tuple(v) for v in world(ball)[0].tolist()}
    rows = [tuple(v) for v in mesh.vertices.tolist()]
    sphere_rows = [i for i, v in enumerate(rows) if v in on_sphere]
    interior = [i for i, v in enumerate(rows) if v not in on_surface]
    assert len(sphere_rows) == len(on_sphere) and interior
    assert abs(kh[sphere_rows] - 1).max() < 0.15         # a 320-face icosphere: coarse (jets 12 % high)
    assert (kh[interior] == 0).all()


def test_method_changes_the_values_and_none_writes_no_curvature(tmp_path):
    run(tmp_path, 'MDSB')
    tet = bpy.context.scene.gamer.tet
    mdsb = (tmp_path / "op" / "cell_curvature.xml").read_text()
    tet.export_curvature, tet.file_name = 'JET', "jet"
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    assert (tmp_path / "op" / "jet_curvature.xml").read_text() != mdsb
    tet.export_curvature, tet.file_name = 'NONE', "none"
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    assert not any("curvature" in p for p in tet_ops.last_result["files"])
    tet.export_curvature, tet.file_name = 'MDSB', "gmsh_only"
    tet.write_dolfin = tet.write_xdmf = tet.write_vtu = False       # no format carries point data
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    assert [os.path.basename(p) for p in tet_ops.last_result["files"]] == ["gmsh_only.msh"]


def test_export_curvature_needs_keep_input_surface(tmp_path):
    nested_scene(tmp_path)
    tet = bpy.context.scene.gamer.tet
    tet.export_curvature, tet.keep_input_surface = 'MDSB', False
    with pytest.raises(RuntimeError, match="Export Curvature needs Keep Input Surface"):
        bpy.ops.gamer.tetrahedralize()
    assert tet.status_error and list(tmp_path.iterdir()) == []
