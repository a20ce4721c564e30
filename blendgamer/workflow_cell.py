"""Batch job `cell-workflow`: the seed's cell workflow (Figs. 1 and 3) through the add-on's operators.

    blender -b --factory-startup --python-exit-code 1 -P blendgamer/batch.py -- cell-workflow \\
        SURFACE [--output DIR] [--tubule-component K] [--steps N ...]

The mesh part is what a user clicks: the surface imported as an object, GAMer > Check Topology,
Fill Holes, Quality Check (self-intersections) and, when it finds any, Repair Self-Intersections,
Smooth (with Fix Orientation First), Coarse Dense, Smooth, Normal Smooth, two boundaries
(t-tubule membrane 30, other organelles 20) assigned to Edit-Mode face selections, Add Enclosing
Domain (box, marker 10), the domain list (box = cytosol region 1, organelles = hole) and
Tetrahedralize with XDMF, VTU, DOLFIN XML and Gmsh output into DIR (with Export Curvature, the
membranes' curvature for SMART next to them). Then the solve of
docs/examples/cell_workflow.py (simulate: dolfinx, which imports inside Debian's Blender, whose
Python is /usr/bin/python3's) writes the solution XDMF, the PNGs and the balance check; DIR also gets
summary.json and cell.blend. Markers, units and solver defaults are cell_workflow's.

cell_workflow.py is taken from docs/examples of the source checkout this add-on sits in, or from
--examples DIR.
"""
import importlib
import json
import pathlib
import sys

import numpy as np

from . import batch, mesh_io, tet_ops
from .tet_props import CURVATURE_ITEM_OF

HELP = "organelle surface to a marked cytosol mesh and the reaction-diffusion solve"
EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "docs" / "examples"
# Options of the job; their defaults are cell_workflow's MESH_DEFAULTS and SOLVE_DEFAULTS.
OPTIONS = (
    ("tubule_component", int, "component with the influx, 0 = largest, none = the smallest"),
    ("max_hole_edges", int, "Fill Holes size limit"),
    ("repair_iterations", int, "Repair Self-Intersections rounds (when the surface intersects itself)"),
    ("smooth_iterations", int, "iterations of each Smooth"),
    ("coarsen_rate", float, "Coarse Dense rate"),
    ("coarsen_iterations", int, "Coarse Dense passes"),
    ("margin", float, "box margin, a fraction of the surfaces' largest side"),
    ("box_edge_factor", float, "box edge length / mean edge length of the surface"),
    ("size_gradation", float, "size field: tetrahedra grow away from the surfaces at this gradation "
     "(default: no size field)"),
    ("max_size", float, "size field: largest tetrahedron edge length, nm (default: no cap)"),
    ("D", float, "diffusion coefficient, nm^2/us"),
    ("tau", float, "decay time, us"),
    ("J_in", float, "influx on the t-tubule membrane, per nm^2 per us"),
    ("dt", float, "time step, us"),
    ("steps", int, "time steps"),
    ("snapshot_every", int, "steps between snapshots"),
)


def _load_cell_workflow(examples, pygamer):
    """docs/examples/cell_workflow.py as a module, using the add-on's pygamer (it imports dolfinx,
    so a missing dolfinx stops the job here, before any meshing)."""
    path = pathlib.Path(examples) / "cell_workflow.py"
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found: run from a source checkout or give --examples DIR "
                                "(the folder with cell_workflow.py and reaction_diffusion.py)")
    sys.modules.setdefault("pygamer", pygamer)   # the bundled copy when the add-on has one
    if str(path.parent) not in sys.path:
        sys.path.insert(0, str(path.parent))
    return importlib.import_module("cell_workflow")


def _select_only(obj):
    import bpy
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def _run(op, what, **kwargs):
    batch._operator_result(op(**kwargs), what)


def _check_topology(obj):
    import bpy
    _run(bpy.ops.gamer.check_topology, "Check Topology")
    t = obj.gamer.topology
    return {key: getattr(t, key) for key in ("n_vertices", "n_faces", "components", "boundary_edges",
                                               "nonmanifold_edges", "nonmanifold_vertices",
                                               "inconsistent_edges", "closed", "manifold")}


def _quality_findings(obj, check, what):
    """Quality Check with the one check `check` (its enum item); the findings it lists for it."""
    import bpy
    _run(bpy.ops.gamer.quality_check, what, check=check)
    return [item for item in obj.gamer_findings.items if item.check == check]


def _intersecting_faces(obj):
    """Quality Check with the Self-Intersections check; the number of faces it lists."""
    return sum(item.count for item in _quality_findings(obj, 'INTERSECTIONS', "Quality Check (self-intersections)"))


def _faces_below(obj, angle):
    """Quality Check with the angle check at Min Angle `angle` (the scene's setting is put back);
    the number of faces it lists below it."""
    import bpy
    settings = bpy.context.scene.gamer_quality
    kept = settings.min_angle
    settings.min_angle = angle
    try:
        findings = _quality_findings(obj, 'ANGLES', "Quality Check (angles)")
    finally:
        settings.min_angle = kept
    return next(item.count for item in findings if item.label.startswith("Angle <"))


