"""One object of a batch run, start to finish: the task each Dask worker (or the serial loop) runs.

    surface (label_surfaces on the object's crop, or the mesh file) -> repair -> conditioning recipe
    -> report -> optional tetrahedralization -> files -> the object's manifest row

Python errors become an "error" row naming the stage; the row is written to <out>/<name>.result.json
by the process that meshed the object (written whole or not at all), so finished objects survive
the death of the client and a rerun skips them.
"""
import json
import os
import time

import numpy as np

from . import _batch_recipe
from .mesh import read
from .molecules import label_surfaces
from .repair import repair_self_intersections
from .report import report, self_intersections
from .smoothing import orient_outward
from .coarsen import fill_holes
from .tetrahedralize import tetrahedralize, write_tet
from .vertex_curvature import boundary_vertex_curvature


def result_path(out, name):
    return os.path.join(out, f"{name}.result.json")


def write_result(out, row):
    """Write the row atomically (a reader sees the old file or the new one, never half of one)."""
    path = result_path(out, row["name"])
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(row, f)
    os.replace(tmp, path)


def _dilate(mask):
    """mask grown by one voxel towards its 26 neighbours (the cube of 8 samples a contour tetrahedron
    belongs to reaches one voxel along each axis and diagonal)."""
    grown = mask.copy()
    for axis in range(3):
        a = grown.copy()
        head, tail = [slice(None)] * 3, [slice(None)] * 3
        head[axis], tail[axis] = slice(1, None), slice(None, -1)
        a[tuple(head)] |= grown[tuple(tail)]
        a[tuple(tail)] |= grown[tuple(head)]
        grown = a
    return grown


def volume_surface_of(source, label, lo, hi):
    """The raw surface of one label from its crop lo..hi (z, y, x; one voxel of margin included):
    label_surfaces of the label and the labels it touches, so shared interfaces are the same
    triangles as in the neighbour's mesh; labels farther away are left out (they cannot change it)."""
    crop = source.read(lo, hi)
    own = crop == label
    near = np.unique(crop[_dilate(own) & ~own])
    crop = np.where(np.isin(crop, np.r_[near[near != 0], label]), crop, 0)
    size = np.asarray(source.voxel_size)
    origin = np.asarray(source.origin) + np.asarray(lo[::-1], dtype=float) * size
    meshes, _ = label_surfaces(crop, spacing=size, origin=origin)
    return meshes[label]


def repair(mesh):
    """Make a surface closed, outward and free of self-intersections where it is not; returns what was
    done ({} for a clean surface, such as every volume's)."""
    done = {}
    topo = mesh.topology()
    if len(topo["boundary_edges"]):
        done["holes_filled"] = fill_holes(mesh)["holes_filled"]
    if not topo["consistently_oriented"] or mesh.n_faces and _negative(mesh):
        done["faces_flipped"] = orient_outward(mesh)["faces_flipped"]
    # The search alone is far quicker than the repair's own first pass (which also looks for pleats).
    if len(self_intersections(mesh)):
        r = repair_self_intersections(mesh)
        done["intersecting_pairs_repaired"] = r["pairs_before"] - r["pairs_after"]
    return done


def _negative(mesh):
    V, F = mesh.vertices, mesh.faces
    return np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() < 0


def figures(r):
    """The manifest's figures from a report() dict (with fidelity to the raw surface)."""
    curv = r["curvature"]["mdsb"]
    return {
        "vertices": r["mesh"]["n_vertices"], "faces": r["mesh"]["n_faces"],
        "volume": r["geometry"]["volume"], "area": r["geometry"]["surface_area"],
        "genus": r["topology"]["genus"], "components": r["topology"]["n_components"],
        "solid": r["topology"]["solid"], "self_intersections": r["self_intersections"]["n_pairs"],
        "min_angle": r["quality"]["angle_deg"]["min"], "max_angle": r["quality"]["angle_deg"]["max"],
        "hausdorff": r["fidelity"]["hausdorff"],
        "mean_curvature_mean": curv["mean"].get("mean"), "mean_curvature_min": curv["mean"].get("min"),
        "mean_curvature_max": curv["mean"].get("max"),
        "gaussian_curvature_mean": curv["gaussian"].get("mean"),
        "gaussian_curvature_min": curv["gaussian"].get("min"),
        "gaussian_curvature_max": curv["gaussian"].get("max"),
    }


def _tets(mesh, label, stem, tet):
    """Tetrahedralize the object: cells get its label, interface faces keep the neighbour's label and
    faces on the background get the object's own (so every boundary face is marked). With
    tet["curvature"] (a pygamer.curvature method) the surface's curvature goes next to the mesh."""
    domain = mesh.copy()
    markers = domain.markers
    domain.set_markers(np.where(markers == 0, label, markers))
    domain.domain_marker = label
    tets, _ = tetrahedralize(domain, **tet["options"])
    method = tet.get("curvature")
    point_data = {"curvature": boundary_vertex_curvature(tets, domain, method=method)} if method else None
    return tets.n_cells, write_tet(tets, stem, formats=tet["formats"], point_data=point_data)


def mesh_object(job):
    """Mesh one object; returns its manifest row (also written as <out>/<name>.result.json).

    job: label, name, out (folder of the object files), source (a _batch_source source), lo/hi (the
    crop, for volumes) and box (its manifest columns) or file (for mesh folders), recipe (checked steps), tetrahedralize (None or
    {"options", "formats"})."""
    start = time.perf_counter()
    row = {"label": job["label"], "name": job["name"], "status": "ok", "message": "", **job.get("box", {}),
           "worker_pid": os.getpid()}
    stage = "surface"
    try:
        if "file" in job:
            raw = read(os.path.join(job["source"].path, job["file"]))
        else:
            raw = volume_surface_of(job["source"], job["label"], job["lo"], job["hi"])
        row["faces_raw"] = raw.n_faces
        row["neighbours"] = " ".join(str(m) for m in np.unique(raw.markers) if m != 0)
        mesh = raw.copy()
        stage = "repair"
        row["repairs"] = json.dumps(repair(mesh), sort_keys=True)
        stage = "conditioning"
        _batch_recipe.apply(job["recipe"], mesh, freeze_interfaces=bool(row["neighbours"]))
        stage = "report"
        r = report(mesh, raw)
        row.update(figures(r))
        stage = "writing files"
        stem = os.path.join(job["out"], job["name"])
        mesh.write(stem + ".ply")
        with open(stem + ".report.json", "w", encoding="utf-8") as f:
            json.dump(r, f)
        row["surface"], row["report"] = stem + ".ply", stem + ".report.json"
        if job.get("tetrahedralize"):
            stage = "tetrahedralization"
            row["tets"], files = _tets(mesh, job["label"], stem + "_tets", job["tetrahedralize"])
            row["tet_files"] = " ".join(files)
    except Exception as e:        # one object's failure is its row, the run goes on
        row.update(status="error", message=f"{stage}: {type(e).__name__}: {e}")
    row["seconds"] = round(time.perf_counter() - start, 4)
    write_result(job["out"], row)
    return row
