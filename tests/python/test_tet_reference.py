"""Comparison with the original BlendGAMer 2.0.8 output (shared/data/reference/blendgamer): the decimated CRU
surface (995 vertices, 1998 faces, 4 closed components), its boundary markers and the DOLFIN XML the original
wrote after TetGen q1.5/12 O8/7 A Y a (marker 10, volume bound 5000).

The surface is rebuilt from the reference XML (its 1998 marked boundary facets). Differences we assert on
purpose: the original seeded only one of the 4 components, so 3 of them got TetGen's automatic region numbers
11, 12, 13 and no volume bound; we seed every component, so all tets carry marker 10. The original wrote
unmarked facets as -1 into a "uint" collection; we do not write unmarked facets."""
import json
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from pygamer import _core
from tet_meshes import coord_key, surface_volume, tet_volumes

REF = os.path.join(os.environ.get("GAMER_DATA_DIR", "/work/shared/data"), "reference/blendgamer")


def read_reference():
    root = ET.parse(os.path.join(REF, "tt-sr-mit.decimated2k.blendgamer2_tetmesh.xml")).getroot()
    mesh = root.find("mesh")
    verts = mesh.find("vertices")
    V = np.zeros((int(verts.get("size")), 3))
    for v in verts:
        V[int(v.get("index"))] = [float(v.get(k)) for k in "xyz"]
    T = np.array([[int(c.get(f"v{k}")) for k in range(4)] for c in mesh.find("cells")])
    coll = {int(c.get("dim")): c for c in mesh.find("domains")}
    facets = []
    for e in coll[2]:
        cell = np.sort(T[int(e.get("cell_index"))])
        local = int(e.get("local_entity"))
        f = np.delete(cell, local)
        # Orient the facet outward from its cell (away from the opposite vertex): consistent per component.
        a, b, c = V[f]
        if np.dot(np.cross(b - a, c - a), V[cell[local]] - a) > 0:
            f = f[[0, 2, 1]]
        facets.append((f, int(e.get("value"))))
    cell_markers = np.array([int(e.get("value")) for e in coll[3]])
    return V, T, facets, cell_markers


@pytest.fixture(scope="module")
def reference():
    return read_reference()


def test_reference_surface_and_our_tetrahedralization(reference, tmp_path):
    V, T, facets, ref_cm = reference
    expected = json.load(open(os.path.join(REF, "tt-sr-mit.decimated2k.blendgamer2_marked.expected.json")))
    assert len(V) == expected["dolfin_output"]["vertices"] and len(T) == expected["dolfin_output"]["tetrahedra"]
    assert len(facets) == 1998
    # Surface: the facets, renumbered to the 995 surface vertices; orientation from the reference cells does
    # not matter for us (TetGen and our checks ignore it).
    used = np.unique(np.concatenate([f for f, _ in facets]))
    assert len(used) == 995
    remap = -np.ones(len(V), dtype=np.int64)
    remap[used] = np.arange(len(used))
    SV = V[used]
    SF = np.array([remap[f] for f, _ in facets])
    markers = np.array([m if m != -1 else 0 for _, m in facets], dtype=np.int32)
    assert {int(k): int(v) for k, v in zip(*np.unique(markers, return_counts=True))} == {0: 199, 30: 666, 40: 666, 50: 467}
    ours = _core.tetrahedralize([{"V": SV, "F": SF, "markers": markers, "marker": 10, "max_volume": 5000.0}],
                                max_radius_edge_ratio=1.5, min_dihedral_angle=12.0, optimization_level=8)
    assert ours["stats"]["switches"].startswith("pzq1.5/12O8YAa")
    assert len(ours["stats"]["region_points"]) == 4  # one seed per component
    # Same domain volume as the original's tets (sum of |signed volume| per its markers).
    ref_volume = sum(v["volume_sum"] for v in expected["dolfin_output"]["checks"]["per_cell_marker"].values())
    vol = tet_volumes(ours["vertices"], ours["cells"])
    assert abs(vol.sum() - abs(np.abs(tet_volumes(V, T)).sum())) < 1e-6 * ref_volume
    assert abs(vol.sum() - surface_volume(SV, SF)) < 1e-9 * ref_volume
    assert abs(abs(np.abs(tet_volumes(V, T)).sum()) - ref_volume) < 1e-6 * ref_volume
    # Ours: every tet in the domain's marker (the original: 10, 11, 12, 13).
    assert set(ours["cell_markers"].tolist()) == {10}
    assert set(ref_cm.tolist()) == {10, 11, 12, 13}
    # The boundary faces and their markers are the same as the original's.
    got = {coord_key(ours["vertices"], f): int(m) for f, m in zip(ours["faces"], ours["face_markers"]) if m != 0}
    want = {coord_key(V, f): m for f, m in facets if m != -1}
    assert got == want
    # Written and read back with legacy DOLFIN like the original's file.
    dolfin = pytest.importorskip("dolfin")
    path = str(tmp_path / "ours.xml")
    _core.write_dolfin_xml(path, ours["vertices"], ours["cells"], ours["cell_markers"], ours["faces"], ours["face_markers"])
    m = dolfin.Mesh(path)
    m.init(2)
    fm = m.domains().markers(2)
    assert sorted(fm.values()) == sorted(want.values())
