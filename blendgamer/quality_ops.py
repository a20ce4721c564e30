"""Mesh Quality operators: the individual checks and their findings list, the mesh report, and
curvature as a POINT attribute shown through a colour attribute and a histogram image.

Thin: read the mesh through mesh_io, call pygamer, store results (findings on the object,
attributes on the mesh), report. Failures report an error and leave the mesh as it was."""
import os
import tempfile

import bmesh
import bpy
import numpy as np
from bpy.props import EnumProperty, IntProperty
from bpy.types import Operator

from . import _pygamer, colormap, mesh_io, viewport_display
from .quality_props import CHECK_ITEMS, SIGNED

_DOMAIN_MODE = {'VERT': (True, False, False), 'EDGE': (False, True, False), 'FACE': (False, False, True)}


def _indices(finding):
    return np.array([int(x) for x in finding.indices.split()], dtype=np.int64)


def select_finding(context, obj, finding):
    """Selects exactly the finding's elements (and nothing else). In Edit Mode through bmesh; in
    Object Mode through the mesh flags, which Edit Mode shows when entered."""
    idx = _indices(finding)
    context.tool_settings.mesh_select_mode = _DOMAIN_MODE[finding.domain]
    me = obj.data
    if obj.mode == 'EDIT':
        bm = bmesh.from_edit_mesh(me)
        bm.select_mode = {finding.domain}
        for seq in (bm.verts, bm.edges, bm.faces):
            for elem in seq:
                elem.select = False
        seq = {'VERT': bm.verts, 'EDGE': bm.edges, 'FACE': bm.faces}[finding.domain]
        seq.ensure_lookup_table()
        for i in idx:
            if not seq[int(i)].hide:
                seq[int(i)].select_set(True)
        bm.select_flush_mode()
        bmesh.update_edit_mesh(me)
        return
    masks = {d: np.zeros(n, dtype=bool) for d, n in
             (('VERT', len(me.vertices)), ('EDGE', len(me.edges)), ('FACE', len(me.polygons)))}
    masks[finding.domain][idx] = True
    if finding.domain == 'EDGE':
        masks['VERT'][mesh_io.edge_vertices(obj)[idx].ravel()] = True
    elif finding.domain == 'FACE':
        for p in idx:
            masks['VERT'][list(me.polygons[int(p)].vertices)] = True
    mesh_io.write_selection(obj, masks['VERT'], masks['EDGE'], masks['FACE'])


def _load(op):
    try:
        return _pygamer.load()
    except _pygamer.PygamerUnavailable as exc:
        op.report({'ERROR'}, str(exc))
        return None


def _mesh(op, obj, pygamer):
    arrays = mesh_io.read_mesh(obj, triangulate=True)
    if len(arrays.faces) == 0:
        raise mesh_io.MeshIOError(f"mesh '{obj.data.name}' has no faces")
    mesh = pygamer.SurfaceMesh.from_arrays(arrays.vertices, arrays.faces, arrays.markers)
    return arrays, mesh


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


class GAMER_OT_quality_check(Operator):
    """Run a mesh quality check on the active mesh and list what it finds (click a finding to
    select its elements in Edit Mode)"""
    bl_idname = "gamer.quality_check"
    bl_label = "Quality Check"
    bl_options = {'REGISTER', 'UNDO'}

    check: EnumProperty(name="Check", description="Which check to run", items=CHECK_ITEMS, default='ALL')

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None or obj.type != 'MESH':
            cls.poll_message_set("Select a mesh object")
            return False
        return True

    def execute(self, context):
        obj = context.active_object
        pygamer = _load(self)
        if pygamer is None:
            return {'CANCELLED'}
        try:
            arrays, mesh = _mesh(self, obj, pygamer)
            summary = run_checks(obj, arrays, mesh, pygamer, context.scene.gamer_quality, self.check)
        except (mesh_io.MeshIOError, pygamer.MeshError, ValueError) as exc:
            self.report({'ERROR'}, f"Quality check: {exc}")
            return {'CANCELLED'}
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


