"""The seed's cell workflow (Figs. 1 and 3) in plain pygamer + dolfinx, no Blender:

    organelle surfaces -> repair -> conditioning -> enclosing box -> cytosol = box minus the organelles
    -> markers -> tetrahedralize -> FEM exports -> solve du/dt = D lap u - u/tau with an inward flux
    J_in on the t-tubule membrane -> solution at several times (XDMF), PNG snapshots, balance check.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/cell_workflow.py \\
        /work/shared/data/cell_meshes/cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj --output cell-output

The input is a closed surface in nm with one or more components (the CRU of the GAMer tutorial has
four: sarcoplasmic reticulum, two mitochondria and the t-tubule). Every component is an organelle,
a hole in the cytosol. The t-tubule is the component given by --tubule-component (index in the
largest-first order of pygamer.split_components; default: the smallest one, which is the t-tubule
of the CRU). Markers: t-tubule membrane 30 (TUBULE_MARKER, as in the tutorial), the other organelle
membranes 20 (ORGANELLE_MARKER), the box 10 (BOX_MARKER); the cytosol is region 1.

Units: nm and us. Defaults are the GAMer tutorial's (cru_diffusion notebook): D = 30 nm^2/us,
tau = 500 us, J_in = 0.5 (amount per nm^2 per us), dt = 100 us, 50 steps (T = 5000 us = 10 tau, so
the total amount ends 1.1e-4 below its steady value J_in |Gamma| tau). docs/workflow-cell.md has
the details and measured figures.

Every step prints one line; the last line names the output folder. Any failure raises (a repair
that cannot close the surface, a balance residual above 1e-6 at any step).
"""
import argparse
import json
import pathlib
import sys
import time

import numpy as np

import pygamer

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import reaction_diffusion  # noqa: E402

TUBULE_MARKER = 30
ORGANELLE_MARKER = 20
BOX_MARKER = 10
CYTOSOL_REGION = 1
FORMATS = ("xdmf", "vtu", "dolfin_xml", "gmsh")
BALANCE_TOLERANCE = 1e-6
FACE_NAMES = {TUBULE_MARKER: "t_tubule", ORGANELLE_MARKER: "organelles", BOX_MARKER: "box"}
#: Faces with an angle below this (degrees) left by the smoothings sit at folds: see clean_folds.
FOLD_ANGLE = 15.0
#: Smoothing iterations after the folds are cut out (clean_folds).
FOLD_SMOOTH_ITERATIONS = 3

#: Mesh options (mesh_part) and their defaults, with what they mean.
MESH_DEFAULTS = {
    "tubule_component": None,     # component with the influx, 0 = largest (None: the smallest)
    "min_component_faces": 20,    # components with fewer faces are dropped in the repair
    "max_hole_edges": 1000,       # larger holes are left open (and stop the workflow)
    "repair_iterations": 8,       # repair_self_intersections rounds, when the surface intersects itself
    "smooth_iterations": 5,       # iterations of each of the two smoothing steps
    "coarsen_rate": 1.6,          # coarsen_dense rate
    "coarsen_iterations": 2,      # coarsen_dense passes
    "margin": 0.1,                # box margin, a fraction of the surfaces' largest side
    "box_edge_factor": 2.0,       # box edge length / mean edge length of the surface
    "max_radius_edge_ratio": 1.3,  # TetGen quality bound
    "min_dihedral_angle": 10.0,   # TetGen quality bound, degrees
    "size_gradation": None,       # size field: tets grow away from the surfaces at this gradation (None = off)
    "max_size": None,             # size field: largest tet edge length, nm (None = no cap)
    "export_curvature": "mdsb",   # membranes' mean curvature next to the mesh for SMART: mdsb, jet or none
}
# The command line's types of the options whose default is None.
_NONE_DEFAULT_TYPES = {"tubule_component": int, "size_gradation": float, "max_size": float}
CURVATURE_CHOICES = ("none", "mdsb", "jet")
#: Solver parameters (nm, us), the GAMer tutorial's values (cru_diffusion notebook).
SOLVE_DEFAULTS = {
    "D": 30.0,                    # diffusion coefficient, nm^2/us
    "tau": 500.0,                 # decay time, us
    "J_in": 0.5,                  # influx on the t-tubule membrane, amount per nm^2 per us
    "dt": 100.0,                  # time step, us
    "steps": 50,                  # time steps (T = 5000 us = 10 tau)
    "snapshot_every": 10,         # steps between snapshots (XDMF time steps and PNGs)
}


