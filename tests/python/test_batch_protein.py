"""blendgamer/batch.py protein-workflow in a real headless Blender, at a reduced size (2 A grid, a
small box), every output read back with its real reader in plain python3: dolfinx for XDMF, legacy
dolfin for DOLFIN XML (in a child process, apart from dolfinx), meshio for VTU, gmsh's API for MSH."""
import json
import os
import pathlib
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest
import zstandard

import blender_under_test
from blender_under_test import run_batch

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
PDB = SOURCE / "docs" / "examples" / "data" / "2jho.pdb"
pytestmark = pytest.mark.blender
OPTIONS = {"spacing": 2.0, "margin": 0.2, "box_edge_length": 3.0}   # CI size: ~100k tetrahedra
PROTEIN, BOX, SOLVENT = 23, 50, 1          # the markers docs/workflow-protein.md documents
ZSTD_MAGIC = b"\x28\xb5\x2f\xfd"            # a Zstandard frame (RFC 8878)


def run_protein(*args, before=()):
    """Runs the job; `before`: scripts Blender runs first, e.g. to inject a failure."""
    return run_batch("protein-workflow", *args, before=before)


def option_args():
    """OPTIONS as the job's flags, and Export Curvature by jets (the plain pipeline has no such step)."""
    return [a for k, v in OPTIONS.items() for a in (f"--{k.replace('_', '-')}", v)] + ["--export-curvature", "jet"]


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    out = tmp_path_factory.mktemp("batch") / "protein-output"
    r = run_protein(PDB, *option_args(), "--output", out)
    assert r.returncode == 0, r.stderr + r.stdout[-4000:]
    return out, json.loads((out / "summary.json").read_text()), r.stdout


@pytest.fixture(scope="module")
def tets(batch):
    """The tetrahedra from the VTU (meshio) and their boundary faces, found from the cells alone
    (faces of one tetrahedron only), each oriented away from its tetrahedron, i.e. out of the
    solvent."""
    meshio = pytest.importorskip("meshio")
    out, _, _ = batch
    vtu = meshio.read(out / "2jho.vtu")
    V = vtu.points
    T = np.concatenate([c.data for c in vtu.cells if c.type == "tetra"])
    faces = np.concatenate([T[:, [1, 2, 3]], T[:, [0, 3, 2]], T[:, [0, 1, 3]], T[:, [0, 2, 1]]])
    opposite = np.concatenate([T[:, 0], T[:, 1], T[:, 2], T[:, 3]])
    key = np.sort(faces, axis=1)
    _, first, count = np.unique(key, axis=0, return_index=True, return_counts=True)
    once = first[count == 1]
    B, d = faces[once], opposite[once]
    a, b, c = V[B[:, 0]], V[B[:, 1]], V[B[:, 2]]
    inward = np.einsum("ij,ij->i", np.cross(b - a, c - a), V[d] - a) > 0
    B[inward] = B[inward][:, [0, 2, 1]]
    return V, T, B


def on_box(V, B):
    """True for the boundary faces lying in a face plane of the points' bounding box."""
    lo, hi = V.min(axis=0), V.max(axis=0)
    P = V[B]                                            # (k, 3 corners, 3 coordinates)
    return ((P == lo).all(axis=1) | (P == hi).all(axis=1)).any(axis=1)


def signed_volume(V, F):
    return float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6)


def face_key_markers(V, F, markers):
    """{sorted vertex-coordinate triple: marker} so faces of files with other numberings match."""
    return {tuple(sorted(map(tuple, V[f]))): int(m) for f, m in zip(F, markers)}


DEBIAN_BLENDER = shutil.which("blender")


@pytest.mark.skipif(not blender_under_test.IS_MODULE or DEBIAN_BLENDER is None,
                    reason="compares the bpy module's run with Debian's Blender 3.4: needs both")
def test_the_job_in_the_bpy_module_gives_what_debians_blender_3_4_gives(batch, tmp_path):
    # Same pygamer, same add-on, two Blenders: every count of the summary must agree, and the
    # geometry too (the add-on moves float32 coordinates through Blender the same way in both).
    out = tmp_path / "protein-output"
    r = blender_under_test.run_batch("protein-workflow", PDB, *option_args(), "--output", out,
                                     blender=DEBIAN_BLENDER)
    assert r.returncode == 0, r.stderr
    reference, summary = json.loads((out / "summary.json").read_text()), batch[1]
    for part in ("surface_raw", "surface", "box", "tets"):
        for key, value in reference[part].items():
            if isinstance(value, float):
                assert summary[part][key] == pytest.approx(value, rel=1e-9), (part, key)
            else:
                assert summary[part][key] == value, (part, key)


