"""Tetrahedralization operator: gamer.tetrahedralize ("Tetrahedralize").

Thin: read every domain object of the scene (domain_props.scene_domains) in world coordinates
through mesh_io, hand them to pygamer.tetrahedralize with the scene's settings (Scene.gamer.tet,
tet_props.py), write the chosen files, optionally add the marked boundary faces of the result as an
object for inspection, and put a status line into Scene.gamer.tet. TetGen runs in a child process
(core), so a TetGen crash becomes an ERROR report; on any failure no object, mesh or collection of
the file is changed (only the status line says what went wrong).

Run from the panel (invoke), the work goes to a worker thread while a modal timer shows the
progress in the status bar; Esc or right-click cancels it through the progress callback
(background_job). From scripts (execute) it runs synchronously. The last result is kept in
`last_result` for scripts and tests.
"""
import os
import re

import bpy
import numpy as np
from bpy.types import Operator

from . import _pygamer, fix_hints, mesh_io, metadata
from .background_job import BackgroundOperator, Job
from .domain_props import domain_settings, scene_domains
from .tet_props import CURVATURE_ITEMS, FORMAT_KEYS, OPTION_NAMES, options_mixin
from .typed_values import typed

RESULT_COLLECTION = "GAMer tetrahedralization"

# {"mesh": pygamer.TetMesh, "stats": dict, "quality": dict, "files": [paths],
#  "object": name of the loaded boundary object or None}
last_result = None
# Called as hook(context) after a run whose result was loaded into the scene: the cut-away
# (tet_cutaway_ops) adds itself on register, so this module need not know it.
after_load_hooks = []


class TetPrepError(ValueError):
    """The scene cannot be tetrahedralized as set up; the message says what to change."""


def _identifier(text):
    """An MDL identifier from a Blender name (letters, digits, _; not starting with a digit)."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", text)
    return s if s and not s[0].isdigit() else "_" + s


def read_domains(scene):
    """[(object name, mesh_io.MeshArrays in world coordinates, domain_settings(obj),
    [(boundary marker, boundary name)])] of the scene's domains (plain data, so a modal run does
    not depend on the objects staying alive); raises TetPrepError naming the object that cannot
    be read."""
    objs = scene_domains(scene)
    if not objs:
        raise TetPrepError("the scene has no domains: add closed mesh objects to the domain list")
    triangulate = scene.gamer.ngon_handling == 'TRIANGULATE'
    out = []
    for obj in objs:
        try:
            arrays = mesh_io.read_mesh(obj, world=True, triangulate=triangulate)
        except mesh_io.MeshIOError as exc:
            raise TetPrepError(str(exc)) from exc
        if len(arrays.faces) == 0:
            raise TetPrepError(f"domain '{obj.name}' has no faces; a domain must be a closed "
                               "surface")
        out.append((obj.name, arrays, domain_settings(obj),
                    [(int(b.marker), b.name) for b in obj.gamer.boundaries]))
    return out


def region_names(named_settings):
    """{region marker: "name, name"} of the regions (not holes) among [(object name,
    domain_settings)], in the given order: what the cut-away's legend calls each region."""
    names = {}
    for name, settings in named_settings:
        if not settings["is_hole"]:
            names.setdefault(settings["marker"], []).append(name)
    return {marker: ", ".join(objects) for marker, objects in names.items()}


def build_surfaces(pygamer, domains):
    """pygamer.SurfaceMesh per domain with its domain settings (world coordinates)."""
    surfaces = []
    for _, arrays, s, _ in domains:
        mesh = pygamer.SurfaceMesh.from_arrays(arrays.vertices, arrays.faces, arrays.markers)
        mesh.domain_marker = s["marker"]
        mesh.is_hole = s["is_hole"]
        mesh.max_volume = typed(s["max_volume"])
        mesh.region_point = s["region_point"]
        surfaces.append(mesh)
    return surfaces


def tet_options(settings):
    """The pygamer.tetrahedralize keywords of the option properties of `settings` (Scene.gamer.tet or
    the operator: both have tet_props.OPTION_NAMES)."""
    options = {
        "quality": bool(settings.quality),
        "max_radius_edge_ratio": typed(settings.max_radius_edge_ratio),
        "min_dihedral_angle": typed(settings.min_dihedral_angle),
        "optimization_level": int(settings.optimization_level),
        "optimization_max_dihedral": typed(settings.optimization_max_dihedral),
        "keep_input_surface": bool(settings.keep_input_surface),
        "max_volume": typed(settings.max_volume) if settings.use_max_volume else None,
        "second_order": bool(settings.second_order),
        "time_limit": typed(settings.time_limit),
    }
    if settings.use_size_field:
        options["size_field"] = {
            "surface_size": typed(settings.surface_size) if settings.use_surface_size else None,
            "gradation": typed(settings.gradation),
            "max_size": typed(settings.max_size) if settings.use_max_size else None}
    return options