class WorkflowError(RuntimeError):
    """A step of the workflow cannot go on; the message says what is wrong and what to do."""


def min_angle(mesh):
    return pygamer.mesh_quality(mesh)["angle"]["min"]


def _rows(rows, limit=8):
    rows = [int(r) for r in np.asarray(rows).ravel()]
    if not rows:
        return "none"
    text = ", ".join(str(r) for r in rows[:limit])
    return text + (f", ... ({len(rows)} in all)" if len(rows) > limit else "")


def _pairs(pairs, limit=5):
    pairs = np.asarray(pairs).reshape(-1, 2)
    if not len(pairs):
        return "none"
    text = ", ".join(f"({a}, {b})" for a, b in pairs[:limit])
    return text + (f", ... ({len(pairs)} in all)" if len(pairs) > limit else "")


def _subset(mesh, keep_faces):
    """The faces keep_faces (bool mask) of mesh as a new SurfaceMesh without unused vertices."""
    F = mesh.faces[keep_faces]
    used, inverse = np.unique(F.ravel(), return_inverse=True)
    return pygamer.SurfaceMesh.from_arrays(mesh.vertices[used], inverse.reshape(-1, 3),
                                           mesh.markers[keep_faces])


def repair(mesh, min_component_faces, max_hole_edges, repair_iterations=MESH_DEFAULTS["repair_iterations"]):
    """Makes the surface fit for tetrahedralization with what pygamer has; returns (mesh, record).

    1. components with fewer than min_component_faces faces are dropped (specks, loose triangles);
    2. non-manifold edges or vertices cannot be repaired here: WorkflowError naming them;
    3. pygamer.orient_outward: consistent winding, closed components turned outward;
    4. pygamer.fill_holes for boundary loops up to max_hole_edges edges (then oriented again);
    5. a surface still not closed: WorkflowError naming the open loops;
    6. a surface that intersects itself (tetrahedralize refuses it; EM segmentations often do):
       pygamer.repair_self_intersections (repair_iterations rounds), which also cuts the surface's pleats
       (folds of more than 120 degrees, where conditioning cannot raise the angles); intersections
       still left: WorkflowError naming the faces. A surface that does not intersect itself is left
       as it is, pleats and all.
    (A closed manifold surface that still cannot be oriented is left to tetrahedralize's own check.)
    record says what each step did; a step that changed nothing says "nothing to do".
    """
    record = {}
    n_comp, label = mesh.components()
    sizes = np.bincount(label, minlength=n_comp)
    tiny = np.flatnonzero(sizes < min_component_faces)
    if len(tiny):
        mesh = _subset(mesh, ~np.isin(label, tiny))
    record["tiny_components"] = (f"dropped {len(tiny)} of {n_comp} components with fewer than "
                                 f"{min_component_faces} faces ({int(sizes[tiny].sum())} faces)"
                                 if len(tiny) else "nothing to do")
    topo = mesh.topology()
    if not topo["manifold"]:
        raise WorkflowError(
            f"the surface is not manifold: non-manifold edges {_pairs(topo['nonmanifold_edges'])}, "
            f"non-manifold vertices {_rows(topo['nonmanifold_vertices'])}; "
            "separate or delete those faces in a mesh editor (Blender: Select > Select All by Trait > "
            "Non Manifold)")
    turned = pygamer.orient_outward(mesh)
    holes = pygamer.fill_holes(mesh, max_hole_edges=max_hole_edges)
    if holes["holes_filled"]:
        again = pygamer.orient_outward(mesh)
        turned["faces_flipped"] += again["faces_flipped"]
        turned["components_turned"] += again["components_turned"]
    record["orientation"] = (f"flipped {turned['faces_flipped']} faces, turned "
                             f"{turned['components_turned']} components outward"
                             if turned["faces_flipped"] or turned["components_turned"] else "nothing to do")
    record["holes"] = (f"filled {holes['holes_filled']} of {holes['holes_found']} holes "
                       f"({holes['faces_added']} faces added)" if holes["holes_found"] else "nothing to do")
    topo = mesh.topology()
    if not topo["closed"]:
        open_loops = [h for h in holes["holes"] if h["status"] != "filled"]
        loops = "; ".join(f"{len(h['loop'])} edges ({h['status'].replace('_', ' ')}) through vertices "
                          f"{_rows(h['loop'], 5)}" for h in open_loops)
        raise WorkflowError(
            f"the surface is not closed: {len(topo['boundary_edges'])} boundary edges in "
            f"{len(open_loops)} open loops left after hole filling (max_hole_edges {max_hole_edges}): "
            f"{loops}; close them in a mesh editor or raise max_hole_edges")
    record["intersections"] = repair_intersections(mesh, repair_iterations)
    record.update(vertices=mesh.n_vertices, faces=mesh.n_faces, components=int(topo["components"]))
    return mesh, record


