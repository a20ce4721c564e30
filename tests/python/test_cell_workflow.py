"""The cell workflow at a reduced size: docs/examples/cell_workflow.py (plain pygamer + dolfinx) and
the Blender batch job cell-workflow (blendgamer/workflow_cell.py), every output read back by its
real reader (dolfinx for the mesh XDMF, meshio for VTU and the solution's XDMF time steps,
matplotlib for the PNGs) and checked against independent computations.

Input: the t-tubule alone (component 3 of the CRU, 5,220 faces), coarsened harder than the default,
6 time steps."""
import json
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import blender_under_test
import smart_loading

import pygamer

dolfinx = pytest.importorskip("dolfinx", reason="python3-dolfinx is not installed (see .ci/packages.txt)")
meshio = pytest.importorskip("meshio", reason="python3-meshio is not installed")

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
DATA = pathlib.Path(os.environ.get("GAMER_DATA_DIR", SOURCE.parent / "shared" / "data"))
CRU = DATA / "cell_meshes" / "cru_ttubule" / "tt-sr-mit.gamer_proc_1.T-Tub_1.obj"
sys.path.insert(0, str(SOURCE / "docs" / "examples"))
import cell_workflow as cw  # noqa: E402
import reaction_diffusion  # noqa: E402

MESH_OPTIONS = {"coarsen_iterations": 3, "margin": 0.2, "box_edge_factor": 3.0}
SOLVE = {"steps": 6, "snapshot_every": 2}
SNAPSHOT_TIMES = [200.0, 400.0, 600.0]     # steps 2, 4, 6 of the default dt = 100 us

pytestmark = pytest.mark.skipif(not CRU.exists(), reason=f"test data {CRU} not found (GAMER_DATA_DIR)")


@pytest.fixture(scope="module")
def tubule(tmp_path_factory):
    """The CRU's t-tubule as its own file (the smallest of the four components)."""
    path = tmp_path_factory.mktemp("input") / "ttubule.off"
    pygamer.split_components(pygamer.read(CRU))[-1].write(path)
    return path


@pytest.fixture(scope="module")
def plain(tubule, tmp_path_factory):
    out = tmp_path_factory.mktemp("plain")
    cw.run(tubule, out, solve=SOLVE, log=lambda line: None, **MESH_OPTIONS)
    return out


def _blender(*args, timeout=900):
    env = dict(os.environ)
    build = os.environ.get("GAMER_BUILD_DIR")
    if build:
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(pathlib.Path(build) / "python"),
                                                          env.get("PYTHONPATH")]))
    return blender_under_test.run_batch("cell-workflow", *args, timeout=timeout, env=env)


def _flags(options):
    return [x for k, v in options.items() for x in (f"--{k.replace('_', '-')}", str(v))]


@pytest.fixture(scope="module")
def batch(tubule, tmp_path_factory):
    out = tmp_path_factory.mktemp("batch")
    r = _blender(tubule, "--output", out, *_flags(MESH_OPTIONS), *_flags(SOLVE))
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert f"GAMer batch cell-workflow: outputs in {out}" in r.stdout
    return out


@pytest.fixture(scope="module", params=["plain", pytest.param("batch", marks=pytest.mark.blender)])
def run(request):
    """(output folder, summary) of either version: every check below runs on both."""
    out = request.getfixturevalue(request.param)
    return out, json.loads((out / "summary.json").read_text())


def triangle_areas(V, F):
    return np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1) / 2


def tet_volumes(P, T):
    a, b, c, d = (P[T[:, i]] for i in range(4))
    return np.abs(np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a))) / 6


def read_faces(out):
    """(points, triangles, markers) of the marked boundary faces (meshio reading the _faces.vtu)."""
    m = meshio.read(out / "ttubule_cytosol_faces.vtu")
    tris = np.concatenate([c.data for c in m.cells if c.type == "triangle"])
    key = next(k for k in m.cell_data if "marker" in k.lower())
    markers = np.concatenate([d for c, d in zip(m.cells, m.cell_data[key]) if c.type == "triangle"]).ravel()
    return m.points, tris, markers


def conditioned(out):
    s = pygamer.read(out / "ttubule_conditioned.ply")
    return s.vertices, s.faces


