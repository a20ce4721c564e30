"""Benchmark: the README's main job, the protein workflow batch on the bundled 2jho.pdb.

    PYTHONPATH=build/python python3 bench/bench_protein_workflow.py [--spacing A] [--box-edge-length A]

Target (issue 8, part 3): minutes at most on 2 cores. Runs the same command as the `demo` target
(blendgamer/batch.py protein-workflow, default options as there) in a real `blender -b` into a
temporary folder and prints the wall time (Blender's start included), the job's own seconds per
step from its summary.json, and the sizes of what it made.
"""
import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

SOURCE = pathlib.Path(__file__).resolve().parents[1]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--spacing", default="1.0", help="grid spacing in A (the demo's: 1.0)")
    p.add_argument("--box-edge-length", default="3.0", help="box triangle edge in A (the demo's: 3.0)")
    args = p.parse_args()
    blender = shutil.which("blender")
    if blender is None:
        sys.exit("bench_protein_workflow: blender is not on PATH")
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "protein-output"
        cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1",
               "-P", str(SOURCE / "blendgamer" / "batch.py"), "--", "protein-workflow",
               str(SOURCE / "docs" / "examples" / "data" / "2jho.pdb"), "--spacing", args.spacing,
               "--box-edge-length", args.box_edge_length, "--output", str(out)]
        t0 = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True, env=os.environ.copy())
        wall = time.perf_counter() - t0
        if r.returncode != 0:
            sys.exit(f"bench_protein_workflow: the job failed:\n{r.stderr}")
        summary = json.loads((out / "summary.json").read_text())
        megabytes = sum(f.stat().st_size for f in out.iterdir()) / 1e6
    s, t = summary["surface"], summary["tets"]
    print(f"protein workflow, 2jho, spacing {args.spacing} A, box edge {args.box_edge_length} A "
          f"(load average {os.getloadavg()[0]:.1f})")
    print(f"  surface {summary['surface_raw']['vertices']} -> {s['vertices']} vertices, "
          f"{t['vertices']} vertices and {t['cells']} tetrahedra, {megabytes:.0f} MB of files")
    for step, seconds in summary["seconds"].items():
        print(f"  {step:32s} {seconds:8.2f} s")
    print(f"  {'wall, with Blender start':32s} {wall:8.2f} s   (target: minutes at most)")


if __name__ == "__main__":
    main()
