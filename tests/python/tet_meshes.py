"""Closed test surfaces with known volumes for the tetrahedralization tests (numpy only)."""
import numpy as np


def box(lo, hi, marker=1):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    V = np.array([[hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2]]
                  for i in range(8)])
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    F = np.array([t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))], dtype=np.int32)
    return {"V": V, "F": F, "markers": np.full(len(F), marker, np.int32)}


def icosphere(center, radius, level, marker=1):
    t = (1 + 5 ** 0.5) / 2
    V = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    V = [np.array(v, float) / np.linalg.norm(v) for v in V]
    F = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
         (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(level):
        mid = {}

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                v = V[a] + V[b]
                V.append(v / np.linalg.norm(v))
                mid[key] = len(V) - 1
            return mid[key]
        G = []
        for a, b, c in F:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            G += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        F = G
    V = np.asarray(center, float) + radius * np.array(V)
    F = np.array(F, dtype=np.int32)
    return {"V": V, "F": F, "markers": np.full(len(F), marker, np.int32)}


def surface_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def tet_volumes(V, T):
    a, b, c, d = (V[T[:, k]] for k in range(4))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6.0


def coord_key(V, idx):
    """Order-independent key of a simplex given by vertex indices: its sorted vertex coordinates."""
    return tuple(sorted(tuple(float(x) for x in V[i]) for i in idx))


def nested_mesh(core):
    """Box [-2,2]^3 (marker 1, face marker 10; one face unmarked) around a sphere (marker 2, face marker 20)."""
    b = box((-2, -2, -2), (2, 2, 2), 10)
    b["markers"][3] = 0
    s = icosphere((0.1, 0, 0), 1.0, 1, 20)
    s["markers"][:5] = 21
    return core.tetrahedralize([dict(b, marker=1), dict(s, marker=2)]), b, s


def cube_grid_tets(n, size=1.0):
    """The cube [0, size]^3 as n^3 small cubes of 6 tetrahedra each (Kuhn's split along the main
    diagonal of each small cube), all positively oriented: (V (n+1)^3 x 3, T 6 n^3 x 4)."""
    k = np.arange(n + 1)
    x, y, z = np.meshgrid(k, k, k, indexing="ij")
    V = np.column_stack([x.ravel(), y.ravel(), z.ravel()]).astype(np.float64) * (size / n)
    index = np.arange((n + 1) ** 3).reshape(n + 1, n + 1, n + 1)
    origin = index[:-1, :-1, :-1].ravel()
    step = np.array([(n + 1) ** 2, n + 1, 1])          # index offset of one step along x, y, z
    tets = []
    for axes in ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)):
        a = origin
        b = a + step[axes[0]]
        c = b + step[axes[1]]
        tets.append(np.column_stack([a, b, c, c + step[axes[2]]]))
    T = np.concatenate(tets)
    negative = tet_volumes(V, T) < 0
    T[negative, 0], T[negative, 1] = T[negative, 1], T[negative, 0]
    return V, T