def test_every_output_exists(run):
    out, summary = run
    names = ["ttubule_conditioned.ply", "ttubule_cytosol.xdmf", "ttubule_cytosol.h5", "ttubule_cytosol.vtu",
             "ttubule_cytosol_faces.vtu", "ttubule_cytosol.xml", "ttubule_cytosol.msh",
             "ttubule_cytosol_curvature.xml", "ttubule_cytosol_curvature.xdmf", "solution.xdmf",
             "solution.h5", "balance.json", "summary.json", "total_amount.png"]
    names += [f"u_membrane_t{t:06.0f}us.png" for t in SNAPSHOT_TIMES]
    missing = [n for n in names if not (out / n).is_file() or (out / n).stat().st_size == 0]
    assert not missing
    assert sorted(pathlib.Path(p).name for p in summary["solve"]["pngs"]) == sorted(
        n for n in names if n.endswith(".png"))


def test_mesh_xdmf_is_read_by_dolfinx_with_the_two_markers_on_the_right_faces(run):
    out, summary = run
    domain, facets = reaction_diffusion.read_mesh(out / "ttubule_cytosol.xdmf")
    assert domain.topology.index_map(3).size_local == summary["tets"]["cells"]
    assert domain.geometry.x.shape[0] == summary["tets"]["vertices"]
    values, counts = np.unique(facets.values, return_counts=True)
    assert values.tolist() == [cw.BOX_MARKER, cw.TUBULE_MARKER]
    V, F = conditioned(out)
    # TetGen keeps the input surface (Y): the membrane facets are the conditioned surface's faces.
    assert counts[1] == len(F)
    P, tris, markers = read_faces(out)
    # ... with the very same (double) coordinates: TetGen's output starts with the input vertices.
    surface_points = set(map(tuple, V))
    assert all(tuple(p) in surface_points for p in P[tris[markers == cw.TUBULE_MARKER]].reshape(-1, 3))
    # Box faces: all three corners on one of the six planes of the box.
    box = P[tris[markers == cw.BOX_MARKER]]
    lo, hi = box.reshape(-1, 3).min(0), box.reshape(-1, 3).max(0)
    on_plane = (np.isclose(box, lo, rtol=0, atol=1e-9 * np.ptp(box)).all(axis=1)
                | np.isclose(box, hi, rtol=0, atol=1e-9 * np.ptp(box)).all(axis=1))
    assert on_plane.any(axis=1).all()
    assert len(box) == counts[0]


def test_membrane_area_is_the_conditioned_surface_area(run):
    out, summary = run
    V, F = conditioned(out)
    area = triangle_areas(V, F).sum()
    assert summary["solve"]["membrane_area"] == pytest.approx(area, rel=1e-9)
    P, tris, markers = read_faces(out)
    assert triangle_areas(P, tris[markers == cw.TUBULE_MARKER]).sum() == pytest.approx(area, rel=1e-9)


def test_cytosol_volume_is_box_minus_organelle(run):
    out, summary = run
    vtu = meshio.read(out / "ttubule_cytosol.vtu")
    T = np.concatenate([c.data for c in vtu.cells if c.type == "tetra"])
    assert len(vtu.points) == summary["tets"]["vertices"] and len(T) == summary["tets"]["cells"]
    P, tris, markers = read_faces(out)
    corners = P[np.unique(tris[markers == cw.BOX_MARKER])]
    box_volume = np.prod(corners.max(0) - corners.min(0))
    V, F = conditioned(out)
    organelle = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6
    assert organelle > 0   # outward
    assert tet_volumes(vtu.points, T).sum() == pytest.approx(box_volume - organelle, rel=1e-9)


