"""Benchmark: the cut-away of a large TetGen result in Blender (docs/blender-tetrahedralization.md).

    PYTHONPATH=build/python blender -b --factory-startup --python-exit-code 1 \
        -P bench/bench_blender_tet_cutaway.py -- [TETS ...]

For each target size (default 300000 and 1000000 tetrahedra) a unit ball (icosphere, 5,120 faces)
is tetrahedralized with a volume bound that gives about that many tets, made the last result, and
timed: Show Cut-Away (the first time: the per-tet quality, the face neighbours, the histogram
image and the first cut), then Update Cut with the plane at 5 other places (median), split into
the numpy cut (kept cells and shown faces) and the whole update (with writing the Blender mesh).
"""
import os
import sys
import time

import bpy
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "tests", "python"))
import blendgamer  # noqa: E402
from blendgamer import _pygamer, tet_cutaway_ops, tet_ops  # noqa: E402
from tet_meshes import icosphere  # noqa: E402


def ball_tets(pygamer, target):
    s = icosphere((0, 0, 0), 1.0, 4)
    mesh = pygamer.SurfaceMesh.from_arrays(s["V"], s["F"], s["markers"])
    # The ball's volume over the bound gives about the target (measured: 1.0-1.3 times it).
    tets, _ = pygamer.tetrahedralize([mesh], max_volume=4.19 / target)
    return tets


def main():
    targets = [int(a) for a in sys.argv[sys.argv.index("--") + 1:]] if "--" in sys.argv else []
    bpy.ops.wm.read_factory_settings(use_empty=True)
    blendgamer.register()
    pygamer = _pygamer.load()
    scene = bpy.context.scene
    for target in targets or (300_000, 1_000_000):
        t = time.perf_counter()
        mesh = ball_tets(pygamer, target)
        tetgen = time.perf_counter() - t
        tet_ops.last_result = {"mesh": mesh, "stats": {}, "quality": {}, "files": [], "object": None}
        t = time.perf_counter()
        bpy.ops.gamer.tet_cutaway()
        first = time.perf_counter() - t
        plane = scene.gamer_cutaway.plane
        cut = tet_cutaway_ops.prepared_mesh()
        numpy_times, update_times, faces = [], [], []
        for x in (-0.5, -0.2, 0.1, 0.3, 0.6):
            plane.location.x = x
            plane.rotation_euler = (np.pi / 2, 0.0, x)
            bpy.context.view_layer.update()
            origin, normal = tet_cutaway_ops.plane_frame(plane)
            t = time.perf_counter()
            cut.shown_faces(cut.kept_cells(origin, normal))
            numpy_times.append(time.perf_counter() - t)
            t = time.perf_counter()
            bpy.ops.gamer.tet_cutaway_update()
            update_times.append(time.perf_counter() - t)
            faces.append(scene.gamer_cutaway.shown_faces)
        print(f"BENCH {mesh.n_cells} tets (TetGen {tetgen:.1f} s): Show Cut-Away {first:.2f} s; "
              f"Update Cut median {np.median(update_times):.3f} s (numpy cut "
              f"{np.median(numpy_times):.3f} s), {int(np.median(faces))} faces shown")
        tet_ops.last_result = None


main()
