"""The seed's protein workflow (Fig. 4) in plain pygamer, no Blender:

    PDB -> molecular surface -> conditioning -> enclosing box -> tetrahedralize the space around the
    protein (protein and box faces marked) -> FEM exports -> quality reports with plots.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/protein_workflow.py docs/examples/data/2jho.pdb --output out/

Every step prints one line; the last line names the output folder. Markers: the protein surface
23, the box 50 (PROTEIN_MARKER, BOX_MARKER); the solvent region is region 1.

The same pipeline through the Blender add-on's operators is the batch job
`blender -b -P blendgamer/batch.py -- protein-workflow` (blendgamer/workflow_protein.py). A Blender
mesh stores its coordinates as float32, so every operator hands the next one rounded coordinates;
with --blender-precision this script rounds the same way after every step and then makes exactly
the batch job's surface and tetrahedra (without it, a coarsening decision or two may differ).
"""
import argparse
import json
import pathlib
import time

import numpy as np

import pygamer
from pygamer import tet_report

PROTEIN_MARKER = 23
BOX_MARKER = 50
SOLVENT_REGION = 1
SOLVENT_NAME = "solvent"     # the name of region 1 in the exports (Gmsh physical group)
FORMATS = ("xdmf", "dolfin_xml", "vtu", "gmsh")


def min_angle(mesh):
    return pygamer.mesh_quality(mesh)["angle"]["min"]


def stored(mesh, blender_precision):
    """The mesh as the next step sees it: unchanged, or (blender_precision) rebuilt from its
    arrays with float32 coordinates, as an operator writes it into a Blender mesh and the next
    operator reads it back."""
    if not blender_precision:
        return mesh
    V = mesh.vertices.astype(np.float32).astype(np.float64)
    return pygamer.SurfaceMesh.from_arrays(V, mesh.faces, mesh.markers)


def condition(protein, smooth_iterations=10, coarsen_iterations=2, blender_precision=False):
    """The conditioning steps: smooth, coarsen dense, smooth, normal smooth (each step's mesh as
    the next one sees it, see stored()); returns the conditioned mesh."""
    for step in (lambda m: pygamer.smooth_surface(m, iterations=smooth_iterations),
                 lambda m: pygamer.coarsen_dense(m, iterations=coarsen_iterations),
                 lambda m: pygamer.smooth_surface(m, iterations=smooth_iterations),
                 pygamer.normal_smooth):
        step(protein)
        protein = stored(protein, blender_precision)
    return protein