def test_every_file_is_written_and_the_last_line_names_the_folder(batch):
    out, summary, stdout = batch
    ours = [line for line in stdout.splitlines() if line.startswith("GAMer batch")]
    assert ours[-1] == f"GAMer batch protein-workflow: outputs in {out}"
    expected = {"2jho.xdmf", "2jho.h5", "2jho.xml", "2jho.vtu", "2jho_faces.vtu", "2jho.msh", "2jho.blend",
                "2jho_curvature.xdmf", "2jho_curvature.xml",
                "2jho_tet_quality.json", "2jho_tet_quality_dihedral.png", "2jho_tet_quality_volume.png",
                "2jho_surface_report.json", "2jho_surface_report.txt", "summary.json"}
    assert expected <= set(summary["files"]) == {p.name for p in out.iterdir()}
    assert not list(out.parent.glob(".*partial")), "the staging folder is left behind"
    blend = (out / "2jho.blend").read_bytes()
    if blend[:4] == ZSTD_MAGIC:          # Blender 5.0 and later compress .blend files by default
        blend = zstandard.ZstdDecompressor().decompressobj().decompress(blend)
    assert blend[:7] == b"BLENDER"
    assert b"workflow-partial" not in blend, "the saved scene names the staging folder"
    assert summary["markers"] == {"protein": PROTEIN, "box": BOX, "solvent": SOLVENT}
    # Every conditioning operator reported what it did (its INFO line).
    for label in ("Smooth '2jho'", "Coarse Dense '2jho'", "Normal Smooth '2jho'", "Tetrahedralize: "):
        assert label in stdout


def test_vtu_faces_carry_the_protein_and_box_markers_where_they_are(batch, tets):
    meshio = pytest.importorskip("meshio")
    out, summary, _ = batch
    V, T, B = tets
    assert (len(V), len(T)) == (summary["tets"]["vertices"], summary["tets"]["cells"])
    vtu = meshio.read(out / "2jho.vtu")
    assert set(np.unique(vtu.cell_data["cell_markers"][0]).tolist()) == {SOLVENT}
    faces = meshio.read(out / "2jho_faces.vtu")
    F = faces.cells_dict["triangle"]
    M = np.concatenate([d for c, d in zip(faces.cells, faces.cell_data["face_markers"]) if c.type == "triangle"])
    marked = face_key_markers(faces.points, F, M)
    boundary = face_key_markers(V, B, np.where(on_box(V, B), BOX, PROTEIN))
    # The marked faces are exactly the boundary of the solvent, box planes BOX, the rest PROTEIN.
    assert marked == boundary
    counts = {str(m): int(c) for m, c in zip(*np.unique(M, return_counts=True))}
    assert counts == summary["tets"]["face_markers"]
    assert counts[str(PROTEIN)] == summary["surface"]["faces"]   # the protein surface is kept (Y)
    assert counts[str(BOX)] == summary["box"]["faces"]


def test_solvent_volume_is_box_minus_protein(batch, tets):
    _, summary, _ = batch
    V, T, B = tets
    P = V[T]
    solvent = float(np.abs(np.einsum("ij,ij->i", P[:, 1] - P[:, 0],
                                     np.cross(P[:, 2] - P[:, 0], P[:, 3] - P[:, 0]))).sum() / 6)
    box = float(np.prod(V.max(axis=0) - V.min(axis=0)))       # an axis-aligned box
    # The protein faces point out of the solvent, into the protein: minus its enclosed volume.
    protein = -signed_volume(V, B[~on_box(V, B)])
    assert protein > 0
    assert solvent == pytest.approx(box - protein, rel=1e-9)
    assert summary["tets"]["volume"] == pytest.approx(solvent, rel=1e-9)
    assert summary["surface"]["volume"] == pytest.approx(protein, rel=1e-9)
    assert summary["box"]["volume"] == pytest.approx(box, rel=1e-9)


