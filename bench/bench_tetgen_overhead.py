"""Benchmark: pygamer.tetrahedralize end to end against the `tetgen` command on the same .poly (issue 21).

    PYTHONPATH=build/python python3 bench/bench_tetgen_overhead.py sphere [--faces 100000] [--repeats 3]
    PYTHONPATH=build/python python3 bench/bench_tetgen_overhead.py protein PDB [--spacing 0.5] [--repeats 3]

Target: ours / tetgen <= 1.10 with Keep Input Surface (Y). "sphere" is an octahedron subdivided to 8 * 4^k
triangles (the k nearest --faces; 131,072 for 100000) and projected, one region; "protein" is the protein workflow's conditioned
surface (docs/examples/protein_workflow.py's steps) as a hole in its enclosing box. The PLC pygamer builds
(welded vertices, one facet per triangle with its marker, the region and hole points pygamer finds) is
written as a .poly and `tetgen -<the same switches>` runs on it; the two runs alternate, --repeats times.
Ours is the wall time of pygamer.tetrahedralize (checks, region points, TetGen in its child, transfer,
vertex markers, bounds check, the TetMesh); theirs is the wall time of the command (reading the .poly and
writing .node/.ele/.face included). Each line gives the load average and the UTC time it was taken at.
"""
import argparse
import datetime
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import pygamer

SOURCE = pathlib.Path(__file__).resolve().parents[1]


def sphere(faces):
    """A closed sphere of about `faces` triangles: an octahedron subdivided and projected (so the triangles
    are of similar size), radius 1, unmarked."""
    level = max(0, int(round(np.log(faces / 8) / np.log(4))))
    n = 2 ** level
    V, index = [], {}

    def vid(p):
        key = tuple(np.round(p, 12))
        if key not in index:
            index[key] = len(V)
            V.append(np.asarray(p) / np.linalg.norm(p))
        return index[key]
    F = []
    for sx in (1, -1):
        for sy in (1, -1):
            for sz in (1, -1):
                a, b, c = np.array([sx, 0, 0.]), np.array([0, sy, 0.]), np.array([0, 0, sz])
                if sx * sy * sz < 0:
                    b, c = c, b
                def p(u, v, a=a, b=b, c=c):
                    return a + (b - a) * u / n + (c - a) * v / n
                for i in range(n):
                    for j in range(n - i):
                        F.append((vid(p(i, j)), vid(p(i + 1, j)), vid(p(i, j + 1))))
                        if i + j < n - 1:
                            F.append((vid(p(i + 1, j)), vid(p(i + 1, j + 1)), vid(p(i, j + 1))))
    return [pygamer.SurfaceMesh.from_arrays(np.array(V), np.array(F, dtype=np.int64))]


def protein(pdb, spacing):
    sys.path.insert(0, str(SOURCE / "docs" / "examples"))
    import protein_workflow as pw
    prot, _ = pygamer.molecular_surface(pdb, "ses", spacing=spacing, keep_cavities=False, marker=pw.PROTEIN_MARKER)
    for step in (lambda m: pygamer.smooth_surface(m, iterations=10), lambda m: pygamer.coarsen_dense(m, iterations=2),
                 lambda m: pygamer.smooth_surface(m, iterations=10), pygamer.normal_smooth):
        step(prot)
    box = pygamer.enclosing_box([prot], margin=0.5, relative=True, marker=pw.BOX_MARKER, edge_length=0.0)
    box.domain_marker, prot.is_hole = pw.SOLVENT_REGION, True
    return [prot, box]


def write_poly(path, surfaces, stats):
    """The PLC of tetrahedralize as a .poly: vertices welded by equal coordinates in input order, each face
    once (first marker), the region and hole points tetrahedralize found (stats)."""
    V = np.concatenate([s.vertices for s in surfaces])
    F = np.concatenate([s.faces + off for s, off in zip(surfaces, np.cumsum([0] + [s.n_vertices for s in surfaces]))])
    M = np.concatenate([s.markers for s in surfaces])
    _, first, inverse = np.unique(V, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)                     # welded vertices in order of first appearance
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    W, F = V[first[order]], rank[inverse.ravel()][F]
    _, keep = np.unique(np.sort(F, axis=1), axis=0, return_index=True)
    keep.sort()
    F, M = F[keep], M[keep]
    regions = [(p, s.domain_marker) for p, s in zip(stats["region_points"], [s for s in surfaces if not s.is_hole])]
    with open(path, "w") as out:
        out.write(f"{len(W)} 3 0 0\n")
        np.savetxt(out, np.column_stack([np.arange(len(W)), W]), fmt="%d %.17g %.17g %.17g")
        out.write(f"{len(F)} 1\n")
        out.write("".join(f"1 0 {m}\n3 {a} {b} {c}\n" for (a, b, c), m in zip(F, M)))
        out.write(f"{len(stats['hole_points'])}\n")
        for i, p in enumerate(stats["hole_points"]):
            out.write(f"{i} {p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
        out.write(f"{len(regions)}\n")
        for i, (p, m) in enumerate(regions):
            out.write(f"{i} {p[0]:.17g} {p[1]:.17g} {p[2]:.17g} {m} -1\n")
    return len(F)


def stamp():
    return (f"load {os.getloadavg()[0]:.1f}, "
            f"{datetime.datetime.now(datetime.timezone.utc).strftime('%H:%M:%S')} UTC")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("surface", choices=("sphere", "protein"))
    p.add_argument("pdb", nargs="?", default=str(SOURCE / "docs" / "examples" / "data" / "2jho.pdb"))
    p.add_argument("--faces", type=int, default=100000)
    p.add_argument("--spacing", type=float, default=0.5)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--no-keep-input-surface", action="store_true", help="without TetGen's Y")
    a = p.parse_args()
    surfaces = sphere(a.faces) if a.surface == "sphere" else protein(a.pdb, a.spacing)
    options = dict(keep_input_surface=not a.no_keep_input_surface)
    with tempfile.TemporaryDirectory() as tmp:
        ours, theirs = [], []
        for rep in range(a.repeats):
            t0 = time.perf_counter()
            mesh, stats = pygamer.tetrahedralize(surfaces, **options)
            ours.append(time.perf_counter() - t0)
            print(f"ours   {ours[-1]:7.2f} s  (checks {stats['check_seconds']:.2f} s, TetGen {stats['tetgen_seconds']:.2f}"
                  f" s, core total {stats['total_seconds']:.2f} s, Python layer {ours[-1] - stats['total_seconds']:.2f} s,"
                  f" {stats['num_cells']} tets; {stamp()})", flush=True)
            poly = pathlib.Path(tmp) / "plc.poly"
            if rep == 0:
                n = write_poly(poly, surfaces, stats)
                print(f"PLC: {n} faces, switches {stats['switches']}", flush=True)
            t0 = time.perf_counter()
            subprocess.run(["tetgen", "-" + stats["switches"], str(poly)], check=True, capture_output=True)
            theirs.append(time.perf_counter() - t0)
            print(f"tetgen {theirs[-1]:7.2f} s  ({stamp()})", flush=True)
            del mesh
        print(f"summary: median ours {np.median(ours):.2f} s, tetgen {np.median(theirs):.2f} s, "
              f"ratio {np.median(ours) / np.median(theirs):.3f} (target <= 1.10); best {min(ours):.2f} / "
              f"{min(theirs):.2f} s = {min(ours) / min(theirs):.3f}")


if __name__ == "__main__":
    main()
