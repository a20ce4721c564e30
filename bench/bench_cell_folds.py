"""Benchmark: the cell workflow's repair and conditioning on every cell mesh of shared/data, with the
clean-up of folds that ends the conditioning (docs/workflow-cell.md "Steps", cell_workflow.clean_folds).

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_cell_folds.py [shared/data directory]

One Markdown row per mesh: the repair's record for self-intersections, the smallest angle after the
conditioning, the clean-up's record (which gives the smallest angle before it), the intersecting pairs
left and the conditioning's time; then the UTC time and the load average.
"""
import datetime
import os
import pathlib
import sys
import time

SOURCE = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(SOURCE / "docs" / "examples"))
import pygamer  # noqa: E402
import cell_workflow as cw  # noqa: E402

MESHES = ("d001_dendrite.obj", "bouton_1_scholl.obj", "cru_ttubule/single-TT.off", "spines/mushroom_spine.stl",
          "spines/mushroom_spine_apparatus.stl", "cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj",
          "cru_ttubule/complex-myocardial-surfacemesh.off")


def main():
    data = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("GAMER_DATA_DIR", SOURCE.parent /
                                                                                 "shared" / "data"))
    o = cw.MESH_DEFAULTS
    print("| mesh | self-intersections (repair) | min angle after conditioning (deg) | folds (clean_folds) | "
          "pairs | conditioning [s] |\n|---|---|---|---|---|---|")
    for name in MESHES:
        mesh, record = cw.repair(pygamer.read(data / "cell_meshes" / name), o["min_component_faces"],
                                 o["max_hole_edges"], o["repair_iterations"])
        t0 = time.perf_counter()
        steps = cw.condition(mesh, o["smooth_iterations"], o["coarsen_rate"], o["coarsen_iterations"])
        seconds = time.perf_counter() - t0
        print(f"| {name} | {record['intersections']} | {cw.min_angle(mesh):.2f} | {steps['folds']} | "
              f"{len(pygamer.self_intersections(mesh))} | {seconds:.1f} |", flush=True)
    print(f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, load {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
