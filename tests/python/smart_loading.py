"""SMART's loading calls, run in a child process (legacy dolfin and dolfinx are never imported into one
process), and the mesh's own volumes and areas to check them against. Shared by the tests of SMART's
inputs (test_smart_inputs.py) and of the cell workflow's SMART files (test_cell_workflow.py)."""
import json
import subprocess
import sys

import numpy as np

# SMART's ParentMesh: dolfin.Mesh(xml), MeshFunction("size_t", mesh, d, mesh.domains()) for d = 3, 2;
# a curvature file as ParentMesh loads it: .xml by MeshFunction("double", mesh, file), .xdmf by
# XDMFFile.read into MeshFunction("double", mesh, 0). Volumes and areas by assemble, as SMART measures them.
SMART_READER = """
import json, sys
import numpy as np
import dolfin as d
mesh = d.Mesh(sys.argv[1])
cells = d.MeshFunction("size_t", mesh, 3, mesh.domains())
facets = d.MeshFunction("size_t", mesh, 2, mesh.domains())
one = d.Constant(1.0)
dx = d.Measure("dx", domain=mesh, subdomain_data=cells)
ds = d.Measure("ds", domain=mesh, subdomain_data=facets)
dS = d.Measure("dS", domain=mesh, subdomain_data=facets)
out = {"volumes": {int(m): d.assemble(one * dx(int(m))) for m in np.unique(cells.array())},
       "areas": {int(m): d.assemble(one * ds(int(m))) + d.assemble(one * dS(int(m)))
                 for m in np.unique(facets.array()) if 0 < m < 2 ** 63},   # unmarked: 0 or size_t max
       "points": mesh.coordinates().tolist()}
mesh.init(2, 0)
f2v = mesh.topology()(2, 0)
out["membrane"] = sorted({int(v) for f in np.flatnonzero(facets.array() == int(sys.argv[2])) for v in f2v(f)})
for path in sys.argv[3:]:
    if path.endswith(".xdmf"):
        mf = d.MeshFunction("double", mesh, 0)
        with d.XDMFFile(path) as f:
            f.read(mf)
    else:
        mf = d.MeshFunction("double", mesh, path)
    out[path] = mf.array().tolist()
print(json.dumps(out))
"""


def read_like_smart(xml, membrane_marker, curvature_files=()):
    """Run SMART_READER on a DOLFIN XML mesh: {"volumes": {marker: volume}, "areas": {marker: area},
    "points": dolfin's coordinates, "membrane": dolfin's vertices on the membrane facets, and for each
    curvature file its vertex function as a list}."""
    r = subprocess.run([sys.executable, "-c", SMART_READER, str(xml), str(membrane_marker),
                        *map(str, curvature_files)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout.strip().splitlines()[-1])
    got["volumes"] = {int(k): v for k, v in got["volumes"].items()}
    got["areas"] = {int(k): v for k, v in got["areas"].items()}
    return got


def tet_volumes(V, T, markers):
    a, b, c, e = (V[T[:, i]] for i in range(4))
    vol = abs(np.einsum("ij,ij->i", b - a, np.cross(c - a, e - a))) / 6
    return {int(m): vol[markers == m].sum() for m in np.unique(markers)}


def face_areas(V, F, markers):
    a, b, c = (V[F[:, i]] for i in range(3))
    area = np.linalg.norm(np.cross(b - a, c - a), axis=1) / 2
    return {int(m): area[markers == m].sum() for m in np.unique(markers)}


def rows_of(points, V):
    """Row of V holding each point (coordinates compared exactly); asserts that every point is there."""
    order = {tuple(p): i for i, p in enumerate(V.tolist())}
    rows = np.array([order.get(tuple(p), -1) for p in points.tolist()])
    assert (rows >= 0).all(), "a point is not a vertex"
    return rows
