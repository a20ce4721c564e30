"""Benchmark: the README's main job, the protein workflow batch on the bundled 2jho.pdb.

    PYTHONPATH=build/python python3 bench/bench_protein_workflow.py [--spacing A] [--box-edge-length A]
                                                                    [--blender EXE_OR_BPY_PYTHON ...]

Target (issue 8, part 3): minutes at most on 2 cores. Runs the same command as the `demo` target
(blendgamer/batch.py protein-workflow, default options as there) into a temporary folder, in each
Blender given (default: Debian's `blender`, then the bpy module of every build/venv/bpy-X.Y), and
prints per Blender the wall time (Blender's start included), the job's own seconds per step from
its summary.json, and the sizes of what it made.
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
sys.path.insert(0, str(SOURCE / "tests" / "python"))
import blender_under_test  # noqa: E402  (how to run a script in a Blender executable or the bpy module)


def blenders(build):
    found = [b for b in [shutil.which("blender")] if b]
    return found + [str(p / "bin" / "python") for p in sorted((build / "venv").glob("bpy-*"))]


def run(blender, args):
    """(wall seconds, summary, megabytes of output) of one run of the job in `blender`."""
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "protein-output"
        cmd = blender_under_test.command(
            SOURCE / "blendgamer" / "batch.py", blender=blender,
            args=["protein-workflow", SOURCE / "docs" / "examples" / "data" / "2jho.pdb",
                  "--spacing", args.spacing, "--box-edge-length", args.box_edge_length, "--output", out])
        t0 = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True, env=os.environ.copy())
        wall = time.perf_counter() - t0
        if r.returncode != 0:
            sys.exit(f"bench_protein_workflow: the job failed in {blender}:\n{r.stderr}")
        summary = json.loads((out / "summary.json").read_text())
        return wall, summary, sum(f.stat().st_size for f in out.iterdir()) / 1e6


def blender_version(blender):
    if blender_under_test.is_module(blender):
        probe = [blender, "-c", "import bpy; print('Blender', bpy.app.version_string)"]
    else:
        probe = [blender, "--version"]
    out = subprocess.run(probe, capture_output=True, text=True).stdout
    return next((ln.split(maxsplit=1)[1] for ln in out.splitlines() if ln.startswith("Blender ")), "?")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--spacing", default="1.0", help="grid spacing in A (the demo's: 1.0)")
    p.add_argument("--box-edge-length", default="3.0", help="box triangle edge in A (the demo's: 3.0)")
    p.add_argument("--blender", action="append", help="a Blender executable, or the Python of a venv "
                   "with the bpy module (repeatable; default: every Blender found)")
    p.add_argument("--build-dir", default=str(SOURCE / "build"), help="where the bpy venvs are")
    args = p.parse_args()
    chosen = args.blender or blenders(pathlib.Path(args.build_dir))
    if not chosen:
        sys.exit("bench_protein_workflow: no Blender (blender is not on PATH, no bpy venv)")
    print(f"protein workflow, 2jho, spacing {args.spacing} A, box edge {args.box_edge_length} A")
    for blender in chosen:
        wall, summary, megabytes = run(blender, args)
        s, t = summary["surface"], summary["tets"]
        print(f"Blender {blender_version(blender)} ({blender}; load average {os.getloadavg()[0]:.1f})")
        print(f"  surface {summary['surface_raw']['vertices']} -> {s['vertices']} vertices, "
              f"{t['vertices']} vertices and {t['cells']} tetrahedra, {megabytes:.0f} MB of files")
        for step, seconds in summary["seconds"].items():
            print(f"  {step:32s} {seconds:8.2f} s")
        print(f"  {'wall, with Blender start':32s} {wall:8.2f} s   (target: minutes at most)")


if __name__ == "__main__":
    main()
