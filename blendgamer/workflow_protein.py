"""The seed's protein workflow (Lee et al. 2020, Fig. 4) as a headless batch job (batch.py
protein-workflow) that drives the add-on's operators in the order a user clicks them:

    File > Import > Molecule as GAMer surface (SES)
    Surface Mesh Conditioning: Smooth, Coarse Dense, Smooth, Normal Smooth
    Boundary Marking: Add Boundary, select all faces, Assign; marker and name set in the list
    Tetrahedralization: Add Enclosing Domain (box), Add Selected to the domain list, the protein a
        hole, the box the solvent region; Tetrahedralize with XDMF, DOLFIN XML, VTU and Gmsh files
    Mesh Quality: Generate Mesh Report of the protein surface
and then writes what the panels show as files: the tetrahedra quality report with PNG plots
(pygamer.tet_report on the operator's result), the .blend of the scene and summary.json.

Every output is made in a staging folder next to the output folder and moved into it only when
every step succeeded; on failure the staging folder is removed, so a failed run leaves nothing
that looks like a result. docs/workflow-protein.md describes the files and markers.
"""
import importlib
import json
import pathlib
import shutil
import time

import bpy
import numpy as np

from . import _pygamer, batch, mesh_io, tet_ops
from .tet_props import CURVATURE_ITEM_OF

PROTEIN_MARKER = 23      # face marker of the protein surface ("protein")
BOX_MARKER = 50          # face marker of the enclosing box ("box")
SOLVENT_REGION = 1       # cell marker of the solvent tetrahedra ("solvent")
PROTEIN_BOUNDARY, BOX_BOUNDARY, SOLVENT_NAME = "protein", "box", "solvent"
FORMATS = ("write_xdmf", "write_dolfin", "write_vtu", "write_gmsh")   # Scene.gamer.tet switches

HELP = "the seed's protein workflow (Fig. 4) through the add-on's operators"


def add_arguments(parser):
    parser.add_argument("input", help="structure file (.pdb .ent .pqr .cif .mmcif)")
    parser.add_argument("--spacing", type=float, default=1.0,
                        help="grid spacing of the molecular surface in A (default 1.0)")
    parser.add_argument("--smooth-iterations", type=int, default=10,
                        help="iterations of each of the two Smooth steps (default 10)")
    parser.add_argument("--coarsen-iterations", type=int, default=2,
                        help="passes of Coarse Dense (default 2)")
    parser.add_argument("--margin", type=float, default=0.5,
                        help="box margin as a fraction of the protein's largest side (default 0.5)")
    parser.add_argument("--box-edge-length", type=float, default=0.0,
                        help="edge length of the box's triangles in A (default 0: automatic, "
                        "the box's longest side / 20)")
    parser.add_argument("--size-gradation", type=float, default=None,
                        help="size field: tetrahedra grow away from the protein and box surfaces at this "
                        "gradation (default: no size field)")
    parser.add_argument("--max-size", type=float, default=None,
                        help="size field: largest tetrahedron edge length in A (default: no cap)")
    parser.add_argument("--export-curvature", choices=tuple(CURVATURE_ITEM_OF), default="none",
                        help="Tetrahedralize's Export Curvature: the surfaces' mean curvature on the mesh "
                        "vertices, next to the XDMF, DOLFIN XML and VTU files (default: none)")
    parser.add_argument("--output", default="protein-output",
                        help="output folder (default: protein-output)")


class _Steps:
    """Prints one numbered line per step and keeps its wall time for summary.json."""

    def __init__(self, total):
        self.total, self.done, self.seconds = total, 0, {}
        self._name, self._t = None, None

    def start(self, name):
        self.stop()
        self.done += 1
        self._name, self._t = name, time.perf_counter()
        print(f"GAMer batch protein-workflow: [{self.done}/{self.total}] {name}", flush=True)

    def stop(self):
        if self._name is not None:
            self.seconds[self._name] = round(time.perf_counter() - self._t, 3)
            self._name = None


def _click(result_of_operator, what):
    """An operator that reports an ERROR raises RuntimeError (with its message) from bpy.ops;
    anything else that is not FINISHED (a poll failure, a cancel) is an error as well."""
    if 'FINISHED' not in result_of_operator:
        raise RuntimeError(f"{what} did not finish: {sorted(result_of_operator)}")


def _make_active(obj, *others):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in (obj, *others):
        o.select_set(True)
    bpy.context.view_layer.objects.active = obj


