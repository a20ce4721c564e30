"""Smoothing operators: gamer.smooth_surface ("Smooth"), gamer.normal_smooth ("Normal Smooth"),
gamer.refine ("Refine").

Thin: read the active mesh through mesh_io, call pygamer, write the result back, report what
changed (conditioning_base._MeshOperator). Object Mode works on the whole mesh; Edit Mode only on
the selected vertices. The property defaults equal pygamer's C++ defaults (SmoothOptions,
NormalSmoothOptions); tests/blender/test_smooth_ops.py asserts that they stay equal.
"""
import bpy
import numpy as np
from bpy.props import BoolProperty, FloatProperty, IntProperty
from bpy.types import Operator

from .conditioning_base import _MeshOperator, _RedoPanel, min_angle_deg
from .text import plural


def smoothing_details(s):
    """Verbose lines shared by Smooth and Normal Smooth (their stats have these keys)."""
    return [f"{s['vertices_moved']} vertices moved, largest single step {s['max_displacement']:.4g}",
            f"angles: min {s['min_angle_before']:.2f} -> {s['min_angle_after']:.2f} deg, max "
            f"{s['max_angle_before']:.2f} -> {s['max_angle_after']:.2f} deg"]


class GAMER_OT_smooth_surface(_RedoPanel, _MeshOperator, Operator):
    """Angle-weighted vertex smoothing damped by the local structure tensor, with quality edge
    flips (Object Mode: whole mesh; Edit Mode: selected vertices)"""
    bl_idname = "gamer.smooth_surface"
    bl_label = "Smooth"

    iterations: IntProperty(name="Iterations", description="Smoothing iterations (a vertex pass and "
                            "an edge-flip pass each)", default=6, min=1, soft_max=50, max=1000)
    preserve_ridges: BoolProperty(name="Preserve Ridges", description="Keep sharp edges: no edge "
                                  "flip crosses them, their vertices slide along them, ridge ends "
                                  "and corners stay", default=False)
    ridge_angle: FloatProperty(name="Ridge Angle", description="Angle between face normals (degrees) "
                               "above which an edge is a ridge", default=60.0, min=1.0, max=179.0)
    flip_edges: BoolProperty(name="Flip Edges", description="Run the quality edge-flip pass in every "
                             "iteration (raises the minimum angle, balances valence)", default=True)
    rings: IntProperty(name="LST Rings", description="Neighbourhood of the local structure tensor "
                       "that damps moves across the surface (advanced)", default=2, min=1, max=5)
    keep_volume: BoolProperty(name="Keep Volume", description="Take the volume-changing part out of "
                              "each vertex move (off: GAMer's move, which shrinks curved parts; "
                              "advanced)", default=True)
    fix_orientation: BoolProperty(name="Fix Orientation First", description="Make the winding "
                                  "consistent and outward before smoothing (advanced)", default=False)

    main_options = ("iterations", "preserve_ridges", "ridge_angle", "flip_edges")
    advanced_options = ("rings", "keep_volume", "fix_orientation")
    active_when = {"ridge_angle": "preserve_ridges"}

    def work(self):
        kw = dict(iterations=self.iterations, rings=self.rings, preserve_ridges=self.preserve_ridges,
                  ridge_angle=self.ridge_angle, flip_edges=self.flip_edges, keep_volume=self.keep_volume)
        fix = self.fix_orientation

        def call(pygamer, mesh, mask, progress):
            oriented = pygamer.orient_outward(mesh)["faces_flipped"] if fix else 0
            stats = pygamer.smooth_surface(mesh, mask=mask, progress=progress, **kw)
            return dict(stats, faces_reoriented=oriented), None
        return call

    def summary(self, obj, s):
        text = (f"Smooth '{obj.name}': {self._vertices_before} -> {self._vertices_after} vertices "
                f"({s['vertices_moved']} moved, {s['flips']} edge flips), min angle "
                f"{s['min_angle_before']:.1f} -> {s['min_angle_after']:.1f} deg")
        if s["ridge_vertices"]:
            text += f"; {s['ridge_vertices']} ridge vertices kept"
        if self.fix_orientation:
            text += f"; {s['faces_reoriented']} faces reoriented first"
        return text

    def details(self, s):
        lines = [f"iteration {i}: {plural(n, 'edge flip')}"
                 for i, n in enumerate(s["flips_per_iteration"], start=1)]
        return lines + smoothing_details(s) + [
            f"{s['free_vertices']} free, {s['fixed_vertices']} fixed vertices (boundary, "
            f"non-manifold, unselected or ridge; {s['ridge_vertices']} on ridges)"]


