"""Coarsening and hole-filling operators: gamer.coarsen_dense ("Coarse Dense"),
gamer.coarsen_flat ("Coarse Flat"), gamer.fill_holes ("Fill Holes").

Thin: read the active mesh through mesh_io, call pygamer, write the result back, report what
changed (conditioning_base._MeshOperator: modal with Esc from a button, synchronous from
scripts). Object Mode works on the whole mesh; Edit Mode only on the selected vertices (the
selection is the pygamer mask). Markers (the gamer_marker face attribute) are carried through.
On any failure or cancellation the mesh is left exactly as it was (nothing is written before
pygamer succeeded).
"""
import bpy
import numpy as np
from bpy.props import BoolProperty, FloatProperty, IntProperty
from bpy.types import Operator

from .conditioning_base import _MeshOperator, _RedoPanel
from .text import plural

MAX_LISTED = 20  # verbose reports list at most this many vertex rows per reason


def _reason_summary(stats):
    reasons, counts = np.unique(np.asarray(stats["kept_reasons"]), return_counts=True)
    return ", ".join(f"{int(c)} {r.replace('_', ' ')}" for r, c in zip(reasons, counts))


class _Coarsen(_RedoPanel, _MeshOperator):
    select_kept: BoolProperty(
        name="Select Kept Vertices",
        description="In Edit Mode, select the vertices that met the criterion but could not be "
                    "removed (boundary, non-manifold, marker interface, no valid re-triangulation) "
                    "instead of the surviving selection", default=False)
    sliver_angle: FloatProperty(
        name="Sliver Angle", description="Also remove corners of faces with an angle below this "
        "(degrees) where that raises the smallest angle of their hole; 0: off (advanced)",
        default=18.0, min=0.0, max=59.0, soft_max=30.0)
    keep_volume: BoolProperty(
        name="Keep Volume", description="Give the volume each removal cuts off back by moving the "
        "hole's rim along its normals (off: GAMer's removal, which shrinks curved parts; advanced)",
        default=True)

    advanced_options = ("sliver_angle", "keep_volume")
    function = None  # the pygamer function, spelled like the operator id

    def keywords(self):  # the pygamer keywords of the operator's own properties
        raise NotImplementedError

    def work(self):
        kw = dict(self.keywords(), sliver_angle=self.sliver_angle, keep_volume=self.keep_volume)
        name, select_kept = self.function, self.select_kept

        def call(pygamer, mesh, mask, progress):
            stats = getattr(pygamer, name)(mesh, mask=mask, progress=progress, **kw)
            select = None
            if mask is not None:
                if select_kept:
                    select = np.zeros(mesh.n_vertices, dtype=bool)
                    select[stats["kept"]] = True
                else:
                    select = mask[stats["vertex_source"]]  # the selection, minus removed vertices
            return stats, select
        return call

    def summary(self, obj, s):
        text = (f"{self.bl_label} '{obj.name}': {s['vertices_before']} -> {s['vertices_after']} vertices "
                f"({', '.join(str(r) for r in s['removed_per_pass'])} removed per pass), min angle "
                f"{s['min_angle_before_deg']:.1f} -> {s['min_angle_after_deg']:.1f} deg")
        if len(s["kept"]):
            text += f"; kept {len(s['kept'])}: {_reason_summary(s)}"
        return text

    def details(self, s):
        lines = [f"pass {i}: {plural(n, 'vertex', 'vertices')} removed"
                 for i, n in enumerate(s["removed_per_pass"], start=1)]
        lines.append(f"{plural(s['sliver_vertices_removed'], 'vertex', 'vertices')} of those at slivers "
                     f"(faces with an angle below {self.sliver_angle:g} deg)")
        lines.append(f"faces {s['faces_before']} -> {s['faces_after']}")
        reasons = np.asarray(s["kept_reasons"])
        for reason in np.unique(reasons):
            rows = np.asarray(s["kept"])[reasons == reason]
            shown = ", ".join(str(int(r)) for r in rows[:MAX_LISTED])
            more = f", ... ({len(rows) - MAX_LISTED} more)" if len(rows) > MAX_LISTED else ""
            lines.append(f"kept ({reason.replace('_', ' ')}): {plural(len(rows), 'vertex', 'vertices')}, "
                         f"indices {shown}{more}")
        return lines


