"""The repair operator gamer.repair_self_intersections ("Repair Self-Intersections").

Thin: read the active mesh through mesh_io, call pygamer.repair_self_intersections, write the
result back, report the intersecting pairs before and after (conditioning_base._MeshOperator:
modal with Esc from a button, synchronous from scripts, undo, markers carried through). It always
works on the whole mesh; in Edit Mode it then selects the vertices of the faces still
intersecting. On any failure or cancellation the mesh is left exactly as it was.
"""
import bpy
import numpy as np
from bpy.props import FloatProperty, IntProperty
from bpy.types import Operator

from .conditioning_base import _MeshOperator
from .text import plural


class GAMER_OT_repair_self_intersections(_MeshOperator, Operator):
    """Cut out the self-intersecting faces (and pleats, sharp folds) with a small neighbourhood and
    re-fill the holes, until no intersection is left (whole mesh; a closed surface)"""
    bl_idname = "gamer.repair_self_intersections"
    bl_label = "Repair Self-Intersections"
    needs_selection = False

    rings: IntProperty(name="Rings", description="Vertex rings cut around each intersecting face "
                       "(one more in each later iteration)", default=1, min=0, max=10)
    pleat_angle: FloatProperty(name="Pleat Angle", description="Also cut the faces of edges whose two "
                               "normals differ by more than this (degrees; 0 = intersections only)",
                               default=120.0, min=0.0, max=180.0)
    max_iterations: IntProperty(name="Max Iterations", description="Find-cut-fill rounds; what is left "
                                "after them is reported", default=8, min=1, max=100)

    def work(self):
        kw = dict(rings=self.rings, pleat_angle=self.pleat_angle, max_iterations=self.max_iterations)

        def call(pygamer, mesh, mask, progress):
            stats = pygamer.repair_self_intersections(mesh, progress=progress, **kw)
            select = None
            if mask is not None:  # Edit Mode: show what is left
                select = np.zeros(mesh.n_vertices, dtype=bool)
                select[mesh.faces[stats["faces_left"]].ravel()] = True
            return stats, select
        return call

    def summary(self, obj, s):
        change = 100 * (s["volume_after"] / s["volume_before"] - 1) if s["volume_before"] else 0.0
        return (f"{self.bl_label} '{obj.name}': {s['pairs_before']} -> {s['pairs_after']} intersecting pairs, "
                f"{s['faces_removed']} faces removed, {s['faces_added']} added ({s['holes_filled']} holes filled), "
                f"volume {change:+.2f} %")

    def details(self, s):
        lines = [f"{plural(s['iterations'], 'iteration')}, faces {s['faces_before']} -> {s['faces_after']}",
                 f"pleat faces {s['pleat_faces_before']} -> {s['pleat_faces_after']}"
                 + (f", {plural(s['pleat_regions_kept'], 'pleat region')} left (cutting would separate the surface)"
                    if s["pleat_regions_kept"] else "")]
        if s["specks_dropped"]:
            lines.append(f"{plural(s['specks_dropped'], 'cut-off piece')} dropped")
        if s["euler_after"] != s["euler_before"]:
            lines.append(f"Euler characteristic {s['euler_before']} -> {s['euler_after']} (handles inside cut "
                         "regions were closed)")
        return lines


_classes = (GAMER_OT_repair_self_intersections,)

# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