class GAMER_OT_normal_smooth(_MeshOperator, Operator):
    """Anisotropic normal smoothing: face normals averaged with weights exp(k n_i.n_j), vertices
    rotated towards them (Object Mode: whole mesh; Edit Mode: selected vertices)"""
    bl_idname = "gamer.normal_smooth"
    bl_label = "Normal Smooth"

    anisotropy: FloatProperty(name="Anisotropy k", description="k in the weight exp(k n_i.n_j): 0 "
                              "averages plainly, larger keeps features sharper", default=1.0,
                              min=0.0, soft_max=10.0, max=100.0)
    iterations: IntProperty(name="Iterations", description="Normal smoothing passes", default=1,
                            min=1, soft_max=20, max=1000)

    def work(self):
        kw = dict(anisotropy=self.anisotropy, iterations=self.iterations)
        return lambda pygamer, mesh, mask, progress: (
            pygamer.normal_smooth(mesh, mask=mask, progress=progress, **kw), None)

    def summary(self, obj, s):
        return (f"Normal Smooth '{obj.name}': {self._vertices_before} -> {self._vertices_after} "
                f"vertices ({s['vertices_moved']} moved), min angle {s['min_angle_before']:.1f} -> "
                f"{s['min_angle_after']:.1f} deg")

    def details(self, s):
        return smoothing_details(s) + [f"{s['free_vertices']} free vertices, {s['iterations']} passes"]


class GAMER_OT_refine(_MeshOperator, Operator):
    """1 -> 4 midpoint subdivision, markers kept (Object Mode: whole mesh; Edit Mode: the faces of
    the selected vertices, neighbours split just enough to stay conforming)"""
    bl_idname = "gamer.refine"
    bl_label = "Refine"

    iterations: IntProperty(name="Iterations", description="Subdivision rounds (each multiplies "
                            "the refined faces by 4)", default=1, min=1, max=6)

    def work(self):
        rounds = self.iterations

        def call(pygamer, mesh, mask, progress):
            faces, vertices = [mesh.n_faces], [mesh.n_vertices]
            for i in range(rounds):
                if not progress(i / rounds, f"refine: round {i + 1} of {rounds}"):
                    raise pygamer.Cancelled("refine cancelled")
                pygamer.refine(mesh, mask=mask)
                if mask is not None:  # new midpoints lie on selected edges: they join the selection
                    mask = np.concatenate([mask, np.ones(mesh.n_vertices - vertices[-1], dtype=bool)])
                faces.append(mesh.n_faces)
                vertices.append(mesh.n_vertices)
            stats = {"faces_before": faces[0], "faces_after": faces[-1], "faces_per_round": faces,
                     "vertices_per_round": vertices, "vertices_after": vertices[-1],
                     "min_angle_after": min_angle_deg(mesh.vertices, mesh.faces)}
            return stats, mask
        return call

    def summary(self, obj, s):
        return (f"Refine '{obj.name}': {self._vertices_before} -> {s['vertices_after']} vertices, "
                f"{s['faces_before']} -> {s['faces_after']} faces, min angle "
                f"{self._min_angle_before:.1f} -> {s['min_angle_after']:.1f} deg")

    def details(self, s):
        return [f"round {i}: {v} vertices, {f} faces" for i, (v, f) in
                enumerate(zip(s["vertices_per_round"][1:], s["faces_per_round"][1:]), start=1)]


_classes = (GAMER_OT_smooth_surface, GAMER_OT_normal_smooth, GAMER_OT_refine)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