def test_xdmf_is_read_by_dolfinx_with_cell_and_facet_tags(batch):
    pytest.importorskip("dolfinx")
    from dolfinx import io
    from mpi4py import MPI
    out, summary, _ = batch
    with io.XDMFFile(MPI.COMM_WORLD, str(out / "2jho.xdmf"), "r") as xdmf:
        mesh = xdmf.read_mesh(name="mesh")
        mesh.topology.create_connectivity(2, 3)
        cells = xdmf.read_meshtags(mesh, name="cell_tags")
        facets = xdmf.read_meshtags(mesh, name="facet_tags")
    assert mesh.topology.index_map(0).size_local == summary["tets"]["vertices"]
    assert mesh.topology.index_map(3).size_local == summary["tets"]["cells"]
    assert set(np.unique(cells.values).tolist()) == {SOLVENT} and len(cells.values) == summary["tets"]["cells"]
    # Every tagged facet is on the boundary of the mesh (one cell) and carries its summary count.
    f2c = mesh.topology.connectivity(2, 3)
    assert all(len(f2c.links(f)) == 1 for f in facets.indices)
    counts = {str(m): int(c) for m, c in zip(*np.unique(facets.values, return_counts=True))}
    assert counts == summary["tets"]["face_markers"]


DOLFIN_READER = """
import json, sys
import numpy as np
from dolfin import Mesh
mesh = Mesh(sys.argv[1])
mesh.init(2)
faces = np.array(list(mesh.domains().markers(2).values()))
cells = mesh.domains().markers(3)
print(json.dumps({"vertices": mesh.num_vertices(), "cells": mesh.num_cells(), "cells_marked": len(cells),
                  "cell_markers": sorted(set(cells.values())),
                  "face_markers": {str(m): int(c) for m, c in zip(*np.unique(faces, return_counts=True))}}))
"""