def chosen_formats(settings):
    return [key for prop, key in FORMAT_KEYS.items() if getattr(settings, prop)]


def output_stem(settings):
    """Absolute path stem of the files to write, or None when no format is chosen; raises
    TetPrepError for an unusable folder or name."""
    if not chosen_formats(settings) and not settings.write_mcell:
        return None
    name = settings.file_name.strip()
    if not name or os.sep in name or (os.altsep and os.altsep in name):
        raise TetPrepError(f"file name '{settings.file_name}' is empty or contains a path "
                           "separator; give a plain base name such as 'cell_mesh'")
    folder = settings.output_dir or "//"
    if folder.startswith("//") and not bpy.data.filepath:
        raise TetPrepError(f"output folder '{folder}' is relative to the .blend file, which is not "
                           "saved yet: save the file or choose an absolute output folder")
    folder = os.path.abspath(bpy.path.abspath(folder))
    return os.path.join(folder, name)


def name_domains(message, names):
    """Adds the object names to the core's "domain N" / "domains N and M" in an error message."""
    def one(i):
        i = int(i)
        return f"{i} ('{names[i]}')" if 0 <= i < len(names) else str(i)
    message = re.sub(r"\bdomains (\d+) and (\d+)",
                     lambda m: f"domains {one(m.group(1))} and {one(m.group(2))}", message)
    return re.sub(r"\bdomain (\d+)\b(?! \()", lambda m: f"domain {one(m.group(1))}", message)


def write_files(pygamer, stem, settings, mesh, domains):
    """Writes the chosen formats; returns the list of paths."""
    os.makedirs(os.path.dirname(stem), exist_ok=True)
    cell_names, face_names = {}, {}
    for name, _, s, boundaries in domains:
        if not s["is_hole"]:
            cell_names.setdefault(s["marker"], name)
        for marker, bname in boundaries:
            face_names.setdefault(marker, bname)
    formats = chosen_formats(settings)
    point_data = None
    method = CURVATURE_ITEMS[settings.export_curvature]
    if method != "none" and set(formats) & set(pygamer.TET_POINT_DATA_FORMATS):
        point_data = {"curvature": pygamer.boundary_vertex_curvature(mesh, build_surfaces(pygamer, domains),
                                                                     method=method)}
    files = pygamer.write_tet(mesh, stem, formats=formats, cell_names=cell_names, face_names=face_names,
                              point_data=point_data)
    if settings.write_mcell:
        for name, arrays, _, boundaries in domains:
            regions = {marker: _identifier(bname) for marker, bname in boundaries}
            files += pygamer.write_mcell_mdl(
                f"{stem}_{_identifier(name)}.mdl", arrays.vertices, arrays.faces,
                arrays.markers, object_name=_identifier(name), face_names=regions)
    return files


def result_collection(scene):
    """The collection RESULT_COLLECTION, made when missing and linked into the scene."""
    coll = bpy.data.collections.get(RESULT_COLLECTION)
    if coll is None:
        coll = bpy.data.collections.new(RESULT_COLLECTION)
    if scene.collection.children.get(coll.name) is None:
        scene.collection.children.link(coll)
    return coll


def load_boundary_object(name, mesh):
    """The marked faces of a TetMesh as a mesh object (gamer_marker = face marker) in the collection
    RESULT_COLLECTION; an earlier object of that name in it is replaced. Returns the object."""
    faces = np.asarray(mesh.faces, dtype=np.int64)
    used, inverse = np.unique(faces.ravel(), return_inverse=True)
    V = np.asarray(mesh.vertices)[used]
    F = inverse.reshape(-1, 3).astype(np.int32)
    coll = result_collection(bpy.context.scene)
    old = coll.objects.get(name)
    if old is not None:
        old_mesh = old.data
        bpy.data.objects.remove(old)
        if old_mesh.users == 0:
            bpy.data.meshes.remove(old_mesh)
    return mesh_io.new_object(name, V, F, np.asarray(mesh.face_markers, dtype=np.int32),
                              collection=coll)


def prepare(context, options_from=None):
    """(job, domains, stem): the tetrahedralization of the scene as a background_job.Job, read in
    the main thread, with the options of options_from (the operator; default Scene.gamer.tet);
    raises TetPrepError or PygamerUnavailable."""
    pygamer = _pygamer.load()
    settings = context.scene.gamer.tet
    stem = output_stem(settings)
    chosen = options_from or settings
    if settings.export_curvature != 'NONE' and not chosen.keep_input_surface:
        # Without it TetGen may add vertices on the surfaces, which no surface vertex gives a value.
        raise TetPrepError("Export Curvature needs Keep Input Surface: the curvature of a boundary vertex is "
                           "that of the surface vertex it was made from; turn Keep Input Surface on or "
                           "Export Curvature off")
    domains = read_domains(context.scene)
    try:
        surfaces = build_surfaces(pygamer, domains)
    except (pygamer.MeshError, ValueError) as exc:
        raise TetPrepError(str(exc)) from exc
    options = tet_options(chosen)
    job = Job("Tetrahedralize", lambda progress: pygamer.tetrahedralize(surfaces, progress=progress,
                                                                        **options))
    return job, domains, stem