class GAMER_OT_mesh_report(Operator):
    """Write the full mesh report of the active mesh (JSON, text and PNG plots) next to the
    path stem in the panel"""
    bl_idname = "gamer.mesh_report"
    bl_label = "Generate Mesh Report"
    bl_options = {'REGISTER'}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == 'MESH'

    def execute(self, context):
        obj = context.active_object
        settings = context.scene.gamer_quality
        pygamer = _load(self)
        if pygamer is None:
            return {'CANCELLED'}
        stem = bpy.path.abspath(settings.report_path)
        if settings.report_path.startswith("//") and not bpy.data.filepath:
            stem = os.path.join(tempfile.gettempdir(), os.path.basename(settings.report_path[2:]) or "gamer_report")
        try:
            _, mesh = _mesh(self, obj, pygamer)
            r = pygamer.report(mesh, quality={"min_angle_deg": settings.min_angle,
                                              "max_angle_deg": settings.max_angle,
                                              "wagon_wheel_valence": settings.wagon_wheel_valence,
                                              "degeneracy_tolerance": settings.degeneracy_tolerance},
                               curvature_methods=(settings.curvature_method,))
            os.makedirs(os.path.dirname(os.path.abspath(stem)), exist_ok=True)
            paths = list(pygamer.write_report(r, stem)) + pygamer.plot_report(r, stem)
        except (mesh_io.MeshIOError, pygamer.MeshError, ValueError, OSError) as exc:
            self.report({'ERROR'}, f"Mesh report: {exc}")
            return {'CANCELLED'}
        obj.gamer_findings.summary = f"report written: {paths[0]}"
        self.report({'INFO'}, f"Mesh report of '{obj.name}' written to {', '.join(paths)}")
        return {'FINISHED'}


class GAMER_OT_curvature(Operator):
    """Compute curvature of the active mesh, store it as a float POINT attribute, show it as a
    colour attribute and its histogram as an image"""
    bl_idname = "gamer.curvature"
    bl_label = "Compute Curvature"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == 'MESH'

    def execute(self, context):
        obj = context.active_object
        s = context.scene.gamer_quality
        pygamer = _load(self)
        if pygamer is None:
            return {'CANCELLED'}
        was_edit = obj.mode == 'EDIT'
        try:
            arrays = mesh_io.read_mesh(obj, world=True, triangulate=True)
            if len(arrays.faces) == 0:
                raise mesh_io.MeshIOError(f"mesh '{obj.data.name}' has no faces")
            mesh = pygamer.SurfaceMesh.from_arrays(arrays.vertices, arrays.faces)
            c = pygamer.curvature(mesh, method=s.curvature_method, smoothing_passes=s.smoothing_passes)
            values = np.asarray(c[s.curvature_quantity], dtype=np.float64)
            signed = s.curvature_quantity in SIGNED
            lo, hi = colormap.value_range(values, s.range_mode, s.percentile_low, s.percentile_high,
                                          (s.fixed_min, s.fixed_max), signed)
            rgba = colormap.colors(values, lo, hi, signed)
            png = os.path.join(tempfile.gettempdir(), f"gamer_histogram_{os.getpid()}.png")
            pygamer.plot_values_histogram(values, png, label=f"{s.curvature_quantity} curvature ({s.curvature_method})",
                                          signed=signed)
            if s.histogram_path:
                pygamer.plot_values_histogram(values, bpy.path.abspath(s.histogram_path),
                                              label=f"{s.curvature_quantity} curvature ({s.curvature_method})",
                                              signed=signed)
        except (mesh_io.MeshIOError, pygamer.MeshError, ValueError, OSError) as exc:
            self.report({'ERROR'}, f"Curvature: {exc}")
            return {'CANCELLED'}
        if was_edit:
            bpy.ops.object.mode_set(mode='OBJECT')
        try:
            me = obj.data
            name = f"gamer_{s.curvature_method}_{s.curvature_quantity}"
            attr = mesh_io.attribute(me, name, 'FLOAT', 'POINT')
            attr.data.foreach_set("value", values.astype(np.float32))
            col = mesh_io.color_attribute(me, "gamer_curvature_color", 'FLOAT_COLOR', 'POINT')
            col.data.foreach_set("color", rgba.ravel())
            if hasattr(me.color_attributes, "active_color"):
                me.color_attributes.active_color = col
            me.update()
        finally:
            if was_edit:
                bpy.ops.object.mode_set(mode='EDIT')
        img = viewport_display.show_histogram_image(context, png, "GAMer Curvature Histogram")
        for space in viewport_display.view3d_spaces(context):
            if space.shading.type == 'SOLID':
                space.shading.color_type = 'VERTEX'
        self.report({'INFO'}, f"{name}: {values.min():.4g} .. {values.max():.4g}, colours over "
                              f"[{lo:.4g}, {hi:.4g}]; histogram image '{img.name}'")
        return {'FINISHED'}


_classes = (GAMER_OT_quality_check, GAMER_OT_select_finding, GAMER_OT_mesh_report, GAMER_OT_curvature)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
