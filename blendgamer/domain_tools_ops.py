"""gamer.add_enclosing_domain ("Add Enclosing Domain", Tetrahedralization panel).

A box or sphere around the selected mesh objects, in world coordinates (each object's
matrix_world applied), for "space outside the molecule" tetrahedralizations: the margin is a length
or a fraction of the largest bounding-box side, the edge length defaults to the enclosed surfaces'
mean edge length, and every face carries the domain's own marker (the gamer_marker attribute plus a
boundary "Enclosing Domain" in the object's boundary list). The result is a new object with an
identity transform; the selected objects are not changed. Thin: pygamer.enclosing_box /
enclosing_sphere do the work. On failure nothing is added.
"""
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty
from bpy.types import Operator

from . import _pygamer, mesh_io, metadata
from .import_ops import typed

SHAPES = (
    ('BOX', "Box", "Axis-aligned box"),
    ('SPHERE', "Sphere", "Geodesic sphere around the centre of the bounding box"),
)
BOUNDARY_NAME = "Enclosing Domain"
BOUNDARY_COLOR = (0.25, 0.55, 0.9, 1.0)


def _selected_meshes(context):
    return sorted((o for o in context.selected_objects if o.type == 'MESH'), key=lambda o: o.name)


def used_markers(objects):
    """Every face marker value on the given mesh objects (set of int)."""
    used = set()
    for obj in objects:
        used.update(int(v) for v in set(mesh_io.read_markers(obj.data).tolist()))
        used.update(b.applied_marker for b in obj.gamer.boundaries)
    return used


class GAMER_OT_add_enclosing_domain(Operator):
    """Add a closed box or sphere around the selected mesh objects (world coordinates), with its
    own face marker and an edge length matching the enclosed surfaces"""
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
        name="Edge Length", description="Target edge length of the domain's triangles (0: the "
        "mean edge length of the selected surfaces)", default=0.0, min=0.0, soft_max=100.0,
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
        self.report({'ERROR'}, f"Add Enclosing Domain: {message}")
        return {'CANCELLED'}

    def execute(self, context):
        objects = _selected_meshes(context)
        try:
            pygamer = _pygamer.load()
        except _pygamer.PygamerUnavailable as exc:
            return self._fail(str(exc))
        try:
            surfaces = []
            for obj in objects:
                arrays = mesh_io.read_mesh(obj, world=True)
                if not len(arrays.faces):
                    raise mesh_io.MeshIOError(f"object '{obj.name}' has no faces")
                surfaces.append((arrays.vertices, arrays.faces))
            if self.auto_marker:
                marker = max([v for v in used_markers(objects) if v > 0], default=0) + 1
            else:
                marker = self.marker
            if marker == 0:
                raise ValueError("marker 0 means unmarked: give the domain a non-zero marker")
            fn = pygamer.enclosing_box if self.shape == 'BOX' else pygamer.enclosing_sphere
            mesh, stats = fn(surfaces, margin=typed(self.margin), relative=self.relative,
                             edge_length=typed(self.edge_length), marker=marker,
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
            f"edge length {stats['mean_edge']:.4g} (target {stats['edge_length']:.4g}), "
            f"{mesh.n_faces} triangles with marker {marker}"))
        return {'FINISHED'}


_classes = (GAMER_OT_add_enclosing_domain,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
