"""Benchmark: is TetGen inside pygamer.tetrahedralize slower than the `tetgen` command, phase by phase (issue 21)?

    PYTHONPATH=build/python python3 bench/bench_tetgen_phases.py sphere [--faces 100000] [--repeats 3]
    PYTHONPATH=build/python python3 bench/bench_tetgen_phases.py protein PDB [--spacing 1.0] [--repeats 3]

The surfaces and the .poly are bench_tetgen_overhead.py's. Each repeat runs, in turn:
  ours        pygamer.tetrahedralize as it ships: TetGen in a child forked from this process, the geometric
              checks on the other core meanwhile;
  no-checks   the same with check_input=False: TetGen alone in its child;
  in-process  isolate=False: TetGen in this process, no fork (checks before it);
  command     `tetgen -<the same switches> plc.poly`.
The three runs of ours are made with quiet=False and the command without Q, so that TetGen prints its own
phase times (clock(): CPU seconds of its process, blind to waiting for a core) in the child's log and on the
command's stdout; in-process runs are always quiet (no log), so they give the wall time of TetGen alone.
Every line gives the load average and the UTC time. The tet counts show whether both meshed the same input.
"""
import argparse
import pathlib
import re
import subprocess
import tempfile
import time

import numpy as np

import pygamer
from bench_tetgen_overhead import protein, sphere, stamp, write_poly

# TetGen 1.5's timing lines ("Delaunay seconds:  1.23"), in the order it prints them.
PHASE = re.compile(r"^(Delaunay|Surface mesh|Boundary recovery|Exterior tets removal|Delaunay recovery|Refinement|"
                   r"Optimization|Output|Total running) seconds:\s+([0-9.eE+-]+)", re.M)
SHORT = {"Delaunay": "del", "Surface mesh": "surf", "Boundary recovery": "recov", "Exterior tets removal": "ext",
         "Delaunay recovery": "delrec", "Refinement": "refine", "Optimization": "opt", "Output": "out",
         "Total running": "total"}


def phases(log):
    return {SHORT[name]: float(value) for name, value in PHASE.findall(log)}


def show(label, wall, found, extra=""):
    text = "  ".join(f"{k} {v:.2f}" for k, v in found.items())
    print(f"{label:10s} wall {wall:6.2f} s  TetGen CPU: {text}{extra}  ({stamp()})", flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("surface", choices=("sphere", "protein"))
    p.add_argument("pdb", nargs="?", default=str(pathlib.Path(__file__).resolve().parents[1] / "docs" / "examples"
                                                 / "data" / "2jho.pdb"))
    p.add_argument("--faces", type=int, default=100000)
    p.add_argument("--spacing", type=float, default=1.0)
    p.add_argument("--repeats", type=int, default=3)
    a = p.parse_args()
    surfaces = sphere(a.faces) if a.surface == "sphere" else protein(a.pdb, a.spacing)
    totals = {k: [] for k in ("ours", "no-checks", "in-process", "command")}
    with tempfile.TemporaryDirectory() as tmp:
        poly = pathlib.Path(tmp) / "plc.poly"
        for rep in range(a.repeats):
            for label, options in (("ours", {}), ("no-checks", {"check_input": False})):
                t0 = time.perf_counter()
                mesh, stats = pygamer.tetrahedralize(surfaces, quiet=False, **options)
                wall = time.perf_counter() - t0
                found = phases(stats["log"])
                totals[label].append(found.get("total", np.nan))
                show(label, wall, found, f"  [child {stats['tetgen_seconds']:.2f} s wall, {stats['num_cells']} tets]")
                del mesh
            t0 = time.perf_counter()
            mesh, stats = pygamer.tetrahedralize(surfaces, isolate=False)
            totals["in-process"].append(stats["tetgen_seconds"])
            print(f"{'in-process':10s} wall {time.perf_counter() - t0:6.2f} s  TetGen wall {stats['tetgen_seconds']:.2f} s"
                  f"  [{stats['num_cells']} tets]  ({stamp()})", flush=True)
            del mesh
            if rep == 0:
                write_poly(poly, surfaces, stats)
            switches = stats["switches"].replace("Q", "")
            t0 = time.perf_counter()
            run = subprocess.run(["tetgen", "-" + switches, str(poly)], check=True, capture_output=True, text=True)
            found = phases(run.stdout)
            totals["command"].append(found.get("total", np.nan))
            tets = re.search(r"Mesh tetrahedra:\s+(\d+)", run.stdout)
            show("command", time.perf_counter() - t0, found, f"  [{tets.group(1) if tets else '?'} tets]")
    print("medians of TetGen's total (CPU s; in-process: wall s): " +
          ", ".join(f"{k} {np.median(v):.2f}" for k, v in totals.items()))


if __name__ == "__main__":
    main()
