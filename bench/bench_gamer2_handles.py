"""Benchmark: GAMer 2's per-vertex handle loop through pygamer's GAMer 2 layer on a 1M-face mesh.

    PYTHONPATH=build/python python3 bench/bench_gamer2_handles.py [ORDER]

Target (issue 18): `for v in mesh.vertexIDs: v.data().selected = True` over a mesh of at least 1M faces
in <= 2 s. The mesh is pygamer.surfacemesh.sphere(ORDER) (8: 1,310,720 faces, 655,362 vertices). Prints
the best of 3 runs of that loop, and of the face loop GAMer 2's tutorials also write
(`for f in mesh.faceIDs: f.data().marker = 23`); exits 1 when the vertex loop misses the target.
"""
import sys
import time

import pygamer

TARGET_SECONDS = 2.0


def best_of(runs, loop):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        loop()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    order = int(sys.argv[1]) if len(sys.argv) > 1 else 8
    mesh = pygamer.surfacemesh.sphere(order)

    def select_vertices():
        for v in mesh.vertexIDs:
            v.data().selected = True

    def mark_faces():
        for f in mesh.faceIDs:
            f.data().marker = 23

    vertices = best_of(3, select_vertices)
    faces = best_of(3, mark_faces)
    assert all(v.data().selected for v in mesh.vertexIDs)
    assert set(mesh.mesh.markers.tolist()) == {23}
    print(f"{mesh.nFaces} faces, {mesh.nVertices} vertices")
    print(f"vertexIDs loop (selected = True): {vertices:.3f} s ({1e9 * vertices / mesh.nVertices:.0f} ns per vertex), "
          f"target <= {TARGET_SECONDS} s: {'met' if vertices <= TARGET_SECONDS else 'MISSED'}")
    print(f"faceIDs loop (marker = 23):       {faces:.3f} s ({1e9 * faces / mesh.nFaces:.0f} ns per face)")
    return 0 if vertices <= TARGET_SECONDS else 1


if __name__ == "__main__":
    sys.exit(main())
