"""Timing of the boundary operators on a large mesh (not a test; run by hand):

  PYTHONPATH=build/python blender -b --factory-startup -P bench/bench_blender_markers.py -- [N]

Builds an N x N grid of quads triangulated (2 N^2 faces; default N = 708: ~1M faces), then times
assign (Edit Mode), select boundary, select unmarked, colour refresh, marker relabel (Object Mode)
and a marker relabel in Edit Mode (bmesh path)."""
import os
import sys
import time

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import blendgamer  # noqa: E402
from blendgamer import markers  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
n = int(args[0]) if args else 708
bpy.ops.wm.read_factory_settings(use_empty=True)
blendgamer.register()

xs, ys = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="xy")
V = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)]).astype(np.float32)
idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])]).astype(np.int32)
me = bpy.data.meshes.new("big")
me.vertices.add(len(V))
me.vertices.foreach_set("co", V.ravel())
me.loops.add(3 * len(F))
me.loops.foreach_set("vertex_index", F.ravel())
me.polygons.add(len(F))
me.polygons.foreach_set("loop_start", np.arange(0, 3 * len(F), 3, dtype=np.int32))
me.polygons.foreach_set("loop_total", np.full(len(F), 3, dtype=np.int32))
me.update(calc_edges=True)
obj = bpy.data.objects.new("big", me)
bpy.context.scene.collection.objects.link(obj)
bpy.context.view_layer.objects.active = obj
print(f"{len(me.polygons)} faces")


def timed(label, fn):
    t = time.perf_counter()
    fn()
    print(f"{label:40s} {time.perf_counter() - t:7.2f} s")


bpy.ops.gamer.boundary_add()
sel = np.zeros(len(F), dtype=bool)
sel[: len(F) // 2] = True
bpy.context.tool_settings.mesh_select_mode = (False, False, True)
timed("apply_face_selection (Object Mode)",
      lambda: markers.apply_face_selection(obj, sel, 'SET'))
timed("enter Edit Mode (Blender)", lambda: bpy.ops.object.mode_set(mode='EDIT'))
timed("Assign (Edit Mode, bmesh)", lambda: bpy.ops.gamer.boundary_assign())
timed("Select boundary faces", lambda: bpy.ops.gamer.boundary_select())
timed("Select all unmarked", lambda: bpy.ops.gamer.select_marked_faces(unmarked=True))
timed("Show Marker Colours", lambda: bpy.ops.gamer.show_marker_colors())
timed("marker relabel, Edit Mode (bmesh)", lambda: setattr(obj.gamer.boundaries[0], "marker", 5))
bpy.ops.object.mode_set(mode='OBJECT')
timed("marker relabel, Object Mode", lambda: setattr(obj.gamer.boundaries[0], "marker", 6))
timed("Remove boundary (Object Mode)", lambda: bpy.ops.gamer.boundary_remove())