def repair_intersections(mesh, repair_iterations):
    """Step 6 of repair (closed, oriented mesh, changed in place); returns what it did."""
    pairs = len(pygamer.self_intersections(mesh))
    if not pairs:
        return "nothing to do"
    r = pygamer.repair_self_intersections(mesh, max_iterations=repair_iterations)
    if r["pairs_after"]:
        raise WorkflowError(
            f"the surface still intersects itself after repair_self_intersections ({r['iterations']} "
            f"iterations): {r['pairs_after']} pairs of faces, faces {_rows(r['faces_left'])}; raise "
            "repair_iterations or cut them out in a mesh editor")
    return (f"cut out {pairs} intersecting pairs ({r['faces_removed']} faces removed, {r['faces_added']} "
            f"added, {r['iterations']} iterations; pleat faces {r['pleat_faces_before']} -> "
            f"{r['pleat_faces_after']}; volume {100 * (r['volume_after'] / r['volume_before'] - 1):+.2f} %)")


def condition(mesh, smooth_iterations, coarsen_rate, coarsen_iterations):
    """gamer_sequence, then clean_folds (in place); returns a dict of what each step did."""
    steps = gamer_sequence(mesh, smooth_iterations, coarsen_rate, coarsen_iterations)
    steps["folds"] = clean_folds(mesh)
    return steps


def gamer_sequence(mesh, smooth_iterations, coarsen_rate, coarsen_iterations):
    """GAMer's conditioning sequence: smooth, coarsen dense, smooth, normal smooth (in place);
    returns a dict of what each did."""
    s1 = pygamer.smooth_surface(mesh, iterations=smooth_iterations)
    c = pygamer.coarsen_dense(mesh, rate=coarsen_rate, iterations=coarsen_iterations)
    s2 = pygamer.smooth_surface(mesh, iterations=smooth_iterations)
    ns = pygamer.normal_smooth(mesh)
    return {"smooth_1_moved": s1["vertices_moved"], "coarsen_removed": c["vertices_before"] - c["vertices_after"],
            "smooth_2_moved": s2["vertices_moved"], "normal_smooth_moved": ns["vertices_moved"]}


def faces_below(mesh, angle):
    return len(pygamer.mesh_quality(mesh, min_angle_deg=angle)["faces_below_min_angle"])


