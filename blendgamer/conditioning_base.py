"""Shared base of the Surface Mesh Conditioning operators (coarsen_ops, smooth_ops).

An operator subclasses _MeshOperator and implements run(pygamer, mesh, mask) and summary(obj, stats).
Object Mode works on the whole mesh; Edit Mode only on the selected vertices (the selection is the
pygamer mask). Markers (the gamer_marker face attribute) are carried through. pygamer's progress
callback drives Blender's progress indicator (window_manager.progress_begin/update/end). On any
failure the mesh is left exactly as it was: nothing is written before pygamer succeeded.
"""
import bpy
import numpy as np

from . import _pygamer, mesh_io, metadata


def select_vertices(context, obj, vmask):
    """Selects exactly these vertices (with the edges and faces between them), vertex mode."""
    me = obj.data
    ev = mesh_io.edge_vertices(obj)
    emask = vmask[ev].all(axis=1) if len(ev) else np.zeros(0, dtype=bool)
    loops = np.empty(len(me.loops), dtype=np.int32)
    me.loops.foreach_get("vertex_index", loops)
    starts = np.empty(len(me.polygons), dtype=np.int32)
    me.polygons.foreach_get("loop_start", starts)
    fmask = np.logical_and.reduceat(vmask[loops], starts) if len(starts) else np.zeros(0, dtype=bool)
    context.tool_settings.mesh_select_mode = (True, False, False)
    mesh_io.write_selection(obj, vmask, emask, fmask)


def min_angle_deg(V, F):
    """Smallest corner angle (degrees) of the triangles F over the vertices V, for reports."""
    if len(F) == 0:
        return float("nan")
    P = np.asarray(V, dtype=float)[np.asarray(F)]
    best = np.inf
    for i in range(3):
        a = P[:, (i + 1) % 3] - P[:, i]
        b = P[:, (i + 2) % 3] - P[:, i]
        ang = np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), (a * b).sum(axis=1))
        best = min(best, float(ang.min()))
    return float(np.degrees(best))


class _MeshOperator:
    """Shared poll, read, progress, write-back and selection of the conditioning operators."""
    bl_options = {'REGISTER', 'UNDO'}
    needs_selection = True  # Edit Mode: the selection is the mask, so an empty one is an error

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None or obj.type != 'MESH':
            cls.poll_message_set("Select a mesh object")
            return False
        return metadata.poll_writable(cls)

    def _fail(self, message):
        self.report({'ERROR'}, f"{self.bl_label}: {message}")
        return {'CANCELLED'}

    def run(self, pygamer, mesh, mask):  # returns (stats, selection mask over output rows or None)
        raise NotImplementedError

    def summary(self, obj, stats):
        raise NotImplementedError

    def progress(self, fraction, message):
        """pygamer progress callback: moves Blender's progress indicator (0..100)."""
        wm = getattr(self, "_wm", None)
        if wm is not None:
            wm.progress_update(int(100 * min(max(fraction, 0.0), 1.0)))
        return True

    def execute(self, context):
        obj = context.active_object
        try:
            pygamer = _pygamer.load()
        except _pygamer.PygamerUnavailable as exc:
            return self._fail(str(exc))
        edit = obj.mode == 'EDIT'
        self._wm = context.window_manager
        self._wm.progress_begin(0, 100)
        try:
            arrays = mesh_io.read_mesh(obj)
            if len(arrays.faces) == 0:
                raise mesh_io.MeshIOError(f"mesh '{obj.data.name}' has no faces")
            mesh = pygamer.SurfaceMesh.from_arrays(arrays.vertices, arrays.faces, arrays.markers)
            mask = arrays.vertex_selection.copy() if edit else None
            if mask is not None and self.needs_selection and not mask.any():
                raise mesh_io.MeshIOError("no vertex is selected (Edit Mode works on the selection)")
            self._min_angle_before = min_angle_deg(arrays.vertices, arrays.faces)
            self._vertices_before = len(arrays.vertices)
            stats, select = self.run(pygamer, mesh, mask)
            V, F, M = mesh.vertices, mesh.faces, mesh.markers
        except pygamer.Cancelled:
            self.report({'WARNING'}, f"{self.bl_label}: cancelled, mesh unchanged")
            return {'CANCELLED'}
        except (mesh_io.MeshIOError, pygamer.MeshError, ValueError) as exc:
            return self._fail(str(exc))
        finally:
            self._wm.progress_end()
            self._wm = None
        if edit:
            bpy.ops.object.mode_set(mode='OBJECT')
        try:
            mesh_io.write_mesh(obj, V, F, M)
            if edit and select is not None:
                select_vertices(context, obj, select)
        finally:
            if edit:
                bpy.ops.object.mode_set(mode='EDIT')
        metadata.stamp(obj)
        self.report({'INFO'}, self.summary(obj, stats))
        return {'FINISHED'}
