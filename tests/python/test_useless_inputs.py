"""Inputs that are valid but give nothing worth meshing get an error that says what to do (issue 20,
section 4): a PDB of HETATM records only, a label image without labels or with one labelled voxel,
and a closed surface that encloses no volume. The same cases through the add-on's operators:
tests/blender/test_useless_inputs.py."""
import numpy as np
import pytest

import pygamer
from useless_inputs import IONS_PDB, flat_tetrahedron, one_labelled_voxel


def test_hetatm_only_pdb_names_the_hetatm_option(tmp_path):
    path = tmp_path / "zinc.pdb"
    path.write_text(IONS_PDB)
    with pytest.raises(pygamer.FileError, match=r"zinc\.pdb:2: no ATOM records, only 2 HETATM records "
                       r"\(ligands, ions, waters\), which are read only with the hetatm option on "
                       r"\(pygamer: hetatm=True; Blender: Import Molecule > HETATM Records\)"):
        pygamer.molecular_surface(path)
    # What the message says works: the two ions' surface.
    mesh, stats = pygamer.molecular_surface(path, hetatm=True, spacing=0.5)
    assert stats["atoms"] == 2 and mesh.n_faces > 0 and mesh.topology()["closed"]


def test_label_image_without_labels_says_what_to_check():
    with pytest.raises(pygamer.MeshError, match=r"no voxel of the 5 x 4 x 3 volume carries a label "
                       r"\(every value rounds to 0\): nothing to mesh"):
        pygamer.label_surfaces(np.zeros((3, 4, 5), dtype=np.float32))
    labels = np.zeros((3, 4, 5), dtype=np.int32)
    labels[1, 1:3, 1:4] = 2
    with pytest.raises(pygamer.MeshError, match=r"none of the labels 9 occurs in the 5 x 4 x 3 volume "
                       r"\(its labels: 2\); ask for labels that occur"):
        pygamer.label_surfaces(labels, labels=[9])
    meshes, _ = pygamer.label_surfaces(labels)
    assert list(meshes) == [2]


def test_label_image_with_one_labelled_voxel_says_what_to_check():
    with pytest.raises(pygamer.MeshError, match=r"only one voxel of the 5 x 4 x 3 volume carries a label "
                       r"\(label 6 at voxel \(4, 1, 2\)\): its surface would be a 24-triangle blob"):
        pygamer.label_surfaces(one_labelled_voxel((3, 4, 5), at=(2, 1, 4), label=6))
    with pytest.raises(pygamer.MeshError, match=r"only one voxel of the 1 x 1 x 1 volume"):
        pygamer.label_surfaces(np.ones((1, 1, 1), dtype=np.int32))


def test_closed_surface_of_zero_volume_is_named_before_tetgen():
    V, F = flat_tetrahedron()                    # until now "self-intersecting: faces 0 and 1; ..."
    with pytest.raises(pygamer.MeshError, match=r"domain 0 encloses no volume: its surface is closed "
                       r"but flat or collapsed \(bounding box 1 x 1 x 0\)"):
        pygamer.tetrahedralize([pygamer.SurfaceMesh.from_arrays(V, F)])
    # An open surface of zero volume keeps its own, more useful, message.
    with pytest.raises(pygamer.MeshError, match=r"domain 0 is not closed"):
        pygamer.tetrahedralize([pygamer.SurfaceMesh.from_arrays(V, F[:3])])


def test_enclosing_a_surface_collapsed_to_a_point_says_so():
    V, F = flat_tetrahedron()
    point = pygamer.SurfaceMesh.from_arrays(np.zeros_like(V), F)
    with pytest.raises(pygamer.MeshError, match=r"enclosing_domain: the surfaces have no size \(all "
                       r"their vertices are at \(0\.000000, 0\.000000, 0\.000000\)\), so there is "
                       r"nothing to enclose"):
        pygamer.enclosing_box([point])
    # What the message offers instead: a box of the given edge length and absolute margin.
    box = pygamer.enclosing_box([point], 0.5, relative=False, edge_length=0.5)
    assert box.topology()["closed"]
