"""The seed's protein workflow (Fig. 4) in plain pygamer, no Blender:

    PDB -> molecular surface -> conditioning -> enclosing box -> tetrahedralize the space around the
    protein (protein and box faces marked) -> FEM exports -> quality reports with plots.

    PYTHONPATH=build/python python3 docs/examples/protein_workflow.py docs/examples/data/2jho.pdb --output out/

Every step prints one line; the last line names the output folder. Markers: the protein surface
23, the box 50 (PROTEIN_MARKER, BOX_MARKER); the solvent region is region 1.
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
FORMATS = ("xdmf", "dolfin_xml", "vtu", "gmsh")


def min_angle(mesh):
    return pygamer.mesh_quality(mesh)["angles"]["min"]


def run(pdb, output, spacing=1.0, smooth_iterations=10, coarsen_iterations=2, margin=0.5,
        max_radius_edge_ratio=1.3, min_dihedral_angle=10.0, log=print):
    """Runs the pipeline; returns a dict of what it made (paths, counts, quality figures)."""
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
    raw = protein.copy()

    pygamer.smooth_surface(protein, iterations=smooth_iterations)
    pygamer.coarsen_dense(protein, iterations=coarsen_iterations)
    pygamer.smooth_surface(protein, iterations=smooth_iterations)
    pygamer.normal_smooth(protein)
    log(f"conditioned: {protein.n_vertices} vertices, min angle "
        f"{summary['surface_raw']['min_angle']:.1f} -> {min_angle(protein):.1f} deg")
    protein.write(out / f"{stem}_surface.ply")

    box = pygamer.enclosing_box([protein], margin=margin, relative=True, marker=BOX_MARKER)
    box.domain_marker = SOLVENT_REGION
    protein.is_hole = True
    tets, tstats = pygamer.tetrahedralize([box, protein], max_radius_edge_ratio=max_radius_edge_ratio,
                                          min_dihedral_angle=min_dihedral_angle)
    log(f"tetrahedralized: {tets.n_vertices} vertices, {tets.n_cells} tetrahedra "
        f"(TetGen {tstats['tetgen_seconds']:.2f} s)")
    names = {PROTEIN_MARKER: "protein", BOX_MARKER: "box"}
    paths = pygamer.write_tet(tets, out / stem, formats=FORMATS, cell_names={SOLVENT_REGION: "solvent"},
                              face_names=names)
    log(f"exported: {', '.join(sorted(str(p) for p in _flatten(paths)))}")

    surface_report = pygamer.report(protein, reference=raw)
    pygamer.write_report(surface_report, out / f"{stem}_surface_report")
    pygamer.plot_report(surface_report, out / f"{stem}_surface_report")
    tq = tet_report.quality_report(tets, per_cell=False)
    (out / f"{stem}_tet_quality.json").write_text(json.dumps(tq, indent=2, default=float))
    tet_report.plot_quality(tq, out, prefix=f"{stem}_tet_quality")
    log(f"reports: surface and tetrahedra quality, min dihedral {tq['dihedral']['min']:.1f} deg")

    markers, counts = np.unique(tets.face_markers, return_counts=True)
    summary.update(
        surface={"vertices": protein.n_vertices, "faces": protein.n_faces, "min_angle": min_angle(protein)},
        tets={"vertices": tets.n_vertices, "cells": tets.n_cells,
              "face_markers": {int(m): int(c) for m, c in zip(markers, counts)}},
        files=sorted(str(p) for p in _flatten(paths)),
        seconds=time.perf_counter() - t0)
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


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
    args = p.parse_args()
    run(args.pdb, args.output, spacing=args.spacing, margin=args.margin)
    print(f"protein workflow: outputs in {pathlib.Path(args.output).resolve()}")


if __name__ == "__main__":
    main()