def _surface_facts(obj):
    """Counts, enclosed volume (divergence theorem, world coordinates) and markers of a surface."""
    a = mesh_io.read_mesh(obj, world=True)
    V, F = a.vertices, a.faces
    volume = float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6)
    return {"object": obj.name, "vertices": len(V), "faces": len(F), "volume": volume,
            "markers": sorted(int(m) for m in np.unique(a.markers))}


def _mark_all_faces(obj, marker, name):
    """Boundary Marking panel: Add Boundary, Edit Mode, select all, Assign; then the marker value
    and the name typed into the boundary list (the marker edit relabels the faces)."""
    _make_active(obj)
    _click(bpy.ops.gamer.boundary_add(), "Add Boundary")
    bpy.ops.object.mode_set(mode='EDIT')
    try:
        bpy.ops.mesh.select_all(action='SELECT')
        _click(bpy.ops.gamer.boundary_assign(), "Assign")
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')
    boundary = obj.gamer.boundaries[obj.gamer.active_boundary_index]
    boundary.marker = marker
    if boundary.applied_marker != marker:
        raise RuntimeError(f"boundary marker {marker} refused on '{obj.name}': "
                           f"{obj.gamer.boundary_message}")
    boundary.name = name


def _stage_folder(out):
    """A fresh staging folder beside `out` (its name is this job's own, so an old one is ours)."""
    stage = out.parent / f".{out.name}.protein-workflow-partial"
    if stage.exists():
        shutil.rmtree(stage)
    stage.mkdir(parents=True)
    return stage


def _publish(stage, out):
    """Moves every staged file into `out` (replacing files of the same name) and removes stage."""
    out.mkdir(parents=True, exist_ok=True)
    for path in sorted(stage.iterdir()):
        path.replace(out / path.name)
    stage.rmdir()


# Job option -> (operator, property) it is handed to.
OPTION_PROPERTIES = {
    "spacing": ("import_scene.gamer_molecule", "spacing"),
    "smooth_iterations": ("gamer.smooth_surface", "iterations"),
    "coarsen_iterations": ("gamer.coarsen_dense", "iterations"),
    "margin": ("gamer.add_enclosing_domain", "margin"),
    "box_edge_length": ("gamer.add_enclosing_domain", "edge_length"),
}


def check_options(args):
    """Raises ValueError for an option outside its operator property's range (bpy.ops would
    clamp it silently, and the job would not do what was asked)."""
    for option, (idname, prop) in OPTION_PROPERTIES.items():
        module, name = idname.split(".")
        rna = getattr(getattr(bpy.ops, module), name).get_rna_type().properties[prop]
        value = getattr(args, option)
        if not rna.hard_min <= value <= rna.hard_max:
            raise ValueError(f"--{option.replace('_', '-')} {value:g} is outside "
                             f"{rna.hard_min:g} to {rna.hard_max:g} (the range of {idname}.{prop})")


def run(args):
    check_options(args)
    pdb = pathlib.Path(args.input).resolve()
    out = pathlib.Path(args.output).resolve()
    stage = _stage_folder(out)
    try:
        summary = _pipeline(args, pdb, stage, out)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    _publish(stage, out)
    print(json.dumps({k: summary[k] for k in ("surface", "box", "tets")}, indent=2))
    print(f"GAMer batch protein-workflow: outputs in {out}")


