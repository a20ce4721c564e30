"""GAMer 2's diffusion-in-a-cube tutorial through pygamer's GAMer 2 layer: cube(5) with its top, bottom
and sides marked 2, 3, 4 through face handles -> makeTetMesh("q1.1/15O10/2ACVY") -> writeDolfin, then a
legacy-dolfin solve (a child process, apart from dolfinx) that uses ds(2), ds(3) and the marker 4."""
import json
import subprocess
import sys

import pytest

import pygamer

TOP, BOTTOM, SIDES = 2, 3, 4


def marked_cube():
    smesh = pygamer.surfacemesh.cube(5)
    for fid in smesh.faceIDs:
        z = [smesh.getVertex([k]).data().position[2] for k in fid.indices()]
        if all(c == 1 for c in z):
            fid.data().marker = TOP
        elif all(c == -1 for c in z):
            fid.data().marker = BOTTOM
        else:
            fid.data().marker = SIDES
    return smesh


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("gamer2_cube")
    smesh = marked_cube()
    tetmesh = pygamer.makeTetMesh([smesh], "q1.1/15O10/2ACVY")
    pygamer.writeDolfin(str(out / "cube.xml"), tetmesh)
    return out / "cube.xml", smesh, tetmesh


def test_face_handles_mark_the_cube_sides(written):
    _, smesh, _ = written
    markers = [f.data().marker for f in smesh.faceIDs]
    counts = {m: markers.count(m) for m in set(markers)}
    assert (smesh.nVertices, smesh.nFaces) == (1538, 3072)
    assert counts == {TOP: 512, BOTTOM: 512, SIDES: 2048}


def test_tetrahedra_keep_the_surface_with_Y(written):
    _, smesh, tetmesh = written
    surface = tetmesh.extractSurface()
    assert surface.nFaces == smesh.nFaces and surface.nVertices == smesh.nVertices   # Y: not split
    assert surface.getVolume() == pytest.approx(8.0, rel=1e-12)
    faces_by_marker = {}
    for f in surface.faceIDs:
        faces_by_marker[f.data().marker] = faces_by_marker.get(f.data().marker, 0) + 1
    assert faces_by_marker == {TOP: 512, BOTTOM: 512, SIDES: 2048}


# u = z solves -laplace(u) = 0 with du/dn = 1 on the top (marker 2), -1 on the bottom (3) and u = z on the
# sides (4); P1 elements hold it exactly, so the error is round-off only when every marker is where it
# belongs. Then the tutorial's problem, du/dt = D laplace(u) + f with an influx on ds(2) and an outflux on
# ds(3), in backward-Euler steps (no-flux sides, so that the test function 1 gives the exact balance:
# the total after n steps is n dt (integral of f + j_in area(2) + j_out area(3))).
DOLFIN_SOLVE = """
import json, sys
from dolfin import *
set_log_level(LogLevel.ERROR)
mesh = Mesh(sys.argv[1])
mf = MeshFunction("size_t", mesh, 2, mesh.domains())
ds = Measure("ds", domain=mesh, subdomain_data=mf)
V = FunctionSpace(mesh, "P", 1)
u, v = TrialFunction(V), TestFunction(V)
exact = Expression("x[2]", degree=1)
bc = DirichletBC(V, exact, mf, 4)
uh = Function(V)
solve(inner(grad(u), grad(v)) * dx == Constant(1.0) * v * ds(2) - Constant(1.0) * v * ds(3) + Constant(0.0) * v * dx, uh, bc)
error = errornorm(exact, uh, "L2")
areas = {m: assemble(Constant(1.0) * ds(m)) for m in (2, 3, 4)}

D, dt, j_in, j_out = 1.0, 0.1, 10.0, -50.0
f = Expression("32 - exp(sqrt(x[0]*x[0] + x[1]*x[1] + x[2]*x[2]))", degree=2)
u_n = Function(V)
a = u * v * dx + dt * D * inner(grad(u), grad(v)) * dx
L = u_n * v * dx + dt * (f * v * dx + j_in * v * ds(2) + j_out * v * ds(3))
u_new = Function(V)
steps = 10
for step in range(steps):
    solve(a == L, u_new)
    u_n.assign(u_new)
balance = steps * dt * (assemble(f * dx(domain=mesh)) + j_in * areas[2] + j_out * areas[3])
print(json.dumps({"error": error, "areas": areas, "volume": assemble(Constant(1.0) * dx(domain=mesh)),
                  "mass": assemble(u_n * dx), "balance": balance}))
"""


def test_legacy_dolfin_solves_with_the_tutorials_boundary_markers(written):
    pytest.importorskip("dolfin")
    xml, _, tetmesh = written
    r = subprocess.run([sys.executable, "-c", DOLFIN_SOLVE, str(xml)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert got["error"] < 1e-8
    assert got["areas"] == {"2": pytest.approx(4.0), "3": pytest.approx(4.0), "4": pytest.approx(16.0)}
    assert got["volume"] == pytest.approx(8.0)
    assert got["mass"] == pytest.approx(got["balance"], rel=1e-8)