def test_smart_loads_the_mesh_markers_and_the_membrane_curvature(run):
    """SMART's ParentMesh calls on the DOLFIN XML and both curvature files (smart_loading)."""
    out, _ = run
    stem = out / "ttubule_cytosol"
    curvature_files = [f"{stem}_curvature.xml", f"{stem}_curvature.xdmf"]
    got = smart_loading.read_like_smart(f"{stem}.xml", cw.TUBULE_MARKER, curvature_files)
    vtu = meshio.read(f"{stem}.vtu")                     # the mesh's own measures, from another file
    T = np.concatenate([c.data for c in vtu.cells if c.type == "tetra"])
    cells = np.concatenate([d for c, d in zip(vtu.cells, vtu.cell_data["cell_markers"]) if c.type == "tetra"])
    assert got["volumes"] == pytest.approx(smart_loading.tet_volumes(vtu.points, T, cells), rel=1e-10)
    assert set(got["volumes"]) == {cw.CYTOSOL_REGION}
    P, tris, markers = read_faces(out)
    assert got["areas"] == pytest.approx(smart_loading.face_areas(P, tris, markers), rel=1e-10)
    V, F = conditioned(out)
    assert got["areas"][cw.TUBULE_MARKER] == pytest.approx(triangle_areas(V, F).sum(), rel=1e-9)

    # The curvature on the t-tubule membrane is the conditioned surface's MDSB mean curvature; 0 inside.
    xml, xdmf = (np.array(got[f]) for f in curvature_files)
    np.testing.assert_array_equal(xml, xdmf)
    points = np.array(got["points"])
    membrane = np.array(got["membrane"])
    rows = smart_loading.rows_of(points[membrane], V)
    assert len(membrane) == len(V)
    np.testing.assert_allclose(xml[membrane], pygamer.curvature(pygamer.read(out / "ttubule_conditioned.ply"))
                               ["mean"][rows], rtol=1e-9, atol=1e-12)
    assert np.median(xml[membrane]) > 0               # a tube wound outward: curved like a cylinder, +1/(2r)
    on_surface = {tuple(p) for p in P[np.unique(tris)].tolist()}
    inside = [i for i, p in enumerate(points.tolist()) if tuple(p) not in on_surface]
    assert inside and (xml[inside] == 0).all()


def test_export_curvature_is_checked_before_meshing(tubule):
    with pytest.raises(cw.WorkflowError, match=r"export_curvature must be one of none, mdsb, jet, got 'median'"):
        cw.mesh_part(tubule, "unused", export_curvature="median")


def test_balance_and_total_amount_toward_the_steady_value(run):
    out, summary = run
    b = json.loads((out / "balance.json").read_text())
    assert len(b["balance_residuals"]) == SOLVE["steps"]
    assert max(b["balance_residuals"]) < 1e-6
    M, A = np.asarray(b["amounts"]), b["membrane_area"]
    steady = b["J_in"] * A * b["tau"]
    assert M[0] == 0 and (np.diff(M) > 0).all() and (M < steady).all()
    assert (np.diff(steady - M) < 0).all()
    # Testing the scheme with v = 1: M_n = (M_{n-1} + dt J A) / (1 + dt / tau).
    expected = 0.0
    for n in range(1, len(M)):
        expected = (expected + b["dt"] * b["J_in"] * A) / (1 + b["dt"] / b["tau"])
        assert M[n] == pytest.approx(expected, rel=1e-9)
    assert b == {k: summary["solve"][k] for k in b}


def test_solution_time_steps_read_by_meshio_integrate_to_the_amounts(run):
    out, summary = run
    # dolfinx 0.5 reads meshes and tags from XDMF but not functions: it reads the solution's mesh,
    # meshio's TimeSeriesReader the time steps.
    from mpi4py import MPI
    with dolfinx.io.XDMFFile(MPI.COMM_WORLD, str(out / "solution.xdmf"), "r") as xdmf:
        assert xdmf.read_mesh(name="mesh").topology.index_map(3).size_local == summary["tets"]["cells"]
    amounts = dict(zip(summary["solve"]["times"], summary["solve"]["amounts"]))
    with meshio.xdmf.TimeSeriesReader(str(out / "solution.xdmf")) as reader:
        points, cells = reader.read_points_cells()
        T = np.concatenate([c.data for c in cells if c.type == "tetra"])
        vol = tet_volumes(points, T)
        times = []
        for k in range(reader.num_steps):
            t, point_data, _ = reader.read_data(k)
            u = np.asarray(point_data["u"]).ravel()
            times.append(t)
            # P1: the integral over a tetrahedron is its volume times the mean of its 4 values.
            assert (vol * u[T].mean(axis=1)).sum() == pytest.approx(amounts[t], rel=1e-9, abs=1e-9)
    assert times == [0.0] + SNAPSHOT_TIMES