def clean_folds(mesh):
    """Last step of condition (mesh changed in place); returns what it did. The faces that the
    smoothings leave with an angle below FOLD_ANGLE sit at folds, pleats whose faces' normals are
    more than 120 degrees apart, which no smoothing opens and where coarsening finds no better fill
    (docs/conditioning.md). pygamer.repair_self_intersections cuts those pleats out with a small
    neighbourhood and refills the holes; FOLD_SMOOTH_ITERATIONS of smoothing then even the new faces.
    When the cut cannot be refilled the repair leaves the mesh as it was, and the record says why. A
    surface without such faces is left alone."""
    def small_faces(n):
        return f"{n} {'face' if n == 1 else 'faces'} below {FOLD_ANGLE:g} deg"
    found = faces_below(mesh, FOLD_ANGLE)
    if not found:
        return "nothing to do"
    before = min_angle(mesh)
    try:
        r = pygamer.repair_self_intersections(mesh)
    except pygamer.MeshError as e:
        return f"{small_faces(found)}, not cleaned up: {e}"
    pygamer.smooth_surface(mesh, iterations=FOLD_SMOOTH_ITERATIONS)
    return (f"{small_faces(found)}: cut out the pleats (pleat faces {r['pleat_faces_before']} -> "
            f"{r['pleat_faces_after']}; {r['faces_removed']} faces removed, {r['faces_added']} added), smoothed "
            f"{FOLD_SMOOTH_ITERATIONS} times; min angle {before:.1f} -> {min_angle(mesh):.1f} deg, "
            f"{small_faces(faces_below(mesh, FOLD_ANGLE))} left")


def mark_organelles(mesh, tubule_component=None):
    """Markers per face: TUBULE_MARKER on the t-tubule component, ORGANELLE_MARKER on the others.
    tubule_component indexes the components largest first (None = the smallest). Returns the index."""
    n, label = mesh.components()
    sizes = np.bincount(label, minlength=n)
    order = np.argsort(-sizes, kind="stable")          # largest first, as split_components
    k = n - 1 if tubule_component is None else int(tubule_component)
    if not 0 <= k < n:
        raise WorkflowError(f"tubule component {k} does not exist: the surface has {n} components "
                            f"(0 = largest, {n - 1} = smallest)")
    mesh.set_markers(np.where(label == order[k], TUBULE_MARKER, ORGANELLE_MARKER).astype(np.int32))
    return k


def signed_volume(V, F):
    return float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6)


def size_field(o):
    """pygamer.tetrahedralize's size_field for the options o: None without size_gradation, else the
    local boundary edge lengths at the surfaces, growing at size_gradation up to max_size."""
    if o["size_gradation"] is None:
        return None
    return {"surface_size": None, "gradation": o["size_gradation"], "max_size": o["max_size"]}


def cytosol_box(mesh, margin, box_edge_factor):
    """The enclosing box of the cytosol (region CYTOSOL_REGION, faces BOX_MARKER, edges box_edge_factor times
    the surface's mean edge) around the marked organelle surface, which becomes a hole; returns (box, the
    box's stats)."""
    V, F = mesh.vertices, mesh.faces
    mean_edge = float(np.linalg.norm(V[F[:, 1]] - V[F[:, 0]], axis=1).mean())
    box, bstats = pygamer.enclosing_box([mesh], margin=margin, relative=True, marker=BOX_MARKER,
                                        edge_length=box_edge_factor * mean_edge, return_stats=True)
    box.domain_marker = CYTOSOL_REGION
    mesh.is_hole = True
    return box, bstats


