"""gamer.add_enclosing_domain ("Add Enclosing Domain", Tetrahedralization panel).

A box or sphere around the selected mesh objects, in world coordinates (each object's
matrix_world applied), for "space outside the molecule" tetrahedralizations: the margin is a length
or a fraction of the largest bounding-box side, the edge length is automatic by default (below),
and every face carries the domain's own marker (the gamer_marker attribute plus a
boundary "Enclosing Domain" in the object's boundary list). The result is a new object with an
identity transform; the selected objects are not changed. Thin: pygamer.enclosing_box /
enclosing_sphere do the work. On failure nothing is added.

Automatic edge length: the domain's largest extent (box: its longest side; sphere: its diameter)
divided by AUTO_DIVISIONS, but never finer than the selected surfaces' mean edge. A solvent or
cytosol box needs no more than that: TetGen grades the tetrahedra from the fine inner surfaces out
to the coarse box. (The enclosed surfaces' own mean edge, the core's default, gave a 1 A protein a
box of 400,000 triangles.)
"""
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty
from bpy.types import Operator
import numpy as np

from . import _pygamer, fix_hints, mesh_io, metadata
from .typed_values import typed

SHAPES = (
    ('BOX', "Box", "Axis-aligned box"),
    ('SPHERE', "Sphere", "Geodesic sphere around the centre of the bounding box"),
)
BOUNDARY_NAME = "Enclosing Domain"
BOUNDARY_COLOR = (0.25, 0.55, 0.9, 1.0)
AUTO_DIVISIONS = 20        # automatic edge length: edges along the domain's largest extent


def _selected_meshes(context):
    return sorted((o for o in context.selected_objects if o.type == 'MESH'), key=lambda o: o.name)


def _mean_edge(vertices, faces):
    """Mean length of the triangle edges (each interior edge counted from both sides)."""
    e = vertices[faces] - vertices[np.roll(faces, -1, axis=1)]
    return float(np.linalg.norm(e, axis=2).mean())


def automatic_edge_length(surfaces, shape, margin, relative):
    """The automatic target edge length (module docstring) for [(vertices, faces)] in world
    coordinates and the operator's margin settings."""
    points = np.vstack([v for v, _ in surfaces])
    lo, hi = points.min(0), points.max(0)
    gap = margin * float((hi - lo).max()) if relative else margin
    if shape == 'BOX':
        extent = float((hi - lo).max()) + 2 * gap
    else:
        extent = 2 * (float(np.linalg.norm(points - (lo + hi) / 2, axis=1).max()) + gap)
    n_edges = sum(len(f) for _, f in surfaces)
    surface_edge = sum(_mean_edge(v, f) * len(f) for v, f in surfaces) / n_edges
    return max(extent / AUTO_DIVISIONS, surface_edge)


def used_markers(objects):
    """Every face marker value on the given mesh objects (set of int)."""
    used = set()
    for obj in objects:
        used.update(int(v) for v in set(mesh_io.read_markers(obj.data).tolist()))
        used.update(b.applied_marker for b in obj.gamer.boundaries)
    return used


class GAMER_OT_add_enclosing_domain(Operator):
    """Add a closed box or sphere around the selected mesh objects (world coordinates), with its
    own face marker; its triangles are coarse (automatic edge length) unless an edge length is
    given"""
    bl_idname = "gamer.add_enclosing_domain"
    bl_label = "Add Enclosing Domain"
    bl_options = {'REGISTER', 'UNDO'}

    shape: EnumProperty(name="Shape", description="Shape of the enclosing domain", items=SHAPES,
                        default='BOX')
    relative: BoolProperty(
        name="Relative Margin", description="The margin is a fraction of the largest side of "
        "the selection's bounding box (off: a length in scene units)", default=True)
    margin: FloatProperty(
        name="Margin", description="Gap between the selected surfaces and the domain (a fraction "
        "with Relative Margin, else a length)", default=0.5, min=0.0, soft_max=10.0, precision=3,
        step=10)
    edge_length: FloatProperty(
        name="Edge Length", description="Target edge length of the domain's triangles (0: "
        f"automatic, the domain's largest side / {AUTO_DIVISIONS} but at least the selected "
        "surfaces' mean edge)", default=0.0, min=0.0, soft_max=100.0,
        precision=4, step=10)
    auto_marker: BoolProperty(
        name="Automatic Marker", description="Use one more than the largest marker on the "
        "selected objects (at least 1)", default=True)
    marker: IntProperty(
        name="Marker", description="Face marker of the domain's surface (not 0 = unmarked)",
        default=1, min=-(2**31 - 1), max=2**31 - 1)

    @classmethod
    def poll(cls, context):
        if not _selected_meshes(context):
            cls.poll_message_set("Select the mesh objects to enclose")
            return False
        return metadata.poll_writable(cls)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "shape")
        layout.prop(self, "relative")
        layout.prop(self, "margin")
        layout.prop(self, "edge_length")
        layout.prop(self, "auto_marker")
        row = layout.row()
        row.active = not self.auto_marker
        row.prop(self, "marker")

    def _fail(self, message):
        self.report({'ERROR'}, f"Add Enclosing Domain: {fix_hints.in_blender(message)}")
        return {'CANCELLED'}

    def execute(self, context):
        objects = _selected_meshes(context)
        try:
            pygamer = _pygamer.load()
        except _pygamer.PygamerUnavailable as exc:
            return self._fail(str(exc))
        try:
            surfaces = [(a.vertices, a.faces) for a in
                        (mesh_io.read_triangles(obj, world=True) for obj in objects)]
            if self.auto_marker:
                marker = max([v for v in used_markers(objects) if v > 0], default=0) + 1
            else:
                marker = self.marker
            if marker == 0:
                raise ValueError("marker 0 means unmarked: give the domain a non-zero marker")
            margin = typed(self.margin)
            edge = typed(self.edge_length) or automatic_edge_length(
                surfaces, self.shape, margin, self.relative)
            fn = pygamer.enclosing_box if self.shape == 'BOX' else pygamer.enclosing_sphere
            mesh, stats = fn(surfaces, margin=margin, relative=self.relative,
                             edge_length=edge, marker=marker,
                             return_stats=True)
            name = "Enclosing Box" if self.shape == 'BOX' else "Enclosing Sphere"
            domain = mesh_io.new_object(name, mesh.vertices, mesh.faces, mesh.markers,
                                        collection=context.collection)
        except (pygamer.MeshError, ValueError, TypeError, mesh_io.MeshIOError) as exc:
            return self._fail(str(exc))

        b = domain.gamer.boundaries.add()
        b.applied_marker = marker          # first, so the marker update sees no change
        b.marker = marker
        b.name = BOUNDARY_NAME
        b.color = BOUNDARY_COLOR
        metadata.stamp(domain)
        for other in context.view_layer.objects:
            other.select_set(False)
        domain.select_set(True)
        context.view_layer.objects.active = domain
        names = ", ".join(o.name for o in objects)
        self.report({'INFO'}, (
            f"{domain.name}: {self.shape.lower()} around {names}, margin {stats['margin']:.4g}, "
            f"edge length {stats['mean_edge']:.4g} (target {stats['edge_length']:.4g}"
            f"{', automatic' if not self.edge_length else ''}), "
            f"{mesh.n_faces} triangles with marker {marker}"))
        return {'FINISHED'}


_classes = (GAMER_OT_add_enclosing_domain,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
