"""SMART itself (fenics-smart 2.3 in the build's `smart` venv, .ci/requirements.txt) runs a model on a
mesh this project made: docs/examples/smart_model.py, whose membrane species starts at the curvature
GAMer wrote next to the mesh. Checked against the geometry and the time stepping, not SMART's output."""
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import pygamer
from smart_loading import face_areas

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SMART_PYTHON = pathlib.Path(os.environ.get("GAMER_BUILD_DIR", SOURCE / "build")) / "venv" / "smart" / "bin" / "python"
EXAMPLE = SOURCE / "docs" / "examples" / "smart_model.py"
R = 2.0                                  # sphere radius: curvature 1/R
CYTOSOL, ORGANELLE, BOX_FACES, MEMBRANE = 1, 2, 10, 12
MOLECULES_PER_UM_UM3 = 602.214076        # 1 uM in 1 um^3: 1e-6 mol/L x 1e-15 L x N_A

pytestmark = pytest.mark.skipif(not SMART_PYTHON.exists(), reason=f"{SMART_PYTHON} missing (run .ci/setup)")


@pytest.fixture(scope="module")
def cell(tmp_path_factory):
    sphere = pygamer.gamer2.sphere(3).mesh
    pygamer.scale(sphere, R)
    sphere.set_markers(np.full(sphere.n_faces, MEMBRANE, np.int32))
    sphere.domain_marker = ORGANELLE
    box = pygamer.enclosing_box([sphere], 0.5 * R, relative=False, edge_length=0.5 * R, marker=BOX_FACES)
    box.domain_marker = CYTOSOL
    tets, _ = pygamer.tetrahedralize([box, sphere])
    stem = tmp_path_factory.mktemp("smart") / "cell"
    kh = pygamer.boundary_vertex_curvature(tets, [box, sphere])
    pygamer.write_tet(tets, stem, formats=("dolfin_xml", "xdmf"), point_data={"curvature": kh})
    return tets, stem


def smart(stem, curvature, k, dt, steps):
    r = subprocess.run([str(SMART_PYTHON), str(EXAMPLE), f"{stem}.xml", str(curvature), "--cytosol", str(CYTOSOL),
                        "--membrane", str(MEMBRANE), "--k", str(k), "--dt", str(dt), "--steps", str(steps)],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-4000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_smart_runs_a_model_on_our_mesh_and_curvature(cell):
    tets, stem = cell
    k, dt, steps = 2.0, 0.05, 3
    got = smart(stem, f"{stem}_curvature.xdmf", k, dt, steps)
    area = face_areas(tets.vertices, tets.faces, tets.face_markers)[MEMBRANE]
    assert got["membrane_area"] == pytest.approx(area, rel=1e-10)     # SMART's membrane is our marked faces
    R_total, A_total = np.array(got["R"]), np.array(got["A"])
    assert R_total[0] == pytest.approx(area / R, rel=0.02)            # R(0) = curvature: 1/R everywhere on it
    n = np.arange(steps + 1)
    np.testing.assert_allclose(R_total, R_total[0] * (1 + k * dt) ** -n, rtol=1e-6)   # backward Euler
    released = (R_total[0] - R_total) / MOLECULES_PER_UM_UM3
    np.testing.assert_allclose(A_total[1:], released[1:], rtol=1e-3)  # every molecule lost is in A
    assert got["t"] == pytest.approx(list(n * dt))


def test_smart_reads_the_xml_curvature_the_same(cell):
    tets, stem = cell
    xdmf = smart(stem, f"{stem}_curvature.xdmf", 1.0, 0.05, 1)
    xml = smart(stem, f"{stem}_curvature.xml", 1.0, 0.05, 1)
    assert xml["R"] == pytest.approx(xdmf["R"], rel=1e-12)