def mesh_part(surface_path, out, log=print, **options):
    """Steps 1-7: read, repair, condition, box, markers, tetrahedralize, export. options: the keys of
    MESH_DEFAULTS. Returns a summary dict (the XDMF path under "xdmf")."""
    unknown = set(options) - set(MESH_DEFAULTS)
    if unknown:
        raise TypeError(f"unknown mesh options {sorted(unknown)}; valid: {sorted(MESH_DEFAULTS)}")
    o = {**MESH_DEFAULTS, **options}
    if o["export_curvature"] not in CURVATURE_CHOICES:     # before the minutes of meshing
        raise WorkflowError(f"export_curvature must be one of {', '.join(CURVATURE_CHOICES)}, "
                            f"got {o['export_curvature']!r}")
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stem = pathlib.Path(surface_path).stem.split(".")[0]
    mesh = pygamer.read(surface_path)
    summary = {"input": str(surface_path), "options": o,
               "input_surface": {"vertices": mesh.n_vertices, "faces": mesh.n_faces}}
    log(f"read {surface_path}: {mesh.n_vertices} vertices, {mesh.n_faces} faces")

    mesh, rec = repair(mesh, min_component_faces=o["min_component_faces"], max_hole_edges=o["max_hole_edges"],
                       repair_iterations=o["repair_iterations"])
    summary["repair"] = rec
    steps = ("tiny_components", "orientation", "holes", "intersections")
    log("repair: " + "; ".join(f"{k.replace('_', ' ')}: {rec[k]}" for k in steps))

    angle_before = min_angle(mesh)
    summary["conditioning"] = condition(mesh, o["smooth_iterations"], o["coarsen_rate"], o["coarsen_iterations"])
    summary["conditioning"].update(min_angle_before=angle_before, min_angle_after=min_angle(mesh))
    k = mark_organelles(mesh, o["tubule_component"])
    V, F = mesh.vertices, mesh.faces
    summary["surface"] = {"vertices": mesh.n_vertices, "faces": mesh.n_faces,
                          "components": int(mesh.components()[0]), "tubule_component": k,
                          "volume": signed_volume(V, F)}
    mesh.write(out / f"{stem}_conditioned.ply")
    log(f"conditioned: {mesh.n_vertices} vertices, {mesh.n_faces} faces, min angle {angle_before:.1f} -> "
        f"{summary['conditioning']['min_angle_after']:.1f} deg (folds: {summary['conditioning']['folds']}); "
        f"t-tubule = component {k} "
        f"({int(np.count_nonzero(mesh.markers == TUBULE_MARKER))} faces, marker {TUBULE_MARKER})")

    box, bstats = cytosol_box(mesh, o["margin"], o["box_edge_factor"])
    lo, hi = np.asarray(bstats["lo"]), np.asarray(bstats["hi"])
    summary["box"] = {"lo": lo.tolist(), "hi": hi.tolist(), "faces": box.n_faces, "volume": float(np.prod(hi - lo))}
    log(f"enclosing box: {' x '.join(f'{x:.0f}' for x in hi - lo)} nm, {box.n_faces} faces (marker {BOX_MARKER})")

    tets, tstats = pygamer.tetrahedralize([box, mesh], max_radius_edge_ratio=o["max_radius_edge_ratio"],
                                          min_dihedral_angle=o["min_dihedral_angle"], size_field=size_field(o))
    log(f"tetrahedralized the cytosol: {tets.n_vertices} vertices, {tets.n_cells} tetrahedra "
        f"(TetGen {tstats['tetgen_seconds']:.1f} s)")
    point_data = None
    if o["export_curvature"] != "none":
        point_data = {"curvature": curvature_on_tets(tets, [box, mesh], o["export_curvature"], summary, log)}
    files = pygamer.write_tet(tets, out / f"{stem}_cytosol", formats=FORMATS, point_data=point_data,
                              cell_names={CYTOSOL_REGION: "cytosol"}, face_names=FACE_NAMES)
    log(f"exported: {', '.join(sorted(pathlib.Path(f).name for f in files))}")
    markers, counts = np.unique(tets.face_markers, return_counts=True)
    summary["tets"] = {"vertices": tets.n_vertices, "cells": tets.n_cells,
                       "face_markers": {int(m): int(c) for m, c in zip(markers, counts)},
                       "tetgen_seconds": tstats["tetgen_seconds"], "bounds": tstats.get("bounds")}
    summary["files"] = sorted(str(f) for f in files)
    summary["xdmf"] = str(out / f"{stem}_cytosol.xdmf")
    return summary


