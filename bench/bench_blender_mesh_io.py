"""Benchmark: Blender mesh object -> arrays -> Blender object for a closed 1M-face mesh.

    blender -b --factory-startup --python-exit-code 1 -P bench/bench_blender_mesh_io.py -- [FACES]

Target (issue 2, section 9): <= 3 s for 1M faces, object -> arrays -> object. Prints the time of
each step, best of 3 runs. The mesh is a closed triangulated torus (generated with numpy, then
put into Blender once with foreach_set), so every face is a triangle; a second figure covers a
quad torus (n-gons triangulated through loop_triangles on the way out).
"""
import os
import sys
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from blendgamer import mesh_io  # noqa: E402


def torus(n_faces_target, quads=False):
    """A closed torus grid with u*v quads (2*u*v triangles)."""
    cells = n_faces_target if quads else n_faces_target // 2
    v = int(np.sqrt(cells / 2))
    u = cells // v
    i, j = np.meshgrid(np.arange(u), np.arange(v), indexing="ij")
    th, ph = 2 * np.pi * i / u, 2 * np.pi * j / v
    R, r = 2.0, 0.7
    V = np.stack([(R + r * np.cos(ph)) * np.cos(th), (R + r * np.cos(ph)) * np.sin(th),
                  r * np.sin(ph)], axis=-1).reshape(-1, 3)
    idx = np.arange(u * v).reshape(u, v)
    a = idx
    b = np.roll(idx, -1, axis=0)
    c = np.roll(np.roll(idx, -1, axis=0), -1, axis=1)
    d = np.roll(idx, -1, axis=1)
    if quads:
        return V, np.stack([a, b, c, d], axis=-1).reshape(-1, 4).astype(np.int32)
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return V, F.astype(np.int32)


def make_object(name, V, F):
    me = bpy.data.meshes.new(name)
    k = F.shape[1]
    me.vertices.add(len(V))
    me.vertices.foreach_set("co", V.astype(np.float32).ravel())
    me.loops.add(F.size)
    me.loops.foreach_set("vertex_index", F.ravel())
    me.polygons.add(len(F))
    me.polygons.foreach_set("loop_start", np.arange(0, F.size, k, dtype=np.int32))
    me.polygons.foreach_set("loop_total", np.full(len(F), k, dtype=np.int32))
    me.update(calc_edges=True)
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def run(label, V, F, markers):
    best = None
    for _ in range(3):
        obj = make_object(label, V, F)
        t0 = time.perf_counter()
        a = mesh_io.read_mesh(obj)
        t1 = time.perf_counter()
        mode_same = mesh_io.write_mesh(obj, a.vertices * 1.001, a.faces, a.markers)
        t2 = time.perf_counter()
        b = mesh_io.read_mesh(obj)
        t3 = time.perf_counter()
        mode_new = mesh_io.write_mesh(obj, b.vertices, b.faces[::-1].copy(),
                                      markers[: len(b.faces)])
        t4 = time.perf_counter()
        times = (t1 - t0, t2 - t1, t4 - t3)
        me = obj.data
        bpy.data.objects.remove(obj)
        bpy.data.meshes.remove(me)
        if best is None or sum(times) < sum(best[0]):
            best = (times, mode_same, mode_new, len(a.faces), a.n_triangulated)
    (rd, wp, wr), ms, mn, nf, ntri = best
    print(f"{label}: {nf} triangles ({ntri} polygons triangulated), {len(V)} vertices")
    print(f"  object -> arrays                        {rd:6.3f} s")
    print(f"  arrays -> object, same topology ({ms:9s})  {wp:6.3f} s   round trip {rd + wp:6.3f} s")
    print(f"  arrays -> object, new topology  ({mn:9s})  {wr:6.3f} s   round trip {rd + wr:6.3f} s")
    return rd + max(wp, wr)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    n = int(argv[0]) if argv else 1_000_000
    bpy.ops.wm.read_factory_settings(use_empty=True)
    V, F = torus(n)
    markers = (np.arange(len(F)) % 7).astype(np.int32)
    worst = run("triangle torus", V, F, markers)
    Vq, Q = torus(n // 2, quads=True)
    run("quad torus", Vq, Q, markers)
    status = "OK" if worst <= 3.0 else "SLOWER THAN TARGET"
    print(f"1M-face Blender object -> arrays -> object: {worst:.3f} s (target <= 3 s): {status}")


main()