def test_dolfin_xml_is_read_by_legacy_dolfin(batch):
    pytest.importorskip("dolfin")
    out, summary, _ = batch
    r = subprocess.run([sys.executable, "-c", DOLFIN_READER, str(out / "2jho.xml")], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert (got["vertices"], got["cells"]) == (summary["tets"]["vertices"], summary["tets"]["cells"])
    assert got["cell_markers"] == [SOLVENT] and got["cells_marked"] == got["cells"]
    assert got["face_markers"] == summary["tets"]["face_markers"]


def test_exported_curvature_is_the_protein_surfaces_own(batch):
    meshio = pytest.importorskip("meshio")
    import pygamer
    out, summary, _ = batch
    assert summary["options"]["export_curvature"] == "jet"
    xdmf = meshio.read(out / "2jho_curvature.xdmf").point_data["curvature"]
    vtu = meshio.read(out / "2jho.vtu")
    np.testing.assert_array_equal(vtu.point_data["curvature"], xdmf)
    faces = meshio.read(out / "2jho_faces.vtu")
    tris = np.concatenate([c.data for c in faces.cells if c.type == "triangle"])
    markers = np.concatenate([d for c, d in zip(faces.cells, faces.cell_data["face_markers"])
                              if c.type == "triangle"]).ravel()
    # The protein surface rebuilt from the marked tet faces: the surface given to TetGen (kept, Y).
    used, F = np.unique(tris[markers == PROTEIN], return_inverse=True)
    protein = pygamer.SurfaceMesh.from_arrays(faces.points[used], F.reshape(-1, 3).astype(np.int32))
    pygamer.orient_outward(protein)                          # the tets' faces come in either winding
    np.testing.assert_allclose(xdmf[used], pygamer.curvature(protein, "jet")["mean"], rtol=1e-8, atol=1e-10)
    assert np.median(xdmf[used]) > 0                         # a protein wound outward bulges out
    inside = np.setdiff1d(np.arange(len(xdmf)), np.unique(tris))
    assert inside.size and (xdmf[inside] == 0).all()


def test_msh_is_read_by_gmsh_with_named_physical_groups(batch):
    gmsh = pytest.importorskip("gmsh")
    out, summary, _ = batch
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(str(out / "2jho.msh"))
        tags, _, _ = gmsh.model.mesh.getNodes()
        assert len(tags) == summary["tets"]["vertices"]
        groups = {(dim, tag): gmsh.model.getPhysicalName(dim, tag) for dim, tag in gmsh.model.getPhysicalGroups()}
        assert groups == {(3, SOLVENT): "solvent", (2, PROTEIN): "protein", (2, BOX): "box"}
        counts = {}
        for (dim, tag) in groups:
            n = 0
            for entity in gmsh.model.getEntitiesForPhysicalGroup(dim, tag):
                _, elements, _ = gmsh.model.mesh.getElements(dim, entity)
                n += sum(len(e) for e in elements)
            counts[(dim, tag)] = n
    finally:
        gmsh.finalize()
    assert counts[(3, SOLVENT)] == summary["tets"]["cells"]
    assert {str(t): counts[(2, t)] for t in (PROTEIN, BOX)} == summary["tets"]["face_markers"]


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR", f"{path} is not a PNG"
    return struct.unpack(">II", data[16:24]), len(data)


def test_reports_and_their_png_plots(batch):
    out, summary, _ = batch
    pngs = sorted(out.glob("*.png"))
    assert {p.name for p in pngs} >= {"2jho_tet_quality_dihedral.png", "2jho_tet_quality_volume.png"}
    assert any(p.name.startswith("2jho_surface_report") for p in pngs)
    for p in pngs:
        (w, h), size = png_size(p)
        assert w >= 200 and h >= 200 and size > 5000, p
    tq = json.loads((out / "2jho_tet_quality.json").read_text())
    assert tq["num_cells"] == summary["tets"]["cells"] and tq["num_inverted"] == 0
    assert tq["min_dihedral"] == pytest.approx(summary["tets"]["min_dihedral"])
    assert sum(tq["dihedral_histogram"]) == 6 * summary["tets"]["cells"]
    surface = json.loads((out / "2jho_surface_report.json").read_text())
    assert surface   # the analysis sections of the Generate Mesh Report operator


def test_the_plain_pygamer_pipeline_makes_the_same_meshes(batch, tmp_path):
    _, summary, _ = batch
    sys.path.insert(0, str(SOURCE / "docs" / "examples"))
    import protein_workflow as wf
    assert (wf.PROTEIN_MARKER, wf.BOX_MARKER, wf.SOLVENT_REGION) == (PROTEIN, BOX, SOLVENT)
    plain = wf.run(PDB, tmp_path, blender_precision=True, log=lambda line: None, **OPTIONS)
    assert (plain["surface_raw"]["vertices"], plain["surface_raw"]["faces"]) == \
        (summary["surface_raw"]["vertices"], summary["surface_raw"]["faces"])
    assert (plain["surface"]["vertices"], plain["surface"]["faces"]) == \
        (summary["surface"]["vertices"], summary["surface"]["faces"])
    assert (plain["tets"]["vertices"], plain["tets"]["cells"]) == \
        (summary["tets"]["vertices"], summary["tets"]["cells"])
    assert {str(m): c for m, c in plain["tets"]["face_markers"].items()} == summary["tets"]["face_markers"]


@pytest.mark.parametrize("case", ["missing", "malformed"])
def test_a_bad_pdb_fails_clearly_and_leaves_no_result(tmp_path, case):
    pdb = tmp_path / f"{case}.pdb"
    if case == "malformed":
        pdb.write_text("ATOM      1  N   THR A   1      17.047  14.099\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "earlier.txt").write_text("kept")
    r = run_protein(pdb, "--output", out)
    assert r.returncode != 0
    assert "GAMer batch protein-workflow: error: " in r.stderr
    assert (f"{pdb}:1:" if case == "malformed" else f"{pdb}:0:") in r.stderr
    assert "Traceback" not in r.stderr
    assert "outputs in" not in r.stdout
    assert [p.name for p in out.iterdir()] == ["earlier.txt"]
    assert not list(tmp_path.glob(".*partial"))


def test_a_failure_after_files_were_written_leaves_no_result(tmp_path):
    # The tetrahedra plots fail (as on a full disk) after Tetrahedralize and the surface report
    # have written their files into the staging folder.
    inject = tmp_path / "inject.py"
    inject.write_text("import pygamer.tet_report as t\n"
                      "def fail(*args, **kwargs):\n"
                      "    raise OSError('no space left on device (injected)')\n"
                      "t.plot_quality = fail\n")
    out = tmp_path / "out"
    r = run_protein(PDB, "--spacing", 3.0, "--margin", 0.1, "--box-edge-length", 5.0, "--output", out,
                  before=[inject])
    assert r.returncode != 0
    # Tetrahedralize finished: an Info report, or a Warning when the tets miss the asked quality bounds (as
    # at this coarse spacing; docs/tetrahedralization.md, "Quality bounds").
    assert "[6/9] tetrahedralize and export" in r.stdout
    assert "Info: Tetrahedralize: " in r.stdout or "Warning: Tetrahedralize: " in r.stdout
    assert "GAMer batch protein-workflow: error: no space left on device (injected)" in r.stderr
    assert "outputs in" not in r.stdout
    assert not out.exists() and not list(tmp_path.glob(".*partial"))


def test_an_option_outside_its_operator_range_is_refused_not_clamped(tmp_path):
    r = run_protein(PDB, "--spacing", "0.01", "--output", tmp_path / "out")
    assert r.returncode != 0
    assert ("GAMer batch protein-workflow: error: --spacing 0.01 is outside 0.05 to 10 "
            "(the range of import_scene.gamer_molecule.spacing)") in r.stderr
    assert not (tmp_path / "out").exists() and not list(tmp_path.glob(".*partial"))