def curvature_on_tets(tets, surfaces, method, summary, log):
    """The surfaces' mean curvature on the tet vertices (0 inside), as SMART reads it next to the mesh;
    its range on the t-tubule membrane goes into summary["curvature"]."""
    kh = pygamer.boundary_vertex_curvature(tets, surfaces, method=method)
    on_tubule = np.unique(tets.faces[tets.face_markers == TUBULE_MARKER])
    summary["curvature"] = {"method": method, "t_tubule_vertices": int(on_tubule.size),
                            **{f"t_tubule_{k}": float(f(kh[on_tubule])) for k, f in
                               (("min", np.min), ("mean", np.mean), ("max", np.max))}}
    c = summary["curvature"]
    log(f"curvature ({method}) on the t-tubule membrane's {on_tubule.size} vertices: "
        f"{c['t_tubule_min']:.3g} .. {c['t_tubule_max']:.3g} per nm, mean {c['t_tubule_mean']:.3g}")
    return kh


def _membrane_triangles(V_space, facet_tags, marker):
    """(dof coordinates (n,3), (k,3) dof rows of the marked facets) for P1 on a first-order mesh:
    a P1 dof sits on a vertex, so a facet's dofs are its vertices' dofs."""
    domain = V_space.mesh
    tdim = domain.topology.dim
    domain.topology.create_connectivity(tdim - 1, 0)
    domain.topology.create_connectivity(tdim, 0)
    c2v = domain.topology.connectivity(tdim, 0).array.reshape(-1, 4)
    cell_dofs = V_space.dofmap.list.array.reshape(-1, 4)
    vertex_dof = np.empty(domain.topology.index_map(0).size_local + domain.topology.index_map(0).num_ghosts,
                          dtype=np.int64)
    vertex_dof[c2v.ravel()] = cell_dofs.ravel()
    f2v = domain.topology.connectivity(tdim - 1, 0)
    facets = facet_tags.indices[facet_tags.values == marker]
    tris = np.array([f2v.links(f) for f in facets], dtype=np.int64).reshape(-1, 3)
    return V_space.tabulate_dof_coordinates(), vertex_dof[tris]


def plot_snapshots(snapshots, X, tris, path_stem, vmax):
    """One PNG per snapshot: the t-tubule membrane coloured by u (a shared colour scale)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    paths = []
    cmap = plt.get_cmap("viridis")
    lo, hi = X[tris.ravel()].min(0), X[tris.ravel()].max(0)
    for t, u in snapshots:
        fig = plt.figure(figsize=(6, 5), dpi=100)
        ax = fig.add_subplot(projection="3d")
        colors = cmap(np.clip(u[tris].mean(axis=1) / vmax, 0, 1))
        ax.add_collection3d(Poly3DCollection(X[tris], facecolors=colors, edgecolors="none"))
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(lo[2], hi[2]), xlabel="x (nm)",
               ylabel="y (nm)", zlabel="z (nm)", title=f"u on the t-tubule membrane, t = {t:g} us")
        ax.set_box_aspect(hi - lo)
        ax.locator_params(nbins=4)
        fig.colorbar(plt.cm.ScalarMappable(norm=plt.Normalize(0, vmax), cmap=cmap), ax=ax, shrink=0.7, label="u")
        path = f"{path_stem}_t{t:06.0f}us.png"
        fig.savefig(path)
        plt.close(fig)
        paths.append(path)
    return paths


def plot_amount(result, path):
    """Total amount against time with its steady value J_in |Gamma| tau."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    ax.plot(result["times"], result["amounts"], "o-", label="int u dx")
    steady = result["J_in"] * result["membrane_area"] * result["tau"]
    ax.axhline(steady, color="k", ls="--", label="J_in |Gamma| tau")
    ax.set(xlabel="t (us)", ylabel="total amount", title="total amount in the cytosol")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return str(path)


