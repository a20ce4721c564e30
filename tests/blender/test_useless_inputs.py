"""Valid but useless inputs through the add-on's operators (issue 20, section 4): the report says
what to do, the scene and the mesh stay exactly as they were. The same cases in plain pygamer:
tests/python/test_useless_inputs.py."""
import os
import sys

import bpy
import numpy as np
import pytest

from blendgamer import mesh_io, tet_ops
from helpers import CUBE_F, CUBE_V, scene_snapshot, snapshot

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "python"))
from useless_inputs import IONS_PDB, one_labelled_voxel  # noqa: E402


def test_import_molecule_of_hetatm_records_only_names_the_option(tmp_path):
    path = tmp_path / "zinc.pdb"
    path.write_text(IONS_PDB)
    before = scene_snapshot()
    with pytest.raises(RuntimeError, match=r"Import molecule: .*zinc\.pdb:2: no ATOM records, only 2 "
                       r"HETATM records .*Blender: Import Molecule > HETATM Records\)"):
        bpy.ops.import_scene.gamer_molecule(filepath=str(path))
    assert scene_snapshot() == before
    # The option the message names is the dialog's.
    assert bpy.ops.import_scene.gamer_molecule(filepath=str(path), hetatm=True) == {'FINISHED'}
    assert len(bpy.context.active_object.data.polygons) > 0


@pytest.mark.parametrize("voxels,message", [
    (0, r"no voxel of the 5 x 4 x 3 volume carries a label"),
    (1, r"only one voxel of the 5 x 4 x 3 volume carries a label \(label 3 at voxel \(2, 1, 0\)\)")])
def test_import_volume_without_labels_or_with_one_labelled_voxel(tmp_path, voxels, message):
    labels = one_labelled_voxel((3, 4, 5), at=(0, 1, 2), label=3) * voxels
    path = tmp_path / "labels.npy"
    np.save(path, labels.astype(np.int16))
    before = scene_snapshot()
    with pytest.raises(RuntimeError, match="Import volume: volume_label_surfaces: " + message):
        bpy.ops.import_scene.gamer_volume(filepath=str(path), mode='LABELS')
    assert scene_snapshot() == before


def test_tetrahedralize_a_domain_scaled_flat_says_it_encloses_no_volume(tmp_path):
    cube = mesh_io.new_object("Cube", CUBE_V, CUBE_F)
    cube.scale = (2, 1, 0)                                 # world space: a flat, closed surface
    cube.gamer.domain.is_domain = True
    bpy.context.view_layer.update()
    tet = bpy.context.scene.gamer.tet
    tet.output_dir, tet.file_name = str(tmp_path), "flat"
    before, objects = snapshot(cube), scene_snapshot()
    with pytest.raises(RuntimeError, match=r"domain 0 \('Cube'\) encloses no volume: its surface is "
                       r"closed but flat or collapsed \(bounding box 2 x 1 x 0\).*see its Scale"):
        bpy.ops.gamer.tetrahedralize()
    assert snapshot(cube) == before and scene_snapshot() == objects
    assert tet.status_error and "encloses no volume" in tet.status
    assert tet_ops.RESULT_COLLECTION not in bpy.data.collections
    assert not list(tmp_path.iterdir())                    # no file written


def test_enclosing_domain_of_an_object_scaled_to_zero_says_so():
    cube = mesh_io.new_object("Cube", CUBE_V, CUBE_F)
    cube.scale = (0, 0, 0)
    bpy.context.view_layer.update()
    for obj in bpy.context.view_layer.objects:
        obj.select_set(obj == cube)
    before, objects = snapshot(cube), scene_snapshot()
    with pytest.raises(RuntimeError, match=r"Add Enclosing Domain: enclosing_domain: the surfaces have "
                       r"no size .*see its Scale"):
        bpy.ops.gamer.add_enclosing_domain()
    assert snapshot(cube) == before and scene_snapshot() == objects