class GAMER_OT_coarsen_dense(_Coarsen, Operator):
    """Remove vertices in dense regions: where (longest edge / mean edge length)^10 is below the
    rate (Object Mode: whole mesh; Edit Mode: selected vertices)"""
    bl_idname = "gamer.coarsen_dense"
    bl_label = "Coarse Dense"
    function = "coarsen_dense"

    rate: FloatProperty(name="Rate", description="Remove a vertex when (longest incident edge / "
                        "mean edge length)^weight is below this; larger removes more",
                        default=1.6, min=1e-6, soft_max=20.0)
    weight: FloatProperty(name="Weight", description="Exponent of the edge-length ratio",
                          default=10.0, min=1e-3, max=100.0)
    iterations: IntProperty(name="Iterations", description="Coarsening passes", default=1, min=1, max=100)

    main_options = ("rate", "weight", "iterations", "select_kept")

    def keywords(self):
        return dict(rate=self.rate, weight=self.weight, iterations=self.iterations)


class GAMER_OT_coarsen_flat(_Coarsen, Operator):
    """Remove vertices in flat regions: where (lambda2/lambda1)^0.5 of the local structure tensor
    is below the rate (Object Mode: whole mesh; Edit Mode: selected vertices)"""
    bl_idname = "gamer.coarsen_flat"
    bl_label = "Coarse Flat"
    function = "coarsen_flat"

    rate: FloatProperty(name="Rate", description="Remove a vertex when (lambda2/lambda1)^weight is "
                        "below this; 0 = perfectly flat, larger removes more", default=0.016,
                        min=1e-9, soft_max=1.0, precision=4)
    weight: FloatProperty(name="Weight", description="Exponent of the eigenvalue ratio",
                          default=0.5, min=1e-3, max=10.0)
    rings: IntProperty(name="LST Rings", description="Neighbourhood of the local structure tensor",
                       default=2, min=1, max=5)
    iterations: IntProperty(name="Iterations", description="Coarsening passes", default=1, min=1, max=100)

    main_options = ("rate", "weight", "rings", "iterations", "select_kept")

    def keywords(self):
        return dict(rate=self.rate, weight=self.weight, rings=self.rings, iterations=self.iterations)


class GAMER_OT_fill_holes(_MeshOperator, Operator):
    """Close the holes (boundary loops) of the mesh with patches matching the surrounding edge
    length; loops through a non-manifold vertex or above the size limit are reported and left open"""
    bl_idname = "gamer.fill_holes"
    bl_label = "Fill Holes"
    needs_selection = False

    max_hole_edges: IntProperty(name="Max Hole Edges", description="Holes with more boundary edges "
                                "are left open", default=1000, min=3, max=100000)
    marker: IntProperty(name="Marker", description="Marker of the new faces (0 = unmarked)", default=0)
    refine: BoolProperty(name="Refine", description="Insert vertices so new triangles match the "
                         "surrounding edge length, then fair them", default=True)
    select_unfilled: BoolProperty(name="Select Unfilled", description="In Edit Mode, select the "
                                  "vertices of the holes left open", default=True)

    def work(self):
        kw = dict(max_hole_edges=self.max_hole_edges, marker=self.marker, refine=self.refine,
                  fair=self.refine)
        select_unfilled = self.select_unfilled

        def call(pygamer, mesh, mask, progress):
            # Fill Holes always works on the whole mesh: a hole has no selected interior.
            stats = pygamer.fill_holes(mesh, progress=progress, **kw)
            select = None
            if mask is not None and select_unfilled:
                select = np.zeros(mesh.n_vertices, dtype=bool)
                select[stats["unfilled_vertices"]] = True
            return stats, select
        return call

    def summary(self, obj, s):
        text = (f"Fill Holes '{obj.name}': {s['holes_filled']} of {s['holes_found']} holes filled, "
                f"{s['faces_added']} faces and {s['vertices_added']} vertices added")
        if s["holes_filled"]:
            text += f", min new angle {s['min_angle_new_deg']:.1f} deg"
        left = [h["status"].replace("_", " ") for h in s["holes"] if h["status"] != "filled"]
        if left:
            text += f"; left open: {', '.join(left)}"
        return text

    def details(self, s):
        return [f"hole {i} ({plural(len(h['loop']), 'boundary vertex', 'boundary vertices')}): "
                f"{h['status'].replace('_', ' ')}, {plural(h['faces_added'], 'face')} and "
                f"{plural(h['vertices_added'], 'vertex', 'vertices')} added"
                for i, h in enumerate(s["holes"], start=1)]


_classes = (GAMER_OT_coarsen_dense, GAMER_OT_coarsen_flat, GAMER_OT_fill_holes)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
