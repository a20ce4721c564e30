"""Cut-away operators: gamer.tet_cutaway ("Show Cut-Away") and gamer.tet_cutaway_update
("Update Cut").

The tetrahedra of the last Tetrahedralize run (tet_ops.last_result, in memory; after the .blend
was opened again, read back from the DOLFIN XML file the run wrote) behind the plane of an Empty are shown as the mesh object Scene.gamer_cutaway.cut_object, in world coordinates
in the collection of the loaded result: the faces of the kept tetrahedra that no two kept ones
share, so every cell behind the plane shows whole. Each face carries its cell's min dihedral angle
(FLOAT gamer_min_dihedral), region (INT gamer_region) and index (INT gamer_cell) on the FACE domain,
and its colour in the CORNER colour attribute gamer_cutaway_color. The numbers come from
tet_cutaway.TetCutaway, built once per mesh; tet_cutaway_live.py re-cuts when the plane moves.
On failure the status line says why and the objects are left as they were.
"""
import contextlib
import os
import tempfile

import bpy
import numpy as np
from bpy.types import Operator

from . import _pygamer, metadata, mesh_io, tet_ops, viewport_display
from .domain_props import domain_settings, scene_domains
from .tet_cutaway import TetCutaway, compact

PLANE_NAME = "GAMer Cut Plane"
COLOR_ATTRIBUTE = "gamer_cutaway_color"
HISTOGRAM_IMAGE = "GAMer Tet Quality Histogram"

# The prepared mesh ({"key": what it was built from, "cut": TetCutaway, "file": the mesh file it was
# read from or None}) and the plane matrix of the last cut, which tells the live update whether the
# plane has moved since.
_cache = {"key": None, "cut": None, "file": None}
_last = {"matrix": None}


class CutawayError(ValueError):
    """The cut-away cannot be shown; the message says what to do."""


def written_mesh_file(scene):
    """The DOLFIN XML file the scene's last Tetrahedralize run wrote, if it is still there."""
    for path in scene.gamer.tet.result_files.split("; "):
        if path.endswith(".xml") and os.path.isfile(path):
            return path
    return None


def _no_progress(_fraction, _text):
    pass


def prepared_mesh(scene, progress=_no_progress):
    """The TetCutaway of the last Tetrahedralize result (built on first use): the tets in memory,
    or, after the .blend was opened again, the ones the run wrote as DOLFIN XML. Raises
    CutawayError when there are neither. progress(fraction, text) hears of each step of the
    build, which takes seconds for a million tets."""
    pygamer = _pygamer.load()
    result = tet_ops.last_result
    path = None
    if result is not None:
        key = result["mesh"]
    else:
        path = written_mesh_file(scene)
        if path is None:
            raise CutawayError("no tetrahedral mesh in memory: run Tetrahedralize first (the "
                               "tetrahedra of a run are kept until Blender closes, not in the "
                               ".blend; a run that wrote DOLFIN XML is read back from its file)")
        key = (path, os.path.getmtime(path))
    if _cache["key"] != key:
        progress(0.0, "reading the tetrahedra")
        try:
            mesh = result["mesh"] if path is None else pygamer.readDolfin(path).mesh
        except pygamer.MeshError as exc:     # FileError included
            raise CutawayError(f"the mesh file of the last run cannot be read back: {exc}") from exc
        V, T = np.asarray(mesh.vertices), np.asarray(mesh.cells)
        progress(0.1, "measuring the dihedral angles of each tetrahedron")
        quality = pygamer.tet_report.quality_report({"vertices": V, "cells": T}, per_cell=True)
        progress(0.5, "finding each tetrahedron's neighbours")
        _cache["cut"] = TetCutaway(V, T, quality["cell_min_dihedral"], mesh.cell_markers)
        _cache["key"], _cache["file"] = key, path
    return _cache["cut"]


def in_scene(obj, scene):
    """obj is set and still linked into the scene (deleting it in the viewport only unlinks it
    while a pointer property keeps it alive)."""
    return obj is not None and scene.objects.get(obj.name) is obj


def plane_frame(plane):
    """(origin, normal) in world coordinates of the Empty's XY plane. The normal is the cross
    product of its world X and Y axes, not its Z axis: a parent scaled unevenly shears the Empty,
    and a Z scale of 0 still leaves a plane. Its sign follows the side of the Empty's +Z (the
    determinant's sign, for a mirrored Empty)."""
    m = np.array(plane.matrix_world, dtype=np.float64)
    normal = np.cross(m[:3, 0], m[:3, 1])
    if not np.linalg.norm(normal) > 0:
        raise CutawayError(f"the cut plane '{plane.name}' is scaled to 0 along its X or Y axis, so "
                           "it spans no plane: give it a non-zero scale")
    return m[:3, 3], normal * (-1.0 if np.linalg.det(m[:3, :3]) < 0 else 1.0)


def matrix_key(plane):
    return tuple(round(x, 9) for row in plane.matrix_world for x in row)