def simulate(xdmf, out, membrane_marker=TUBULE_MARKER, log=print, **params):
    """Steps 8-9: the solve on the exported mesh, PNG snapshots, the balance check. params: the keys
    of SOLVE_DEFAULTS. Returns the solver's dict plus the PNG paths; raises WorkflowError when the
    balance residual exceeds BALANCE_TOLERANCE at any step."""
    p = {**SOLVE_DEFAULTS, **params}
    out = pathlib.Path(out)
    domain, facets = reaction_diffusion.read_mesh(xdmf)
    snapshots = []
    t0 = time.perf_counter()
    result, u = reaction_diffusion.solve(domain, facets, membrane_marker, D=p["D"], tau=p["tau"], J_in=p["J_in"],
                                         dt=p["dt"], steps=p["steps"], out_dir=out,
                                         snapshot_every=p["snapshot_every"],
                                         on_snapshot=lambda t, f: snapshots.append((t, f.x.array.copy())))
    result["solve_seconds"] = time.perf_counter() - t0
    bad = [(n + 1, r) for n, r in enumerate(result["balance_residuals"]) if not r <= BALANCE_TOLERANCE]
    if bad:
        raise WorkflowError(f"balance d/dt int u = J_in |Gamma| - (1/tau) int u fails at steps "
                            f"{', '.join(f'{n} (residual {r:.2e})' for n, r in bad[:5])}: tolerance "
                            f"{BALANCE_TOLERANCE:g}; the linear solve is not accurate enough")
    log(f"solved {p['steps']} steps of {p['dt']:g} us on {domain.topology.index_map(3).size_local} tetrahedra "
        f"({result['solve_seconds']:.1f} s): membrane area {result['membrane_area']:.6g} nm^2, total amount "
        f"{result['amounts'][-1]:.6g} (steady {p['J_in'] * result['membrane_area'] * p['tau']:.6g}), max balance "
        f"residual {result['max_balance_residual']:.1e}")
    X, tris = _membrane_triangles(u.function_space, facets, membrane_marker)
    vmax = max(float(s[1].max()) for s in snapshots) or 1.0
    result["snapshots"] = [t for t, _ in snapshots]
    result["pngs"] = plot_snapshots(snapshots, X, tris, str(out / "u_membrane"), vmax)
    result["pngs"].append(plot_amount(result, out / "total_amount.png"))
    result["solution"] = str(out / "solution.xdmf")
    log(f"snapshots: solution.xdmf at t = {', '.join(f'{t:g}' for t in [0.0] + result['snapshots'])} us; "
        f"{len(result['pngs'])} PNGs")
    return result


def run(surface_path, output, solve=None, log=print, **mesh_options):
    """The whole workflow; writes output/summary.json and returns the summary dict.
    solve: dict of solver parameters (SOLVE_DEFAULTS keys); mesh_options: see mesh_part."""
    t0 = time.perf_counter()
    summary = mesh_part(surface_path, output, log=log, **mesh_options)
    summary["mesh_seconds"] = time.perf_counter() - t0
    summary["solve"] = simulate(summary["xdmf"], output, log=log, **(solve or {}))
    summary["seconds"] = time.perf_counter() - t0
    (pathlib.Path(output) / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("surface", help="closed organelle surface(s) in nm (.obj .off .ply .stl ...)")
    p.add_argument("--output", default="cell-output", help="output folder")
    for key, value in {**MESH_DEFAULTS, **SOLVE_DEFAULTS}.items():
        p.add_argument(f"--{key.replace('_', '-')}", type=_NONE_DEFAULT_TYPES.get(key, type(value)), default=value,
                       dest=key, help=f"default {value} (MESH_DEFAULTS / SOLVE_DEFAULTS say what it is)")
    a = p.parse_args()
    run(a.surface, a.output, solve={key: getattr(a, key) for key in SOLVE_DEFAULTS},
        **{key: getattr(a, key) for key in MESH_DEFAULTS})
    print(f"cell workflow: outputs in {pathlib.Path(a.output).resolve()}")


if __name__ == "__main__":
    try:
        main()
    except (WorkflowError, pygamer.MeshError, OSError) as e:
        raise SystemExit(f"cell workflow: error: {e}") from None
