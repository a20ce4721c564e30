"""Topology operators: gamer.check_topology ("Check Topology").

Thin: read the active mesh through mesh_io, ask pygamer for the topology, store the summary on the
object (Object.gamer.topology, shown by the Mesh Quality panel), report it, and in Edit Mode select
the offending vertices and edges. On any failure the mesh is left exactly as it was.
"""
import bpy
import numpy as np
from bpy.props import BoolProperty
from bpy.types import Operator

from . import _pygamer, mesh_io, metadata
from .text import plural
from .properties import ngon_property


def summary_text(name, topo, n_triangulated=0, duplicates=0):
    """One line describing a pygamer topology dict (the INFO report of Check Topology)."""
    parts = [plural(int(topo["components"]), "component")]
    if topo["closed"]:
        parts.append("closed")
    else:
        parts.append(plural(len(topo["boundary_edges"]), "boundary edge"))
    if topo["manifold"]:
        parts.append("manifold")
    else:
        parts.append(plural(len(topo["nonmanifold_edges"]), "non-manifold edge"))
        parts.append(plural(len(topo["nonmanifold_vertices"]), "non-manifold vertex",
                            "non-manifold vertices"))
    if len(topo["isolated_vertices"]):
        parts.append(plural(len(topo["isolated_vertices"]), "isolated vertex", "isolated vertices"))
    if topo["consistently_oriented"]:
        parts.append("consistently oriented")
    elif topo["orientable"]:
        parts.append(f"orientable but {plural(len(topo['inconsistent_edges']), 'edge')} "
                     "wound inconsistently")
    else:
        parts.append("not orientable")
    parts.append(f"Euler characteristic {int(topo['euler_characteristic'])}")
    counts = (f"{topo['n_vertices']} vertices, {topo['n_edges']} edges, "
              f"{topo['n_faces']} triangles")
    if n_triangulated:
        counts += f"; {plural(n_triangulated, 'polygon')} triangulated for the check"
    if duplicates:
        counts += f"; {plural(duplicates, 'duplicate face')} ignored"
    return f"{name}: " + ", ".join(parts) + f" ({counts})"


def _store(report, mesh_name, topo, n_triangulated, duplicates):
    report.checked = True
    report.error = ""
    report.mesh_name = mesh_name
    report.n_vertices = int(topo["n_vertices"])
    report.n_edges = int(topo["n_edges"])
    report.n_faces = int(topo["n_faces"])
    report.n_triangulated = int(n_triangulated)
    report.duplicate_faces = int(duplicates)
    report.components = int(topo["components"])
    report.boundary_edges = len(topo["boundary_edges"])
    report.nonmanifold_edges = len(topo["nonmanifold_edges"])
    report.nonmanifold_vertices = len(topo["nonmanifold_vertices"])
    report.isolated_vertices = len(topo["isolated_vertices"])
    report.inconsistent_edges = len(topo["inconsistent_edges"])
    report.euler_characteristic = int(topo["euler_characteristic"])
    report.orientable = bool(topo["orientable"])
    report.consistently_oriented = bool(topo["consistently_oriented"])
    report.closed = bool(topo["closed"])
    report.manifold = bool(topo["manifold"])


def offender_masks(obj, topo):
    """Vertex and edge masks of everything Check Topology reports, for the Blender selection.

    Edges: boundary, non-manifold and inconsistently wound ones (as Blender edge indices).
    Vertices: their end points, non-manifold (bow-tie) vertices and isolated vertices.
    Hidden vertices and edges are left out."""
    me = obj.data
    pairs = [np.asarray(topo[k], dtype=np.int64).reshape(-1, 2)
             for k in ("boundary_edges", "nonmanifold_edges", "inconsistent_edges")]
    pairs = np.concatenate(pairs)
    vmask = np.zeros(len(me.vertices), dtype=bool)
    vmask[pairs.ravel()] = True
    vmask[np.asarray(topo["nonmanifold_vertices"], dtype=np.int64)] = True
    vmask[np.asarray(topo["isolated_vertices"], dtype=np.int64)] = True
    emask = np.zeros(len(me.edges), dtype=bool)
    emask[mesh_io.edge_indices(obj, pairs)] = True
    # Hidden elements stay unselected (Blender never selects what it hides).
    vhide, ehide = mesh_io.hidden_masks(obj)
    return vmask & ~vhide, emask & ~ehide


class GAMER_OT_check_topology(Operator):
    """Report components, boundary and non-manifold edges and vertices, orientability and the
    Euler characteristic of the active mesh; in Edit Mode, select the problems"""
    bl_idname = "gamer.check_topology"
    bl_label = "Check Topology"
    bl_options = {'REGISTER', 'UNDO'}

    ngon_handling: ngon_property()
    select_offenders: BoolProperty(
        name="Select Problems",
        description="In Edit Mode, select the boundary, non-manifold, isolated and "
                    "inconsistently wound vertices and edges", default=True)

    @classmethod
    def poll(cls, context):
        if context.active_object is None:
            cls.poll_message_set("No active object: select a mesh object")
            return False
        return metadata.poll_writable(cls)  # it stores its report on the object

    def _fail(self, obj, message):
        if obj is not None:
            obj.gamer.topology.checked = False
            obj.gamer.topology.error = message
        self.report({'ERROR'}, f"Check Topology: {message}")
        return {'CANCELLED'}

    def execute(self, context):
        obj = context.active_object
        if obj.type != 'MESH':
            return self._fail(obj, f"object '{obj.name}' is a {obj.type.lower()}, not a mesh")
        try:
            pygamer = _pygamer.load()
        except _pygamer.PygamerUnavailable as exc:
            return self._fail(obj, str(exc))
        try:
            arrays = mesh_io.read_triangles(obj, triangulate=self.ngon_handling == 'TRIANGULATE')
            mesh, build = pygamer.SurfaceMesh.from_arrays(
                arrays.vertices, arrays.faces, arrays.markers, return_report=True)
            topo = mesh.topology()
            duplicates = int(build["duplicate_faces_dropped"])
        except (mesh_io.MeshIOError, pygamer.MeshError, ValueError) as exc:
            return self._fail(obj, str(exc))

        if obj.mode == 'EDIT' and self.select_offenders:
            vmask, emask = offender_masks(obj, topo)
            # Edge select mode shows exactly the reported edges (entering Edit Mode in vertex
            # mode would also select every edge between two reported vertices); vertex mode
            # when only vertices are reported. Set before Edit Mode is re-entered, which
            # flushes the selection according to the mode.
            only_vertices = not emask.any()
            context.tool_settings.mesh_select_mode = (only_vertices, not only_vertices, False)
            with mesh_io.object_mode(obj):
                mesh_io.write_selection(obj, vmask, emask,
                                        np.zeros(len(obj.data.polygons), dtype=bool))

        _store(obj.gamer.topology, obj.data.name, topo, arrays.n_triangulated, duplicates)
        self.report({'INFO'}, summary_text(obj.name, topo, arrays.n_triangulated, duplicates))
        return {'FINISHED'}


_classes = (GAMER_OT_check_topology,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
