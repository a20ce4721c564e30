"""Surfaces with slivers for the coarsening tests (numpy only, so the Blender tests import it too)."""
import numpy as np

from tet_meshes import icosphere


def needle_sphere(level=3, every=9, fraction=0.85):
    """Unit icosphere in which every `every`-th vertex (no two of them neighbours) was pulled
    `fraction` of the way towards its lowest-numbered neighbour, then back onto the sphere: faces
    with angles of a few degrees, far apart. Returns V (n, 3) float64, F (m, 3) int32."""
    sphere = icosphere((0.0, 0.0, 0.0), 1.0, level)
    V, F = sphere["V"].copy(), sphere["F"]
    neighbours = {}
    for f in F:
        for i in range(3):
            neighbours.setdefault(int(f[i]), set()).add(int(f[(i + 1) % 3]))
    moved = set()
    for v in range(0, len(V), every):
        n = min(neighbours[v])
        if v in moved or n in moved:
            continue
        p = V[v] + fraction * (V[n] - V[v])
        V[v] = p / np.linalg.norm(p)
        moved |= {v, n}
    return V, F