def _clean_folds(obj, cw):
    """cell_workflow.clean_folds through the operators: when Quality Check finds faces below
    cw.FOLD_ANGLE, Repair Self-Intersections (which cuts the pleats they sit at) and Smooth. A repair
    that cannot refill its cut leaves the mesh as it was, and the record says so."""
    import bpy
    found = _faces_below(obj, cw.FOLD_ANGLE)
    if not found:
        return {"faces_below": 0}
    try:
        _run(bpy.ops.gamer.repair_self_intersections, "Repair Self-Intersections")
    except RuntimeError as e:   # the operator reported an error; the mesh is as it was
        return {"faces_below": found, "not_cleaned_up": str(e).strip()}
    _run(bpy.ops.gamer.smooth_surface, "Smooth", iterations=cw.FOLD_SMOOTH_ITERATIONS)
    return {"faces_below": found, "faces_below_after": _faces_below(obj, cw.FOLD_ANGLE)}


def _repair_and_condition(obj, o, cw):
    """Check Topology, Fill Holes, Repair Self-Intersections when the Quality Check finds any, then
    the conditioning operators and the folds' clean-up (_clean_folds); returns the topology reports,
    the intersecting faces found and the clean-up's record. A surface still open or non-manifold
    after Fill Holes, or still intersecting itself after the repair, stops the job with the counts."""
    import bpy
    before = _check_topology(obj)
    _run(bpy.ops.gamer.fill_holes, "Fill Holes", max_hole_edges=o["max_hole_edges"])
    after = _check_topology(obj)
    if not (after["closed"] and after["manifold"]):
        raise ValueError(f"'{obj.name}' is not a closed manifold surface after Fill Holes: "
                         f"{after['boundary_edges']} boundary edges, {after['nonmanifold_edges']} "
                         f"non-manifold edges, {after['nonmanifold_vertices']} non-manifold vertices; "
                         "select them with Check Topology in Edit Mode and repair them")
    # Tetrahedralize refuses a surface that intersects itself (EM segmentations often do).
    intersecting = {"before": _intersecting_faces(obj)}
    if intersecting["before"]:
        _run(bpy.ops.gamer.repair_self_intersections, "Repair Self-Intersections",
             max_iterations=o["repair_iterations"])
        intersecting["after_repair"] = _intersecting_faces(obj)
        if intersecting["after_repair"]:
            raise ValueError(f"'{obj.name}' still intersects itself after Repair Self-Intersections: "
                             f"{intersecting['after_repair']} faces (Quality Check lists them); raise "
                             "--repair-iterations or cut them out in Edit Mode")
    _run(bpy.ops.gamer.smooth_surface, "Smooth", iterations=o["smooth_iterations"], fix_orientation=True)
    _run(bpy.ops.gamer.coarsen_dense, "Coarse Dense", rate=o["coarsen_rate"], iterations=o["coarsen_iterations"])
    _run(bpy.ops.gamer.smooth_surface, "Smooth", iterations=o["smooth_iterations"])
    _run(bpy.ops.gamer.normal_smooth, "Normal Smooth")
    folds = _clean_folds(obj, cw)
    return {"before": before, "after_fill_holes": after, "conditioned": _check_topology(obj),
            "intersecting_faces": intersecting, "folds": folds}


def _assign_boundary(obj, name, marker, faces):
    """Boundary Marking panel: + (Add Boundary), name and marker typed in, faces selected in Edit
    Mode, Assign."""
    import bpy
    _run(bpy.ops.gamer.boundary_add, "Add Boundary")
    b = obj.gamer.boundaries[obj.gamer.active_boundary_index]
    b.name = name
    b.marker = marker
    n_vertices = len(obj.data.vertices)
    vmask = np.zeros(n_vertices, dtype=bool)
    vmask[mesh_io.read_mesh(obj).faces[faces].ravel()] = True
    mesh_io.write_selection(obj, vmask, None, faces)
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.context.tool_settings.mesh_select_mode = (False, False, True)
    try:
        _run(bpy.ops.gamer.boundary_assign, f"Assign '{name}'")
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')


def _mark(obj, cw, pygamer, tubule_component):
    """The t-tubule component's faces to the t-tubule boundary, the other components' to the
    organelle boundary (component choice as in cell_workflow.mark_organelles)."""
    arrays = mesh_io.read_mesh(obj)
    mesh = pygamer.SurfaceMesh.from_arrays(arrays.vertices, arrays.faces)
    k = cw.mark_organelles(mesh, tubule_component)
    tubule = mesh.markers == cw.TUBULE_MARKER
    _assign_boundary(obj, "t_tubule", cw.TUBULE_MARKER, tubule)
    if not tubule.all():
        _assign_boundary(obj, "organelles", cw.ORGANELLE_MARKER, ~tubule)
    return k


def _mean_edge(obj):
    a = mesh_io.read_mesh(obj, world=True)
    V, F = a.vertices, a.faces
    return float(np.linalg.norm(V[F[:, 1]] - V[F[:, 0]], axis=1).mean())