def plane_has_moved(plane):
    return matrix_key(plane) != _last["matrix"]


def _new_plane(scene, cut):
    """An Empty (single arrow = its Z axis, the side cut away) at the middle of the mesh, its
    arrow towards the front view (-Y), so the front half is cut away."""
    lo, hi = cut.vertices.min(axis=0), cut.vertices.max(axis=0)
    plane = bpy.data.objects.new(PLANE_NAME, None)
    plane.empty_display_type = 'SINGLE_ARROW'
    plane.empty_display_size = 0.3 * float(np.linalg.norm(hi - lo)) or 1.0
    plane.location = (lo + hi) / 2
    plane.rotation_euler = (np.pi / 2, 0.0, 0.0)
    tet_ops.result_collection(scene).objects.link(plane)
    return plane


def _new_cut_object(scene):
    name = f"{scene.gamer.tet.file_name or 'gamer_tetmesh'}_cutaway"
    obj = bpy.data.objects.new(name, bpy.data.meshes.new(name))
    obj.show_wire = True            # the cell edges, so single tetrahedra can be told apart
    tet_ops.result_collection(scene).objects.link(obj)
    return obj


def legend_region_names(scene):
    """{region marker: domain names} for the legend: those of the last run, or, when its tets were
    read back from the file, those of the scene's domain list now."""
    result = tet_ops.last_result
    if result is not None and "region_names" in result:
        return result["region_names"]
    return tet_ops.region_names((obj.name, domain_settings(obj)) for obj in scene_domains(scene))


def write_legend(scene, cut):
    settings = scene.gamer_cutaway
    settings.legend.clear()
    for label, color, count in cut.legend(settings.color_by, legend_region_names(scene)):
        row = settings.legend.add()
        row.label, row.stored_color, row.count = label, tuple(float(c) for c in color), count
    settings.legend_title = f"All {len(cut.cells)} tets:"


def _write_cut(obj, cut, faces, cell, color_by):
    V, F = compact(cut.vertices, faces)
    mesh_io.write_mesh(obj, V, F)
    me = obj.data
    for name, kind, values in (("gamer_min_dihedral", 'FLOAT', cut.cell_min_dihedral[cell]),
                               ("gamer_region", 'INT', cut.cell_markers[cell]),
                               ("gamer_cell", 'INT', cell)):
        dtype = np.float32 if kind == 'FLOAT' else np.int32
        mesh_io.attribute(me, name, kind, 'FACE').data.foreach_set("value", values.astype(dtype))
    colors = mesh_io.color_attribute(me, COLOR_ATTRIBUTE, 'FLOAT_COLOR', 'CORNER')
    colors.data.foreach_set("color", np.repeat(cut.face_colors(cell, color_by), 3, axis=0).ravel())
    me.color_attributes.active_color = colors
    me.update()


def _set_status(settings, text, error=False):
    settings.status, settings.status_error = text, error


def update_cut(scene, make_missing=True):
    """Cuts the prepared mesh with the scene's plane into its cut-away object (made when missing
    and make_missing is set); returns (level, message). Raises CutawayError."""
    settings = scene.gamer_cutaway
    cut = prepared_mesh(scene)
    plane = settings.plane
    if plane is None:
        raise CutawayError("no cut plane: press Show Cut-Away to add one, or choose an Empty")
    if not in_scene(plane, scene):
        raise CutawayError(f"the cut plane '{plane.name}' is no longer in the scene (deleted?): "
                           "press Show Cut-Away to add a new one, or choose another Empty")
    obj = settings.cut_object
    if not in_scene(obj, scene):
        if not make_missing:
            raise CutawayError("the cut-away object was deleted: press Show Cut-Away or Update "
                               "Cut to show it again")
        obj = settings.cut_object = _new_cut_object(scene)
    if scene == bpy.context.scene:
        # matrix_world follows a location or rotation set from a script only after this, and a
        # new object joins the view layer's objects only then.
        bpy.context.view_layer.update()
    origin, normal = plane_frame(plane)
    _last["matrix"] = matrix_key(plane)
    keep = cut.kept_cells(origin, normal, settings.keep_rule)
    faces, cell = cut.shown_faces(keep)
    _write_cut(obj, cut, faces, cell, settings.color_by)
    kept = int(np.count_nonzero(keep))
    settings.kept_cells, settings.shown_faces = kept, len(faces)
    if kept == 0:
        level, text = 'WARNING', ("the plane leaves no tetrahedra behind it: move it into the "
                                  "mesh, or turn it round (its arrow points to the side cut away)")
    elif kept == len(keep):
        level, text = 'WARNING', (f"the plane misses the mesh: all {kept} tets are behind it; "
                                  "move it into the mesh")
    else:
        level, text = 'INFO', f"{kept} of {len(keep)} tets behind the plane, {len(faces)} faces"
    if _cache["file"]:
        text += f" (tets read back from {os.path.basename(_cache['file'])})"
    _set_status(settings, text)
    return level, text