def test_pngs_are_real_images(run):
    out, summary = run
    import matplotlib.image
    for path in summary["solve"]["pngs"]:
        assert pathlib.Path(path).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        img = matplotlib.image.imread(path)
        assert img.shape[0] > 100 and img.shape[1] > 100
        assert img[..., :3].std() > 0.05   # not a blank canvas


@pytest.mark.blender
def test_batch_and_plain_versions_agree(plain, batch):
    a = json.loads((plain / "summary.json").read_text())
    b = json.loads((batch / "summary.json").read_text())
    # Blender stores float32 coordinates, so the same operations give the same counts on the
    # surface and the same membrane area to float32 precision; TetGen's Steiner points may differ.
    Va, Fa = conditioned(plain)
    Vb, Fb = conditioned(batch)
    assert len(Va) == len(Vb) and len(Fa) == len(Fb)
    assert a["solve"]["membrane_area"] == pytest.approx(b["solve"]["membrane_area"], rel=1e-5)
    assert a["tets"]["face_markers"] == b["tets"]["face_markers"]


def test_repair_reports_what_it_did_and_nothing_to_do(tubule):
    clean = pygamer.read(tubule)
    _, record = cw.repair(clean.copy(), min_component_faces=20, max_hole_edges=1000)
    assert {record[k] for k in ("tiny_components", "orientation", "holes", "intersections")} == {"nothing to do"}
    # Damage it: inside out, a small hole (one vertex's faces removed), a speck of 4 faces.
    V, F = clean.vertices, clean.faces[:, ::-1]
    F = F[~(F == 0).any(axis=1)]
    hole_faces = len(clean.faces) - len(F)
    speck = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float) + V.max(0) + 50
    tet = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]) + len(V)
    damaged = pygamer.SurfaceMesh.from_arrays(np.vstack([V, speck]), np.vstack([F, tet]))
    repaired, record = cw.repair(damaged, min_component_faces=20, max_hole_edges=1000)
    assert record["tiny_components"] == "dropped 1 of 2 components with fewer than 20 faces (4 faces)"
    assert record["holes"].startswith("filled 1 of 1 holes")
    assert "turned 1 components outward" in record["orientation"]
    t = repaired.topology()
    assert t["closed"] and t["consistently_oriented"] and t["components"] == 1
    assert cw.signed_volume(repaired.vertices, repaired.faces) > 0
    assert repaired.n_faces >= len(F) + hole_faces - 2   # the hole is closed again


def test_a_clean_surface_needs_no_clean_up_of_folds(run):
    out, s = run
    if "conditioning" in s:   # the plain version's record
        assert s["conditioning"]["folds"] == "nothing to do"
    else:                     # the batch job's
        assert s["topology"]["folds"] == {"faces_below": 0}


def test_faces_left_at_folds_are_cut_out_and_smoothed():
    # single-TT has pleats but no intersection, so the repair step leaves it as it is, and the
    # smoothings leave a face below 15 degrees at a pleat (condition up to clean_folds).
    o = cw.MESH_DEFAULTS
    mesh, _ = cw.repair(pygamer.read(DATA / "cell_meshes" / "cru_ttubule" / "single-TT.off"),
                        o["min_component_faces"], o["max_hole_edges"])
    cw.gamer_sequence(mesh, o["smooth_iterations"], o["coarsen_rate"], o["coarsen_iterations"])
    volume = cw.signed_volume(mesh.vertices, mesh.faces)
    folds = cw.clean_folds(mesh)
    m = re.fullmatch(r"(\d+) faces? below 15 deg: cut out the pleats \(pleat faces (\d+) -> (\d+); \d+ faces "
                     r"removed, \d+ added\), smoothed 3 times; min angle ([\d.]+) -> ([\d.]+) deg, 0 faces below "
                     r"15 deg left", folds)
    assert m, folds
    assert int(m.group(1)) > 0 and int(m.group(3)) < int(m.group(2))
    assert float(m.group(4)) < 15 <= float(m.group(5)) == pytest.approx(cw.min_angle(mesh), abs=0.05)
    assert cw.faces_below(mesh, 15) == 0
    t = mesh.topology()
    assert t["closed"] and t["manifold"] and t["consistently_oriented"]
    assert len(pygamer.self_intersections(mesh)) == 0
    assert cw.signed_volume(mesh.vertices, mesh.faces) == pytest.approx(volume, rel=1e-3)