def _tetrahedralize(scene, box, organelles, cw, o, out, stem):
    import bpy
    _select_only(box)
    organelles.select_set(True)
    _run(bpy.ops.gamer.domain_add_selected, "Add Selected (domains)")
    box.gamer.domain.region_marker = cw.CYTOSOL_REGION
    organelles.gamer.domain.is_hole = True
    tet = scene.gamer.tet
    tet.max_radius_edge_ratio = o["max_radius_edge_ratio"]
    tet.min_dihedral_angle = o["min_dihedral_angle"]
    tet.write_xdmf = tet.write_vtu = tet.write_dolfin = tet.write_gmsh = True
    tet.export_curvature = CURVATURE_ITEM_OF[o["export_curvature"]]
    tet.output_dir = str(out)
    tet.file_name = f"{stem}_cytosol"
    # The size field as cell_workflow.size_field gives it, as operator properties.
    _run(bpy.ops.gamer.tetrahedralize, "Tetrahedralize",
         **batch.size_field_properties(o["size_gradation"], o["max_size"]))
    return tet_ops.last_result


def _mesh_part(obj, pygamer, cw, o, out):
    """Repair, conditioning, markers, box, domains, Tetrahedralize; returns the summary so far."""
    import bpy
    stem = obj.name.split(".")[0]
    summary = {"options": o, "topology": _repair_and_condition(obj, o, cw),
               "tiny_components": "not handled: no operator drops components (Check Topology counts "
                                  "them, see topology)"}
    summary["tubule_component"] = _mark(obj, cw, pygamer, o["tubule_component"])
    arrays = mesh_io.read_mesh(obj, world=True)
    pygamer.SurfaceMesh.from_arrays(arrays.vertices, arrays.faces, arrays.markers).write(
        out / f"{stem}_conditioned.ply")
    _run(bpy.ops.gamer.add_enclosing_domain, "Add Enclosing Domain", shape='BOX', relative=True,
         margin=o["margin"], edge_length=o["box_edge_factor"] * _mean_edge(obj), auto_marker=False,
         marker=cw.BOX_MARKER)
    result = _tetrahedralize(bpy.context.scene, bpy.context.active_object, obj, cw, o, out, stem)
    markers, counts = np.unique(result["mesh"].face_markers, return_counts=True)
    summary["tets"] = {"vertices": result["mesh"].n_vertices, "cells": result["mesh"].n_cells,
                       "face_markers": {int(m): int(c) for m, c in zip(markers, counts)},
                       "tetgen_seconds": result["stats"]["tetgen_seconds"],
                       "bounds": result["stats"].get("bounds")}
    summary["files"] = sorted(result["files"])
    summary["xdmf"] = str(out / f"{stem}_cytosol.xdmf")
    print(f"GAMer batch cell-workflow: {bpy.context.scene.gamer.tet.status}")
    return summary


def run(args):
    """The job (batch.py calls it with the add-on enabled)."""
    import bpy
    package = sys.modules[__package__]
    pygamer = package._pygamer.load()
    cw = _load_cell_workflow(args.examples, pygamer)
    names = [name for name, _, _ in OPTIONS] + ["export_curvature"]
    given = {name: getattr(args, name) for name in names if getattr(args, name) is not None}
    o = {**cw.MESH_DEFAULTS, **{k: v for k, v in given.items() if k in cw.MESH_DEFAULTS}}
    solve = {k: v for k, v in given.items() if k in cw.SOLVE_DEFAULTS}
    out = pathlib.Path(args.output).resolve()
    out.mkdir(parents=True, exist_ok=True)
    for other in list(bpy.data.objects):     # the startup scene's cube, camera and light
        bpy.data.objects.remove(other)
    bpy.context.view_layer.update()
    obj = batch._import_surface(args.input, package)
    summary = {"input": str(args.input), **_mesh_part(obj, pygamer, cw, o, out)}
    summary["solve"] = cw.simulate(summary["xdmf"], out, log=print, **solve)
    bpy.ops.wm.save_as_mainfile(filepath=str(out / "cell.blend"))
    (out / "summary.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    print(f"GAMer batch cell-workflow: outputs in {out}")


def add_arguments(p):
    """The cell-workflow subcommand's arguments (batch.py's parser)."""
    p.add_argument("input", help="closed organelle surface(s) in nm (.obj .off .ply .stl)")
    p.add_argument("--output", default="cell-output", help="output folder (default: cell-output)")
    p.add_argument("--examples", default=str(EXAMPLES), help="folder with cell_workflow.py "
                   "(default: docs/examples of this checkout)")
    for name, kind, what in OPTIONS:
        p.add_argument(f"--{name.replace('_', '-')}", dest=name, type=kind, default=None,
                       help=f"{what} (default: cell_workflow.py's)")
    p.add_argument("--export-curvature", choices=tuple(CURVATURE_ITEM_OF), default=None,
                   help="Tetrahedralize's Export Curvature: the membranes' mean curvature on the mesh "
                   "vertices for SMART (default: cell_workflow.py's)")