def refresh(scene, make_missing=False):
    """update_cut for the live update and the settings' update callbacks: never raises, the status
    line says what went wrong; does nothing before the first Show Cut-Away."""
    settings = scene.gamer_cutaway
    if settings.cut_object is None:
        return
    if settings.plane is not None:
        # First, so that a cut that fails is not retried on every depsgraph update.
        _last["matrix"] = matrix_key(settings.plane)
    try:
        if _cache["cut"] is not None:
            write_legend(scene, _cache["cut"])
        update_cut(scene, make_missing)
    except (CutawayError, _pygamer.PygamerUnavailable) as exc:
        _set_status(settings, str(exc), error=True)


def _histogram_image(context, cut):
    pygamer = _pygamer.load()
    png = os.path.join(tempfile.gettempdir(), f"gamer_tet_histogram_{os.getpid()}.png")
    pygamer.plot_values_histogram(cut.cell_min_dihedral, png, bins=36, lo_pct=0.0, hi_pct=100.0,
                                  label="min dihedral angle of each tetrahedron (degrees)",
                                  title=f"Min dihedral angle of {len(cut.cells)} tetrahedra")
    return viewport_display.show_histogram_image(context, png, HISTOGRAM_IMAGE)


@contextlib.contextmanager
def cursor_progress(context):
    """A progress(fraction, text) for show() that drives the window's cursor progress counter,
    which a blocking operator can update (nothing shows in the background)."""
    wm = context.window_manager
    wm.progress_begin(0, 100)
    try:
        yield lambda fraction, _text: wm.progress_update(round(100 * fraction))
    finally:
        wm.progress_end()


def show(context, progress=_no_progress):
    """Shows the cut-away (Show Cut-Away): prepares the mesh, adds a plane when none is set, cuts,
    writes the legend and the histogram image, hides the boundary object (the cut-away holds its
    faces) and selects the plane, ready to move. progress(fraction, text) hears of each step.
    Returns (level, message); raises CutawayError."""
    scene = context.scene
    settings = scene.gamer_cutaway
    cut = prepared_mesh(scene, progress)
    if not in_scene(settings.plane, scene):
        settings.plane = _new_plane(scene, cut)
    write_legend(scene, cut)
    progress(0.8, "cutting")
    level, text = update_cut(scene)
    progress(0.9, "drawing the quality histogram")
    _histogram_image(context, cut)
    viewport_display.show_attribute_colors(context)
    boundary = bpy.data.objects.get(tet_ops.last_result.get("object") or "")
    if boundary is not None and context.view_layer.objects.get(boundary.name) is not None:
        boundary.hide_set(True)
    plane = settings.plane
    if context.view_layer.objects.get(plane.name) is not None:
        for obj in context.view_layer.objects.selected:
            obj.select_set(False)
        plane.select_set(True)
        context.view_layer.objects.active = plane
    metadata.stamp(None, scene)
    progress(1.0, "done")
    return level, text


def after_run(context):
    """The hook of Tetrahedralize (with Load Result): shows the cut-away when chosen."""
    if not context.scene.gamer_cutaway.after_run:
        return
    try:
        with cursor_progress(context) as progress:
            show(context, progress)
    except (CutawayError, _pygamer.PygamerUnavailable) as exc:
        _set_status(context.scene.gamer_cutaway, str(exc), error=True)


class _CutawayOperator:
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return metadata.poll_writable(cls)

    def execute(self, context):
        try:
            level, text = self.run(context)
        except (CutawayError, _pygamer.PygamerUnavailable) as exc:
            _set_status(context.scene.gamer_cutaway, str(exc), error=True)
            self.report({'ERROR'}, f"{self.bl_label}: {exc}")
            return {'CANCELLED'}
        self.report({level}, f"{self.bl_label}: {text}")
        return {'FINISHED'}


class GAMER_OT_tet_cutaway(_CutawayOperator, Operator):
    """Show the tetrahedra of the last Tetrahedralize result behind a plane (an Empty you can move
    and turn), coloured by min dihedral angle or region, with the quality histogram"""
    bl_idname = "gamer.tet_cutaway"
    bl_label = "Show Cut-Away"

    def run(self, context):
        with cursor_progress(context) as progress:
            return show(context, progress)


class GAMER_OT_tet_cutaway_update(_CutawayOperator, Operator):
    """Cut again with the plane where it is now"""
    bl_idname = "gamer.tet_cutaway_update"
    bl_label = "Update Cut"

    def run(self, context):
        return update_cut(context.scene)


_classes = (GAMER_OT_tet_cutaway, GAMER_OT_tet_cutaway_update)


_register_classes, _unregister_classes = bpy.utils.register_classes_factory(_classes)


def refresh_from_property(_settings, context):
    """Update callback of the colour and keep options: redraws the cut (no-op without one)."""
    refresh(context.scene)


def register():
    _register_classes()
    tet_ops.after_load_hooks.append(after_run)


def unregister():
    while after_run in tet_ops.after_load_hooks:
        tet_ops.after_load_hooks.remove(after_run)
    _unregister_classes()
