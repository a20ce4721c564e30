"""Benchmark: the size field on the cell workflow's problem (issue 21, docs/tetrahedralization.md "Size field").

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_size_field.py [--coarsen-iterations 3] [--margin 0.2]
        [--box-edge-factor 3] [--steps 6] [--gradations 1.2 1.3 1.5]

The case of tests/python/test_cell_workflow.py by default (the CRU's t-tubule, coarsened 3 times, box margin
0.2, box triangles 3x the surface's edges). Meshes: the reference (max_volume = a regular tetrahedron of the
t-tubule's mean edge length, as fine as the membrane everywhere), TetGen's default (q1.3/10, no size field)
and the size field at each gradation. Each is solved with the cell workflow's reaction-diffusion problem
(dolfinx, docs/examples/reaction_diffusion.py) and the mean concentration on the t-tubule membrane at the last
step is compared with the reference's. One line per mesh with the UTC time and the load average.
"""
import argparse
import datetime
import os
import pathlib
import sys
import tempfile
import time

SOURCE = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(SOURCE / "tests" / "python"))
import pygamer  # noqa: E402
from cell_size_case import cell_domains, membrane_mean, regular_volume  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--coarsen-iterations", type=int, default=3)
    p.add_argument("--margin", type=float, default=0.2)
    p.add_argument("--box-edge-factor", type=float, default=3.0)
    p.add_argument("--steps", type=int, default=6)
    p.add_argument("--gradations", type=float, nargs="+", default=[1.2, 1.3, 1.5])
    a = p.parse_args()
    surfaces, h0 = cell_domains(a.coarsen_iterations, a.margin, a.box_edge_factor)
    solve = {"D": 30.0, "tau": 500.0, "J_in": 0.5, "dt": 100.0, "steps": a.steps}
    runs = [("reference (max_volume of the membrane's edge)", {"max_volume": regular_volume(h0)}),
            ("TetGen default, no size field", {})]
    runs += [(f"size field, gradation {g:g}", {"size_field": {"gradation": g}}) for g in a.gradations]
    print(f"t-tubule mean edge {h0:.3f} nm; {a.steps} steps of 100 us")
    print("| mesh | tets | reference tets / tets | membrane mean u | change | tetrahedralize s | solve s | UTC | load |")
    print("|---|---|---|---|---|---|---|---|---|")
    reference = None
    with tempfile.TemporaryDirectory() as tmp:
        for k, (name, options) in enumerate(runs):
            t0 = time.perf_counter()
            tets, _ = pygamer.tetrahedralize(surfaces, **options)
            t1 = time.perf_counter()
            r = membrane_mean(tets, pathlib.Path(tmp) / str(k), **solve)
            t2 = time.perf_counter()
            reference = reference or (tets.n_cells, r["membrane_mean"])
            when = datetime.datetime.now(datetime.timezone.utc).strftime("%H:%M")
            print(f"| {name} | {tets.n_cells} | {reference[0] / tets.n_cells:.2f} | {r['membrane_mean']:.6g} | "
                  f"{100 * (r['membrane_mean'] / reference[1] - 1):+.2f} % | {t1 - t0:.1f} | {t2 - t1:.1f} | {when} | "
                  f"{os.getloadavg()[0]:.1f} |", flush=True)


if __name__ == "__main__":
    main()