def run(pdb, output, spacing=1.0, smooth_iterations=10, coarsen_iterations=2, margin=0.5,
        box_edge_length=0.0, max_radius_edge_ratio=1.3, min_dihedral_angle=10.0,
        blender_precision=False, log=print):
    """Runs the pipeline; returns a dict of what it made (paths, counts, quality figures).
    box_edge_length: of the box's triangles (0: the protein surface's mean edge length);
    blender_precision: round coordinates to float32 after every step (see stored())."""
    out = pathlib.Path(output)
    out.mkdir(parents=True, exist_ok=True)
    stem = pathlib.Path(pdb).stem
    summary = {"input": str(pdb)}
    t0 = time.perf_counter()

    protein, st = pygamer.molecular_surface(pdb, "ses", spacing=spacing, keep_cavities=False,
                                            marker=PROTEIN_MARKER)
    log(f"molecular surface: {protein.n_vertices} vertices, {protein.n_faces} faces, "
        f"volume {st['volume']:.1f} A^3 (grid spacing {st['spacing']} A)")
    summary["surface_raw"] = {"vertices": protein.n_vertices, "faces": protein.n_faces,
                              "min_angle": min_angle(protein)}
    protein = stored(protein, blender_precision)
    raw = protein.copy()

    protein = condition(protein, smooth_iterations, coarsen_iterations, blender_precision)
    log(f"conditioned: {protein.n_vertices} vertices, min angle "
        f"{summary['surface_raw']['min_angle']:.1f} -> {min_angle(protein):.1f} deg")
    protein.write(out / f"{stem}_surface.ply")

    box = stored(pygamer.enclosing_box([protein], margin=margin, relative=True, marker=BOX_MARKER,
                                       edge_length=box_edge_length), blender_precision)
    box.domain_marker = SOLVENT_REGION
    protein.is_hole = True
    # The domains in the order the add-on's Tetrahedralize passes them (its domain list, sorted by
    # object name: the protein is named after the file, the box "solvent"); TetGen's result
    # depends on the order of its input.
    domains = [mesh for _, mesh in sorted([(stem, protein), (SOLVENT_NAME, box)], key=lambda d: d[0])]
    tets, tstats = pygamer.tetrahedralize(domains, max_radius_edge_ratio=max_radius_edge_ratio,
                                          min_dihedral_angle=min_dihedral_angle)
    log(f"tetrahedralized: {tets.n_vertices} vertices, {tets.n_cells} tetrahedra "
        f"(TetGen {tstats['tetgen_seconds']:.2f} s)")
    names = {PROTEIN_MARKER: "protein", BOX_MARKER: "box"}
    paths = pygamer.write_tet(tets, out / stem, formats=FORMATS, cell_names={SOLVENT_REGION: SOLVENT_NAME},
                              face_names=names)
    log(f"exported: {', '.join(sorted(str(p) for p in _flatten(paths)))}")

    surface_report = pygamer.report(protein, reference=raw)
    pygamer.write_report(surface_report, out / f"{stem}_surface_report")
    pygamer.plot_report(surface_report, out / f"{stem}_surface_report")
    tq = tet_report.quality_report({"vertices": tets.vertices, "cells": tets.cells,
                                    "cell_markers": tets.cell_markers}, per_cell=False)
    (out / f"{stem}_tet_quality.json").write_text(json.dumps(tq, indent=2, default=_plain))
    tet_report.plot_quality(tq, out, prefix=f"{stem}_tet_quality")
    log(f"reports: surface and tetrahedra quality, min dihedral {tq['min_dihedral']:.1f} deg")

    markers, counts = np.unique(tets.face_markers, return_counts=True)
    summary.update(
        surface={"vertices": protein.n_vertices, "faces": protein.n_faces, "min_angle": min_angle(protein)},
        tets={"vertices": tets.n_vertices, "cells": tets.n_cells, "bounds": tstats.get("bounds"),
              "face_markers": {int(m): int(c) for m, c in zip(markers, counts)}},
        files=sorted(str(p) for p in _flatten(paths)),
        seconds=time.perf_counter() - t0)
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def _plain(x):
    """JSON form of numpy values in the reports."""
    return x.tolist() if hasattr(x, "tolist") else float(x)


def _flatten(paths):
    for p in (paths.values() if isinstance(paths, dict) else paths):
        if isinstance(p, (list, tuple)):
            yield from p
        else:
            yield p


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("pdb", help="PDB or PQR file")
    p.add_argument("--output", default="protein-output", help="output folder")
    p.add_argument("--spacing", type=float, default=1.0, help="grid spacing of the surface, A")
    p.add_argument("--margin", type=float, default=0.5, help="box margin relative to the protein size")
    p.add_argument("--box-edge-length", type=float, default=0.0,
                   help="edge length of the box's triangles, A (0: the protein surface's mean edge length)")
    p.add_argument("--blender-precision", action="store_true",
                   help="round coordinates to float32 after every step, as the Blender batch job does")
    args = p.parse_args()
    run(args.pdb, args.output, spacing=args.spacing, margin=args.margin,
        box_edge_length=args.box_edge_length, blender_precision=args.blender_precision)
    print(f"protein workflow: outputs in {pathlib.Path(args.output).resolve()}")


if __name__ == "__main__":
    main()
