"""Shared base of the Surface Mesh Conditioning operators (coarsen_ops, smooth_ops).

An operator subclasses _MeshOperator and implements
    work(self) -> callable(pygamer, mesh, mask, progress) -> (stats, selection mask or None);
                  work reads the operator's properties (main thread), the callable it returns
                  runs in a worker thread during a modal run and so uses only its arguments;
    summary(self, obj, stats) -> the one-line report;
    details(self, stats) -> the extra report lines of the Verbose option (per iteration or pass,
                  vertex counts, kept vertices with their reasons).
Operators with advanced options also subclass _RedoPanel, which lays out their redo panel.
Object Mode works on the whole mesh; Edit Mode only on the selected vertices (the selection is the
pygamer mask). Markers (the gamer_marker face attribute) are carried through. From a button the
operators run modal (background_job: worker thread, progress in the status bar, Esc or right-click
cancels); from scripts and the redo panel synchronously. On any failure or cancellation the mesh
is left exactly as it was: nothing is written before pygamer succeeded.
"""
import numpy as np
from bpy.props import BoolProperty

from . import _pygamer, fix_hints, mesh_io, metadata, polls
from .background_job import BackgroundOperator, Job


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


class _RedoPanel:
    """Redo panel of an operator with advanced options: main_options, an Advanced toggle, and
    when it is on advanced_options and Verbose. active_when maps an option to the switch without
    which it has no effect (its row is greyed out while the switch is off)."""
    main_options = ()
    advanced_options = ()
    active_when = {}

    show_advanced: BoolProperty(name="Advanced", description="Show the advanced options",
                                default=False, options={'SKIP_SAVE'})

    def draw(self, context):
        col = self.layout.column()
        for name in self.main_options + ("show_advanced",):
            row = col.row()
            row.prop(self, name)
            if name in self.active_when:
                row.enabled = getattr(self, self.active_when[name])
        if self.show_advanced:
            for name in self.advanced_options + ("verbose",):
                col.prop(self, name)


class _MeshOperator(BackgroundOperator):
    """Shared poll, read, progress, write-back, selection and reports of the conditioning operators."""
    bl_options = {'REGISTER', 'UNDO'}
    needs_selection = True  # Edit Mode: the selection is the mask, so an empty one is an error

    verbose: BoolProperty(name="Verbose", description="Report the details (per iteration or pass, "
                          "vertex counts, kept vertices with their reasons) to the Info log, not "
                          "only the one-line summary (advanced)", default=False)

    @classmethod
    def poll(cls, context):
        return polls.active_mesh(cls, context, writable=True)

    def _fail(self, message):
        self.report({'ERROR'}, f"{self.bl_label}: {fix_hints.in_blender(message)}")
        return {'CANCELLED'}

    def work(self):
        raise NotImplementedError

    def summary(self, obj, stats):
        raise NotImplementedError

    def details(self, stats):
        raise NotImplementedError

    def start_job(self, context):
        obj = context.active_object
        try:
            pygamer = _pygamer.load()
        except _pygamer.PygamerUnavailable as exc:
            return self._fail(str(exc))
        try:
            arrays, mesh = mesh_io.read_surface(obj, pygamer)
        except (mesh_io.MeshIOError, pygamer.MeshError, ValueError) as exc:
            return self._fail(str(exc))
        mask = arrays.vertex_selection.copy() if obj.mode == 'EDIT' else None
        if mask is not None and self.needs_selection and not mask.any():
            return self._fail("no vertex is selected (Edit Mode works on the selection)")
        self._pygamer, self._object_name = pygamer, obj.name
        self._min_angle_before = min_angle_deg(arrays.vertices, arrays.faces)
        self._vertices_before = len(arrays.vertices)
        call = self.work()
        return Job(f"{self.bl_label} '{obj.name}'",
                   lambda progress: (mesh, call(pygamer, mesh, mask, progress)))

    def finish_job(self, context, job):
        pygamer = self._pygamer
        if isinstance(job.error, pygamer.Cancelled):
            self.report({'WARNING'}, f"{self.bl_label}: cancelled, mesh unchanged")
            return {'CANCELLED'}
        if isinstance(job.error, (pygamer.MeshError, ValueError)):
            return self._fail(str(job.error))
        if job.error is not None:
            raise job.error
        mesh, (stats, select) = job.result
        V, F, M = mesh.vertices, mesh.faces, mesh.markers
        self._vertices_after = len(V)
        obj = context.scene.objects[self._object_name]
        with mesh_io.object_mode(obj) as edit:
            mesh_io.write_mesh(obj, V, F, M)
            if edit and select is not None:
                select_vertices(context, obj, select)
        metadata.stamp(obj)
        if self.verbose:  # the details first, so the status bar ends on the summary
            for line in self.details(stats):
                self.report({'INFO'}, f"{self.bl_label}: {line}")
        self.report({'INFO'}, self.summary(obj, stats))
        return {'FINISHED'}