def status_text(stats, quality, files, stem):
    text = (f"{stats['num_vertices']} vertices, {stats['num_cells']} tets, "
            f"min dihedral {quality['min_dihedral']:.1f}°, max {quality['max_dihedral']:.1f}°, "
            f"{quality['num_slivers']} slivers")
    if files:
        text += f"; {len(files)} files in {os.path.dirname(stem)}"
    bounds = stats.get("bounds")
    if bounds and not bounds["met"]:
        text += f". Warning: {bounds['message']}"
    return text


class GAMER_OT_tetrahedralize(options_mixin({'SKIP_SAVE'}), BackgroundOperator, Operator):
    """Tetrahedralize the domains of the scene with TetGen and write the chosen mesh files
    (Esc cancels)"""
    bl_idname = "gamer.tetrahedralize"
    bl_label = "Tetrahedralize"
    bl_options = {'REGISTER', 'UNDO'}

    _prep = None  # (domains, stem) of the job between start_job and finish_job

    @classmethod
    def poll(cls, context):
        if not metadata.poll_writable(cls):
            return False
        if not scene_domains(context.scene):
            cls.poll_message_set("No domains: add closed mesh objects to the domain list")
            return False
        return True

    def _fail(self, context, message, level='ERROR'):
        settings = context.scene.gamer.tet
        settings.status = message
        settings.status_error = True
        self.report({level}, f"Tetrahedralize: {message}")
        return {'CANCELLED'}

    def take_panel_settings(self, context):
        """The panel's value (Scene.gamer.tet) for every option the caller did not give."""
        settings = context.scene.gamer.tet
        for name in OPTION_NAMES:
            if not self.properties.is_property_set(name):
                setattr(self, name, getattr(settings, name))

    def start_job(self, context):
        self.take_panel_settings(context)
        try:
            job, domains, stem = prepare(context, self)
        except (TetPrepError, _pygamer.PygamerUnavailable) as exc:
            return self._fail(context, str(exc))
        self._pygamer, self._prep = _pygamer.load(), (domains, stem)
        return job

    def finish_job(self, context, job):
        global last_result
        domains, stem = self._prep
        self._prep = None
        names = [d[0] for d in domains]
        pygamer = self._pygamer
        if isinstance(job.error, pygamer.Cancelled):
            return self._fail(context, "cancelled; nothing was changed", 'WARNING')
        if job.error is not None:
            if isinstance(job.error, (pygamer.MeshError, ValueError, TypeError)):
                return self._fail(context, fix_hints.in_blender(name_domains(str(job.error), names)))
            return self._fail(context, f"{type(job.error).__name__}: {job.error}")
        mesh, stats = job.result
        quality = pygamer.tet_report.quality_report({"vertices": mesh.vertices, "cells": mesh.cells},
                                                    per_cell=False)
        files = []
        if stem is not None:
            try:
                files = write_files(pygamer, stem, context.scene.gamer.tet, mesh, domains)
            except (OSError, pygamer.MeshError, ValueError) as exc:
                return self._fail(context, f"the mesh was made but writing failed: {exc}")
        settings = context.scene.gamer.tet
        obj_name = None
        if settings.load_result:
            obj_name = load_boundary_object(f"{settings.file_name or 'gamer_tetmesh'}_boundary",
                                            mesh).name
        settings.status = status_text(stats, quality, files, stem or "")
        settings.status_error = False
        settings.result_files = "; ".join(files)
        settings.result_vertices = int(stats["num_vertices"])
        settings.result_cells = int(stats["num_cells"])
        settings.result_min_dihedral = float(quality["min_dihedral"])
        settings.result_max_dihedral = float(quality["max_dihedral"])
        settings.result_slivers = int(quality["num_slivers"])
        metadata.stamp(None, context.scene)
        last_result = {"mesh": mesh, "stats": stats, "quality": quality, "files": files,
                       "object": obj_name,
                       "region_names": region_names((d[0], d[2]) for d in domains)}
        if obj_name is not None:
            for hook in after_load_hooks:
                hook(context)
        bounds_met = stats.get("bounds", {}).get("met", True)
        self.report({'INFO'} if bounds_met else {'WARNING'}, "Tetrahedralize: " + settings.status)
        return {'FINISHED'}


_classes = (GAMER_OT_tetrahedralize,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