def _pipeline(args, pdb, stage, out):
    scene = bpy.context.scene
    stem = pdb.stem
    steps = _Steps(9)
    t0 = time.perf_counter()
    for other in list(bpy.data.objects):     # the startup scene's cube, camera and light
        bpy.data.objects.remove(other)

    steps.start("import the molecular surface")
    _click(bpy.ops.import_scene.gamer_molecule(filepath=str(pdb), method='SES', spacing=args.spacing),
           "Import molecule")
    protein = bpy.context.active_object
    raw = _surface_facts(protein)

    steps.start("condition the surface")
    _click(bpy.ops.gamer.smooth_surface(iterations=args.smooth_iterations), "Smooth")
    _click(bpy.ops.gamer.coarsen_dense(iterations=args.coarsen_iterations), "Coarse Dense")
    _click(bpy.ops.gamer.smooth_surface(iterations=args.smooth_iterations), "Smooth")
    _click(bpy.ops.gamer.normal_smooth(), "Normal Smooth")

    steps.start("mark the protein faces")
    _mark_all_faces(protein, PROTEIN_MARKER, PROTEIN_BOUNDARY)

    steps.start("add the enclosing box")
    _make_active(protein)
    _click(bpy.ops.gamer.add_enclosing_domain(shape='BOX', relative=True, margin=args.margin,
                                              edge_length=args.box_edge_length, auto_marker=False,
                                              marker=BOX_MARKER),
           "Add Enclosing Domain")
    box = bpy.context.active_object
    box.name = SOLVENT_NAME            # the name of the solvent region in the exports
    box.gamer.boundaries[0].name = BOX_BOUNDARY

    steps.start("set up the domain list")
    _make_active(box, protein)
    _click(bpy.ops.gamer.domain_add_selected(), "Add Selected")
    protein.gamer.domain.is_hole = True
    box.gamer.domain.region_marker = SOLVENT_REGION
    protein.gamer.domain.region_marker = SOLVENT_REGION + 1   # unused: a hole has no tetrahedra

    steps.start("tetrahedralize and export")
    tet = scene.gamer.tet
    for switch in FORMATS:
        setattr(tet, switch, True)
    tet.output_dir, tet.file_name = str(stage), stem
    tet.export_curvature = CURVATURE_ITEM_OF[args.export_curvature]
    _click(bpy.ops.gamer.tetrahedralize(**batch.size_field_properties(args.size_gradation, args.max_size)),
           "Tetrahedralize")
    result = tet_ops.last_result
    mesh = result["mesh"]

    steps.start("surface mesh report")
    scene.gamer_quality.report_path = str(stage / f"{stem}_surface_report")
    _make_active(protein)
    _click(bpy.ops.gamer.mesh_report(), "Generate Mesh Report")

    steps.start("tetrahedra quality report")
    tet_report = importlib.import_module(f"{_pygamer.load().__name__}.tet_report")
    quality = tet_report.quality_report({"vertices": mesh.vertices, "cells": mesh.cells,
                                         "cell_markers": mesh.cell_markers}, per_cell=False)
    (stage / f"{stem}_tet_quality.json").write_text(json.dumps(quality, indent=2, default=_plain))
    pngs = tet_report.plot_quality(quality, str(stage), prefix=f"{stem}_tet_quality")
    print(f"GAMer batch protein-workflow: min dihedral {quality['min_dihedral']:.2f} deg, "
          f"{quality['num_slivers']} slivers, plots {', '.join(pathlib.Path(p).name for p in pngs)}")

    steps.start("save the scene")
    # Relative to the .blend, so Tetrahedralize and the report write next to it when reopened;
    # the status lines name the files where they will be, not where they were staged.
    tet.output_dir = "//"
    for holder, field in ((tet, "status"), (tet, "result_files"), (protein.gamer_findings, "summary")):
        setattr(holder, field, getattr(holder, field).replace(str(stage), str(out)))
    scene.gamer_quality.report_path = f"//{stem}_surface_report"
    bpy.ops.wm.save_as_mainfile(filepath=str(stage / f"{stem}.blend"))
    steps.stop()

    face_markers, face_counts = np.unique(mesh.face_markers, return_counts=True)
    cell_markers, cell_counts = np.unique(mesh.cell_markers, return_counts=True)
    summary = {
        "job": "protein-workflow", "input": str(pdb), "output": str(out),
        "options": {"spacing": args.spacing, "smooth_iterations": args.smooth_iterations,
                    "coarsen_iterations": args.coarsen_iterations, "margin": args.margin,
                    "box_edge_length": args.box_edge_length, "size_gradation": args.size_gradation,
                    "max_size": args.max_size, "export_curvature": args.export_curvature},
        "markers": {PROTEIN_BOUNDARY: PROTEIN_MARKER, BOX_BOUNDARY: BOX_MARKER,
                    SOLVENT_NAME: SOLVENT_REGION},
        "surface_raw": raw, "surface": _surface_facts(protein), "box": _surface_facts(box),
        "tets": {"vertices": int(mesh.n_vertices), "cells": int(mesh.n_cells),
                 "volume": float(quality["total_volume"]),
                 "min_dihedral": float(quality["min_dihedral"]),
                 "max_dihedral": float(quality["max_dihedral"]),
                 "face_markers": {str(m): int(c) for m, c in zip(face_markers, face_counts)},
                 "cell_markers": {str(m): int(c) for m, c in zip(cell_markers, cell_counts)},
                 "bounds": result["stats"].get("bounds")},
        "seconds": {**steps.seconds, "total": round(time.perf_counter() - t0, 3)},
    }
    summary["files"] = sorted(p.name for p in stage.iterdir()) + ["summary.json"]
    (stage / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def _plain(x):
    """JSON form of the numpy values in the quality report."""
    return x.tolist() if hasattr(x, "tolist") else float(x)
