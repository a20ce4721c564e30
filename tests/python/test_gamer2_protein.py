"""GAMer 2's protein tutorial (2JHO, "meshing a protein using PyGAMer") through pygamer's GAMer 2 layer:
molsurf -> orientation -> split -> smooth -> coarsening loop -> markers -> box -> makeTetMesh -> writeDolfin,
written as a GAMer 2 script would be, then checked against GAMer 2's recorded outputs where they are
facts of the molecule (volume), and by legacy dolfin (a child process, apart from dolfinx) and meshio."""
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import pygamer

PDB = pathlib.Path(__file__).resolve().parents[2] / "docs" / "examples" / "data" / "2jho.pdb"
GAMER2_PROTEIN_VOLUME = 19248.32   # A^3, GAMer 2's outer surface (reference/gamer/..._outputs.txt)
PROTEIN, BOX, SOLVENT = 23, 50, 5


def tutorial(out):
    """The tutorial's steps in GAMer 2's API; returns what the tests look at."""
    facts = {}
    mesh = pygamer.readPDB_molsurf(str(PDB))
    facts["orientation"] = mesh.compute_orientation()
    mesh.correctNormals()
    meshes = mesh.splitSurfaces()
    facts["volumes"] = [m.getVolume() for m in meshes]
    mesh = meshes[0]
    facts["start"] = (mesh.nVertices, mesh.getVolume(), mesh.nVertices - mesh.nEdges + mesh.nFaces)
    for v in mesh.vertexIDs:
        v.data().selected = True
    mesh.smooth(max_iter=5, preserve_ridges=True, verbose=True)
    facts["rounds"] = []
    for _ in range(5):
        mesh.coarse_dense(rate=2, numiter=3)
        mesh.coarse_flat(rate=0.1, numiter=3)
        mesh.smooth(max_iter=3, preserve_ridges=True)
        facts["rounds"].append((mesh.nVertices, mesh.nEdges, mesh.nFaces))
    mesh.smooth(max_iter=10, preserve_ridges=True)
    for f in mesh.faceIDs:
        f.data().marker = PROTEIN
    root = mesh.getRoot()
    root.ishole = True
    root.marker = -1
    center, radius = mesh.getCenterRadius()
    mesh.translate(-center)
    box = pygamer.surfacemesh.cube(5)
    for f in box.faceIDs:
        f.data().marker = BOX
    root = box.getRoot()
    root.ishole = False
    root.marker = SOLVENT
    box.scale(radius * 2)
    facts["protein"] = mesh
    facts["box_side"] = 4 * radius
    tetmesh = pygamer.makeTetMesh([mesh, box], "q1.3/10O8/7AC")
    facts["tets"] = (tetmesh.nVertices, tetmesh.nCells)
    pygamer.writeDolfin(str(out / "outputTetMesh.xml"), tetmesh)
    pygamer.writeVTK(str(out / "outputTetMesh.vtk"), tetmesh)
    pygamer.writeOFF(str(out / "protein.off"), mesh)
    return facts


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("gamer2_protein")
    return out, tutorial(out)


def test_molsurf_orients_and_splits_largest_first_with_gamer2s_volume(run):
    _, facts = run
    components, orientable, manifold = facts["orientation"]
    assert components >= 2 and orientable and manifold       # the protein and its internal voids
    volumes = facts["volumes"]
    assert len(volumes) == components and all(v > 0 for v in volumes)   # every piece outward
    assert volumes[0] > 100 * max(volumes[1:])
    assert volumes[0] == pytest.approx(GAMER2_PROTEIN_VOLUME, rel=0.03)


def test_conditioning_coarsens_and_keeps_shape_and_topology(run):
    _, facts = run
    n0, volume0, euler0 = facts["start"]
    rounds = facts["rounds"]
    assert all(b[0] < a[0] for a, b in zip(rounds, rounds[1:])) and rounds[-1][0] < n0 / 3
    assert all(v - e + f == euler0 for v, e, f in rounds)
    mesh = facts["protein"]
    # One closed surface (b0 = b2 = 1) whose tunnels (b1 = 2 genus) are those it started with.
    assert mesh.getBettiNumbers() == (True, 1, 2 - euler0, 1)
    assert mesh.getVolume() == pytest.approx(volume0, rel=0.02)
    q = pygamer.mesh_quality(mesh.mesh)
    assert q["angle"]["min"] > 5.0 and q["angle"]["max"] < 150.0
    assert {f.data().marker for f in mesh.faceIDs} == {PROTEIN}
    centre, _ = mesh.getCenterRadius()
    assert np.abs(centre).max() < 1e-9


DOLFIN_CHECK = """
import json, sys
from dolfin import Mesh, MeshFunction, Measure, assemble, Constant
mesh = Mesh(sys.argv[1])
faces = MeshFunction("size_t", mesh, 2, mesh.domains())
cells = MeshFunction("size_t", mesh, 3, mesh.domains())
ds = Measure("ds", domain=mesh, subdomain_data=faces)
dx = Measure("dx", domain=mesh, subdomain_data=cells)
one = Constant(1.0)
print(json.dumps({"vertices": mesh.num_vertices(), "cells": mesh.num_cells(),
                  "cell_markers": sorted(set(int(x) for x in cells.array())),
                  "volume": assemble(one * dx(%d)), "protein_area": assemble(one * ds(%d)),
                  "box_area": assemble(one * ds(%d))}))
""" % (SOLVENT, PROTEIN, BOX)


def test_dolfin_xml_is_the_solvent_between_protein_and_box_for_legacy_dolfin(run):
    pytest.importorskip("dolfin")
    out, facts = run
    r = subprocess.run([sys.executable, "-c", DOLFIN_CHECK, str(out / "outputTetMesh.xml")],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert (got["vertices"], got["cells"]) == facts["tets"]
    assert got["cell_markers"] == [SOLVENT]
    protein, side = facts["protein"], facts["box_side"]
    assert got["volume"] == pytest.approx(side ** 3 - protein.getVolume(), rel=1e-6)
    assert got["protein_area"] == pytest.approx(protein.get_surface_area(), rel=1e-6)
    assert got["box_area"] == pytest.approx(6 * side ** 2, rel=1e-9)


def test_vtk_and_off_are_read_by_meshio(run):
    meshio = pytest.importorskip("meshio")
    out, facts = run
    vtk = meshio.read(out / "outputTetMesh.vtk")
    assert (len(vtk.points), len(vtk.cells_dict["tetra"])) == facts["tets"]
    assert set(np.unique(vtk.cell_data["cell_scalars"][0]).tolist()) == {SOLVENT}
    off = meshio.read(out / "protein.off")
    assert len(off.cells_dict["triangle"]) == facts["protein"].nFaces