def test_folds_whose_cut_cannot_be_refilled_are_left_as_they_are():
    # A flat tetrahedron: its thin face (6.1 degrees) is at a pleat, and so is every other face, so the
    # cut would leave no face and the repair refuses it.
    V = np.array([[0, 0, 0], [1, 0, 0], [0.5, 0.2, 0], [0.5, 0.05, 0.02]], dtype=float)
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    mesh = pygamer.SurfaceMesh.from_arrays(V, F)
    assert cw.clean_folds(mesh) == ("1 face below 15 deg, not cleaned up: repair_self_intersections: the repair "
                                    "would leave no face: the whole surface is tangled; the mesh is unchanged")
    assert np.array_equal(mesh.vertices, V) and np.array_equal(mesh.faces, F)


@pytest.fixture(scope="module")
def tangled(tubule, tmp_path_factory):
    """The t-tubule with one vertex pushed along its inward normal half again as far as the tube's
    opposite wall (found as the vertex facing it nearest to that line): its faces then pierce the
    wall, so the surface intersects itself, as EM segmentations often do. (path, intersecting pairs)"""
    mesh = pygamer.read(tubule)
    V, F = mesh.vertices.copy(), mesh.faces
    face_normals = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    normals = np.zeros_like(V)
    for k in range(3):
        np.add.at(normals, F[:, k], face_normals)
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    inward = -normals[0]
    d = V - V[0]
    along = d @ inward
    off_line = np.linalg.norm(d - along[:, None] * inward, axis=1)
    facing = np.flatnonzero((along > 0) & (normals @ inward > 0))
    wall = facing[np.argmin(off_line[facing])]
    V[0] += 1.5 * along[wall] * inward
    pierced = pygamer.SurfaceMesh.from_arrays(V, F)
    pairs = pygamer.self_intersections(pierced)
    assert len(pairs) > 0
    path = tmp_path_factory.mktemp("tangled") / "tangled.off"
    pierced.write(path)
    return path, pairs


@pytest.mark.blender
def test_a_surface_that_intersects_itself_is_repaired_before_conditioning(tangled, batch, tmp_path):
    path, pairs = tangled
    summary = cw.mesh_part(path, tmp_path / "plain", log=lambda line: None, **MESH_OPTIONS)
    assert summary["repair"]["intersections"].startswith(f"cut out {len(pairs)} intersecting pairs (")
    r = _blender(path, "--output", tmp_path / "batch", *_flags(MESH_OPTIONS), "--steps", "1",
                 "--snapshot-every", "1")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    b = json.loads((tmp_path / "batch" / "summary.json").read_text())
    # Quality Check counts faces: every face of a pair, once.
    assert b["topology"]["intersecting_faces"] == {"before": len(np.unique(pairs)), "after_repair": 0}
    for out, s in ((tmp_path / "plain", summary), (tmp_path / "batch", b)):
        conditioned = pygamer.read(out / "tangled_conditioned.ply")
        assert len(pygamer.self_intersections(conditioned)) == 0
        assert conditioned.topology()["closed"]
        assert s["tets"]["cells"] > 0
        assert {int(k) for k in s["tets"]["face_markers"]} == {cw.BOX_MARKER, cw.TUBULE_MARKER}
    # The clean t-tubule goes through untouched: Quality Check finds nothing, no repair runs.
    assert json.loads((batch / "summary.json").read_text())["topology"]["intersecting_faces"] == {"before": 0}


