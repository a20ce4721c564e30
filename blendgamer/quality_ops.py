"""Mesh Quality operators: the individual checks and their findings list, the mesh report, and
curvature as a POINT attribute shown through a colour attribute and a histogram image.

Thin: read the mesh through mesh_io, call pygamer, store results (findings on the object,
attributes on the mesh), report. Failures report an error and leave the mesh as it was."""
import os
import tempfile

import bpy
import numpy as np
from bpy.props import EnumProperty, IntProperty
from bpy.types import Operator

from . import _pygamer, colormap, mesh_io, polls, viewport_display
from .findings import select_finding
from .quality_props import CHECK_ITEMS, SIGNED

def _histogram_png(pygamer, values, label, signed, user_path=""):
    """Plots the histogram of values to a temporary PNG (shown, then deleted, by
    viewport_display.show_histogram_image) and to user_path, a Blender path, when one is given."""
    png = os.path.join(tempfile.gettempdir(), f"gamer_histogram_{os.getpid()}.png")
    pygamer.plot_values_histogram(values, png, label=label, signed=signed)
    if user_path:
        pygamer.plot_values_histogram(values, bpy.path.abspath(user_path), label=label, signed=signed)
    return png


def _add(findings, check, label, domain, indices):
    indices = np.unique(np.asarray(indices, dtype=np.int64))
    item = findings.items.add()
    item.check = check
    item.domain = domain
    item.count = int(indices.size)
    item.label = f"{label}: {indices.size}"
    item.indices = " ".join(map(str, indices.tolist()))


def run_checks(obj, arrays, mesh, pygamer, settings, which):
    """Fills obj.gamer_findings for the chosen check(s); returns a one-line summary."""
    findings = obj.gamer_findings
    checks = [c for c, *_ in CHECK_ITEMS[1:]] if which == 'ALL' else [which]
    # Replace only the findings of the checks that run now.
    for i in reversed(range(len(findings.items))):
        if findings.items[i].check in checks:
            findings.items.remove(i)
    poly = arrays.face_polygon
    q = None
    if any(c in checks for c in ('ANGLES', 'WAGON_WHEELS', 'DEGENERATE')):
        q = pygamer.mesh_quality(mesh, min_angle_deg=settings.min_angle, max_angle_deg=settings.max_angle,
                                 wagon_wheel_valence=settings.wagon_wheel_valence,
                                 degeneracy_tolerance=settings.degeneracy_tolerance)
    parts = []
    if 'ANGLES' in checks:
        _add(findings, 'ANGLES', f"Angle < {settings.min_angle:g}°", 'FACE', poly[q["faces_below_min_angle"]])
        _add(findings, 'ANGLES', f"Angle > {settings.max_angle:g}°", 'FACE', poly[q["faces_above_max_angle"]])
        parts.append(f"min angle {q['angle']['min']:.3g}°")
    if 'WAGON_WHEELS' in checks:
        _add(findings, 'WAGON_WHEELS', f"Valence ≥ {settings.wagon_wheel_valence}", 'VERT', q["wagon_wheels"])
        parts.append(f"{len(q['wagon_wheels'])} wagon wheels")
    if 'DEGENERATE' in checks:
        _add(findings, 'DEGENERATE', "Degenerate faces", 'FACE', poly[q["degenerate_faces"]])
        _add(findings, 'DEGENERATE', "Degenerate edges", 'EDGE', mesh_io.edge_indices(obj, q["degenerate_edges"]))
        parts.append(f"{len(q['degenerate_faces'])} degenerate faces")
    if 'INTERSECTIONS' in checks:
        pairs = pygamer.self_intersections(mesh)
        _add(findings, 'INTERSECTIONS', "Self-intersecting faces", 'FACE', poly[pairs.reshape(-1)])
        parts.append(f"{len(pairs)} intersecting pairs")
    if 'SOLID' in checks:
        t = pygamer.topology_summary(mesh)
        _add(findings, 'SOLID', "Boundary edges", 'EDGE', mesh_io.edge_indices(obj, t["boundary_edges"]))
        _add(findings, 'SOLID', "Non-manifold edges", 'EDGE', mesh_io.edge_indices(obj, t["nonmanifold_edges"]))
        _add(findings, 'SOLID', "Inconsistent winding", 'EDGE', mesh_io.edge_indices(obj, t["inconsistent_edges"]))
        _add(findings, 'SOLID', "Non-manifold vertices", 'VERT', t["nonmanifold_vertices"])
        _add(findings, 'SOLID', "Isolated vertices", 'VERT', t["isolated_vertices"])
        parts.append(f"{'solid' if t['solid'] else 'not solid'}, {t['n_components']} components, "
                     f"Betti {t['betti']}, genus {t['genus']}")
    findings.summary = f"{obj.name}: " + "; ".join(parts)
    return findings.summary


class _OnActiveMesh:
    """What the operators on the active mesh share: the poll, pygamer loaded, and a failure of
    run(context, obj, pygamer) (which returns the operator's result) reported as
    "<error_name>: <what>" with nothing changed."""
    error_name = ""

    @classmethod
    def poll(cls, context):
        return polls.active_mesh(cls, context)

    def execute(self, context):
        try:
            pygamer = _pygamer.load()
        except _pygamer.PygamerUnavailable as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        try:
            return self.run(context, context.active_object, pygamer)
        except (mesh_io.MeshIOError, pygamer.MeshError, ValueError, OSError) as exc:
            self.report({'ERROR'}, f"{self.error_name}: {exc}")
            return {'CANCELLED'}

    def run(self, context, obj, pygamer):
        raise NotImplementedError