@pytest.mark.blender
def test_intersections_left_after_the_repair_are_a_clear_error(tmp_path):
    # One round of repair is not enough for the tangles of d001 (the default's eight are).
    d001 = DATA / "cell_meshes" / "d001_dendrite.obj"
    mesh = pygamer.read(d001)
    with pytest.raises(cw.WorkflowError, match=r"the surface still intersects itself after "
                       r"repair_self_intersections \(1 iterations\): (\d+) pairs of faces, faces \d+, ") as e:
        cw.repair(mesh, min_component_faces=20, max_hole_edges=1000, repair_iterations=1)
    left = int(re.search(r"(\d+) pairs of faces", str(e.value)).group(1))
    assert left == len(pygamer.self_intersections(mesh)) > 0   # counted again on what the repair left
    r = _blender(d001, "--output", tmp_path / "batch", "--repair-iterations", "1", timeout=300)
    assert r.returncode != 0
    assert "cell-workflow: error: 'd001_dendrite' still intersects itself after Repair Self-Intersections: " in r.stderr
    assert not (tmp_path / "batch" / "summary.json").exists()


@pytest.mark.blender
def test_open_surface_is_a_clear_error(tubule, tmp_path):
    mesh = pygamer.read(tubule)
    V, F = mesh.vertices, mesh.faces
    top = V[F].mean(axis=1)[:, 2] > np.percentile(V[:, 2], 90)    # cut off the top cap
    path = tmp_path / "open.off"
    pygamer.SurfaceMesh.from_arrays(V, F[~top]).write(path)
    with pytest.raises(cw.WorkflowError, match=r"the surface is not closed: \d+ boundary edges in 1 open "
                       r"loops left after hole filling \(max_hole_edges 10\): \d+ edges \(too large\) "
                       r"through vertices \d+"):
        cw.run(path, tmp_path / "out", log=lambda line: None, max_hole_edges=10)
    cli = subprocess.run([sys.executable, str(SOURCE / "docs" / "examples" / "cell_workflow.py"), str(path),
                          "--output", str(tmp_path / "cli"), "--max-hole-edges", "10"],
                         capture_output=True, text=True, timeout=300)
    assert cli.returncode == 1
    assert cli.stderr.startswith("cell workflow: error: the surface is not closed: ")
    r = _blender(path, "--output", tmp_path / "batch", "--max-hole-edges", "10", timeout=300)
    assert r.returncode != 0
    assert "cell-workflow: error: 'open' is not a closed manifold surface after Fill Holes: " in r.stderr
    assert not (tmp_path / "batch" / "summary.json").exists()


def test_non_manifold_surface_is_a_clear_error():
    # Three triangles on the edge (0, 1).
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    mesh = pygamer.SurfaceMesh.from_arrays(V, np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]]))
    with pytest.raises(cw.WorkflowError, match=r"the surface is not manifold: non-manifold edges \(0, 1\), non-manifold vertices none; "):
        cw.repair(mesh, min_component_faces=1, max_hole_edges=1000)


def test_missing_tubule_component_is_a_clear_error(tubule):
    with pytest.raises(cw.WorkflowError, match=r"tubule component 4 does not exist: the surface has 1 "
                       r"components \(0 = largest, 0 = smallest\)"):
        cw.mark_organelles(pygamer.read(tubule), 4)
    with pytest.raises(TypeError, match="unknown mesh options \\['smoothing'\\]"):
        cw.mesh_part(tubule, "unused", smoothing=3)


def test_balance_failure_stops_the_workflow(plain, tmp_path, monkeypatch):
    real = reaction_diffusion.solve

    def off_balance(*args, **kwargs):
        result, u = real(*args, **kwargs)
        result["balance_residuals"][1] = 1e-3
        return result, u
    monkeypatch.setattr(reaction_diffusion, "solve", off_balance)
    with pytest.raises(cw.WorkflowError, match=r"balance .* fails at steps 2 \(residual 1.00e-03\): "
                       r"tolerance 1e-06"):
        cw.simulate(plain / "ttubule_cytosol.xdmf", tmp_path, log=lambda line: None, steps=2)


@pytest.mark.blender
def test_batch_without_the_examples_folder_is_a_clear_error(tubule, tmp_path):
    r = _blender(tubule, "--output", tmp_path / "out", "--examples", tmp_path / "nowhere", timeout=300)
    assert r.returncode != 0
    assert f"{tmp_path / 'nowhere' / 'cell_workflow.py'} not found: run from a source checkout" in r.stderr