class GAMER_OT_quality_check(_OnActiveMesh, Operator):
    """Run a mesh quality check on the active mesh and list what it finds (click a finding to
    select its elements in Edit Mode)"""
    bl_idname = "gamer.quality_check"
    bl_label = "Quality Check"
    bl_options = {'REGISTER', 'UNDO'}

    error_name = "Quality check"

    check: EnumProperty(name="Check", description="Which check to run", items=CHECK_ITEMS, default='ALL')

    def run(self, context, obj, pygamer):
        arrays, mesh = mesh_io.read_surface(obj, pygamer)
        summary = run_checks(obj, arrays, mesh, pygamer, context.scene.gamer_quality, self.check)
        self.report({'INFO'}, summary)
        return {'FINISHED'}


class GAMER_OT_select_finding(Operator):
    """Select exactly the elements of a finding in Edit Mode"""
    bl_idname = "gamer.select_finding"
    bl_label = "Select Finding"
    bl_options = {'REGISTER', 'UNDO'}

    index: IntProperty(name="Finding", description="Row of the findings list", default=0, min=0)

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == 'MESH' and len(obj.gamer_findings.items) > 0

    def execute(self, context):
        obj = context.active_object
        items = obj.gamer_findings.items
        if self.index >= len(items):
            self.report({'ERROR'}, f"no finding {self.index} (the list has {len(items)})")
            return {'CANCELLED'}
        if obj.mode != 'EDIT':
            bpy.ops.object.mode_set(mode='EDIT')
        select_finding(context, obj, items[self.index])
        self.report({'INFO'}, f"selected {items[self.index].label}")
        return {'FINISHED'}


class GAMER_OT_mesh_report(_OnActiveMesh, Operator):
    """Write the full mesh report of the active mesh (JSON, text and PNG plots) next to the
    path stem in the panel"""
    bl_idname = "gamer.mesh_report"
    bl_label = "Generate Mesh Report"
    bl_options = {'REGISTER'}
    error_name = "Mesh report"

    def run(self, context, obj, pygamer):
        settings = context.scene.gamer_quality
        stem = bpy.path.abspath(settings.report_path)
        if settings.report_path.startswith("//") and not bpy.data.filepath:
            stem = os.path.join(tempfile.gettempdir(), os.path.basename(settings.report_path[2:]) or "gamer_report")
        _, mesh = mesh_io.read_surface(obj, pygamer)
        r = pygamer.report(mesh, quality={"min_angle_deg": settings.min_angle,
                                          "max_angle_deg": settings.max_angle,
                                          "wagon_wheel_valence": settings.wagon_wheel_valence,
                                          "degeneracy_tolerance": settings.degeneracy_tolerance},
                           curvature_methods=(settings.curvature_method,))
        os.makedirs(os.path.dirname(os.path.abspath(stem)), exist_ok=True)
        paths = list(pygamer.write_report(r, stem)) + pygamer.plot_report(r, stem)
        obj.gamer_findings.summary = f"report written: {paths[0]}"
        self.report({'INFO'}, f"Mesh report of '{obj.name}' written to {', '.join(paths)}")
        return {'FINISHED'}


class GAMER_OT_curvature(_OnActiveMesh, Operator):
    """Compute curvature of the active mesh, store it as a float POINT attribute, show it as a
    colour attribute and its histogram as an image"""
    bl_idname = "gamer.curvature"
    bl_label = "Compute Curvature"
    bl_options = {'REGISTER', 'UNDO'}
    error_name = "Curvature"

    def run(self, context, obj, pygamer):
        s = context.scene.gamer_quality
        signed = s.curvature_quantity in SIGNED
        label = f"{s.curvature_quantity} curvature ({s.curvature_method})"
        _arrays, mesh = mesh_io.read_surface(obj, pygamer, world=True)
        c = pygamer.curvature(mesh, method=s.curvature_method, smoothing_passes=s.smoothing_passes)
        values = np.asarray(c[s.curvature_quantity], dtype=np.float64)
        lo, hi = colormap.value_range(values, s.range_mode, s.percentile_low, s.percentile_high,
                                      (s.fixed_min, s.fixed_max), signed)
        png = _histogram_png(pygamer, values, label, signed, s.histogram_path)
        # Everything that can fail has run: write the attributes.
        name = f"gamer_{s.curvature_method}_{s.curvature_quantity}"
        with mesh_io.object_mode(obj):
            mesh_io.write_point_values(obj, name, values)
            mesh_io.show_point_colors(obj, "gamer_curvature_color",
                                      colormap.colors(values, lo, hi, signed))
        img = viewport_display.show_histogram_image(context, png, "GAMer Curvature Histogram")
        for space in viewport_display.view3d_spaces(context):
            if space.shading.type == 'SOLID':
                space.shading.color_type = 'VERTEX'   # "Attribute"
        self.report({'INFO'}, f"{name}: {values.min():.4g} .. {values.max():.4g}, colours over "
                              f"[{lo:.4g}, {hi:.4g}]; histogram image '{img.name}'")
        return {'FINISHED'}


_classes = (GAMER_OT_quality_check, GAMER_OT_select_finding, GAMER_OT_mesh_report, GAMER_OT_curvature)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
