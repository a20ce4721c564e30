"""Mesh analysis for Python: quality, topology, self-intersections, curvature, fidelity, and the
mesh report (a JSON-serialisable dict), its writer (JSON + readable text) and its plots (PNG).

Every index in a result is a row of mesh.vertices / mesh.faces. Option defaults live in C++
(pygamer._core.QualityOptions, CurvatureOptions, DistanceOptions); keyword arguments override them
and unknown names or invalid values raise ValueError (naming the option and the value).
"""
import json
import math
import os

import numpy as np

from . import _core, _validate

CURVATURE_QUANTITIES = ("mean", "gaussian", "k1", "k2", "deviatoric")
SIGNED_QUANTITIES = ("mean", "gaussian", "k1", "k2")


def _require_mesh(mesh, name="mesh"):
    if not isinstance(mesh, _core.SurfaceMesh):
        raise TypeError(f"{name} must be a pygamer.SurfaceMesh, got {type(mesh).__name__}")


def mesh_quality(mesh, **options):
    """Quality metrics as a dict of numpy arrays and numbers (see docs/analysis.md).
    Options: min_angle_deg (15), max_angle_deg (150), wagon_wheel_valence (8),
    degeneracy_tolerance (1e-4 x mean edge length), angle_bin_deg (5), histogram_bins (20),
    aspect_ratio_histogram_max (10). Raises ValueError for an unknown option or an invalid value
    (e.g. a negative degeneracy_tolerance), TypeError for a mesh that is not a SurfaceMesh."""
    _require_mesh(mesh)
    return _core.mesh_quality(mesh, _validate.options(_core.QualityOptions, options or {}, "mesh_quality"))


def topology_summary(mesh):
    """Solid check (boundary / non-manifold / inconsistent edges, non-manifold vertices), components,
    Betti numbers, genus and boundary loops. Raises TypeError for a mesh that is not a SurfaceMesh."""
    _require_mesh(mesh)
    return _core.topology_summary(mesh)


def self_intersections(mesh):
    """(k, 2) int32 pairs of intersecting non-adjacent faces (rows, i < j). Raises TypeError for a
    mesh that is not a SurfaceMesh."""
    _require_mesh(mesh)
    return _core.self_intersections(mesh)


def curvature(mesh, method="mdsb", **options):
    """Per-vertex curvature: dict with mean, gaussian, k1, k2, deviatoric (n,) float64, normals (n, 3),
    boundary (n,) bool and, for method="jet", direction1/direction2 (n, 3). Options: jet_degree (2),
    jet_rings (2), smoothing_passes (0). Sign: positive mean curvature on a sphere with outward normals.
    Raises ValueError for an unknown option or method or an invalid option value, TypeError for a
    mesh that is not a SurfaceMesh."""
    _require_mesh(mesh)
    o = _validate.options(_core.CurvatureOptions, options or {}, "curvature")
    if method not in ("mdsb", "jet"):
        raise ValueError(f"method must be 'mdsb' or 'jet', got {method!r}")
    o.method = method
    return _core.curvature(mesh, o)


def surface_distance(a, b, **options):
    """Hausdorff and RMS distances between surfaces a and b (dict; see docs/analysis.md).
    Option: face_sample_order (2: 4 points per face besides the vertices). Raises ValueError for an
    unknown option, MeshError for a surface without faces, TypeError when a or b is not a
    SurfaceMesh."""
    _require_mesh(a, "a")
    _require_mesh(b, "b")
    return _core.surface_distance(a, b, _validate.options(_core.DistanceOptions, options or {}, "surface_distance"))


# ----------------------------------------------------------------------------- the report


def _plain(x):
    """numpy -> lists, non-finite floats -> None, recursively (so json.dumps works, strictly)."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return _plain(x.tolist())
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return x if math.isfinite(x) else None
    return x


def _distribution(values, bins=40, lo_pct=1.0, hi_pct=99.0):
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return {"count": 0}
    lo, hi = np.percentile(v, [lo_pct, hi_pct])
    if hi <= lo:
        lo, hi = lo - 0.5 * max(abs(lo), 1e-12), hi + 0.5 * max(abs(hi), 1e-12)
    counts, _ = np.histogram(np.clip(v, lo, hi), bins=bins, range=(lo, hi))
    return {
        "count": int(v.size), "min": float(v.min()), "max": float(v.max()), "mean": float(v.mean()),
        "median": float(np.median(v)), "p1": float(lo), "p99": float(hi),
        "histogram": {"lo": float(lo), "hi": float(hi), "counts": counts.tolist(),
                      "note": "range = 1st..99th percentile; values outside are clipped into the end bins"},
    }


def report(mesh, reference=None, *, quality=None, curvature_methods=("mdsb",), intersections=True,
           curvature_bins=40, distance=None):
    """Everything the analysis knows about `mesh`, as a JSON-serialisable dict.

    reference: another SurfaceMesh (e.g. the input before conditioning); adds "fidelity" (Hausdorff /
    RMS distances both ways, absolute and relative to the bounding-box diagonal).
    quality: dict of QualityOptions overrides; distance: dict of DistanceOptions overrides.
    curvature_methods: any of "mdsb", "jet" (each adds summaries and histograms per quantity).
    intersections: False skips the self-intersection search.
    Per-face and per-vertex arrays are not included (use mesh_quality()/curvature() for those);
    lists of offending elements are (rows of mesh.vertices / mesh.faces).
    Raises the errors of mesh_quality, curvature and surface_distance.
    """
    _require_mesh(mesh)
    q = mesh_quality(mesh, **(quality or {}))
    t = topology_summary(mesh)
    qopt = _validate.options(_core.QualityOptions, quality or {}, "mesh_quality")
    out = {
        "gamer_version": _core.__version__,
        "mesh": {"n_vertices": int(q["n_vertices"]), "n_edges": int(q["n_edges"]), "n_faces": int(q["n_faces"])},
        "geometry": {
            "surface_area": q["surface_area"], "volume": q["volume"],
            "area_centroid": q["area_centroid"], "volume_centroid": q["volume_centroid"],
            "bounding_box": {"lo": q["bounding_box"][0], "hi": q["bounding_box"][1]},
            "bounding_box_diagonal": q["bounding_box_diagonal"],
        },
        "quality": {
            "options": {n: getattr(qopt, n) for n in dir(qopt) if not n.startswith("_")},
            "angle_deg": q["angle"], "area": q["area"], "aspect_ratio": q["aspect_ratio"],
            "edge_length": q["edge_length"],
            "angle_histogram": q["angle_histogram"], "area_histogram": q["area_histogram"],
            "aspect_ratio_histogram": q["aspect_ratio_histogram"],
            "edge_length_histogram": q["edge_length_histogram"],
            "angles_below_min": q["angles_below_min"], "angles_above_max": q["angles_above_max"],
            "faces_below_min_angle": q["faces_below_min_angle"],
            "faces_above_max_angle": q["faces_above_max_angle"],
            "valence_counts": q["valence_counts"], "wagon_wheels": q["wagon_wheels"],
            "degenerate_faces": q["degenerate_faces"], "degenerate_edges": q["degenerate_edges"],
            "degeneracy_length": q["degeneracy_length"],
        },
        "topology": {k: v for k, v in t.items() if k != "component_of_face"},
    }
    if intersections:
        pairs = self_intersections(mesh)
        out["self_intersections"] = {
            "pairs": pairs, "n_pairs": int(pairs.shape[0]),
            "faces": np.unique(pairs.reshape(-1)), "n_faces": int(np.unique(pairs.reshape(-1)).size),
        }
    curv = {}
    for method in curvature_methods:
        c = curvature(mesh, method=method)
        entry = {q_: _distribution(c[q_], bins=curvature_bins) for q_ in CURVATURE_QUANTITIES}
        entry["boundary_vertices"] = int(np.count_nonzero(c["boundary"]))
        entry["underdetermined_fits"] = int(c["underdetermined_fits"])
        curv[method] = entry
    out["curvature"] = curv
    if reference is not None:
        _require_mesh(reference, "reference")
        out["fidelity"] = surface_distance(mesh, reference, **(distance or {}))
    return _plain(out)


def _fmt(x, digits=6):
    if x is None:
        return "n/a"
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return str(x)


def _text(r):
    lines = [f"GAMer mesh report (pygamer {r.get('gamer_version', '?')})", ""]
    m, g = r["mesh"], r["geometry"]
    lines += [f"Vertices {m['n_vertices']}, edges {m['n_edges']}, faces {m['n_faces']}",
              f"Surface area {_fmt(g['surface_area'])}, volume {_fmt(g['volume'])}",
              f"Bounding box {g['bounding_box']['lo']} .. {g['bounding_box']['hi']} "
              f"(diagonal {_fmt(g['bounding_box_diagonal'])})", ""]
    t = r["topology"]
    lines += ["Topology",
              f"  solid (closed, manifold, consistently oriented): {'yes' if t['solid'] else 'NO'}",
              f"  boundary edges {len(t['boundary_edges'])} in {t['boundary_loops']} loops, "
              f"non-manifold edges {len(t['nonmanifold_edges'])}, non-manifold vertices {len(t['nonmanifold_vertices'])}, "
              f"inconsistently oriented edges {len(t['inconsistent_edges'])}, isolated vertices {len(t['isolated_vertices'])}",
              f"  components {t['n_components']}, Betti numbers {t['betti']}, genus {t['genus']}, "
              f"Euler characteristic {t['euler_characteristic']}", ""]
    q = r["quality"]
    o = q["options"]
    lines += ["Quality",
              f"  angles (deg): min {_fmt(q['angle_deg']['min'])}, mean {_fmt(q['angle_deg']['mean'])}, max {_fmt(q['angle_deg']['max'])}",
              f"  angles below {o['min_angle_deg']} deg: {q['angles_below_min']} (in {len(q['faces_below_min_angle'])} faces); "
              f"above {o['max_angle_deg']} deg: {q['angles_above_max']} (in {len(q['faces_above_max_angle'])} faces)",
              f"  aspect ratio (1 = equilateral): min {_fmt(q['aspect_ratio']['min'])}, mean {_fmt(q['aspect_ratio']['mean'])}, max {_fmt(q['aspect_ratio']['max'])}",
              f"  edge length: min {_fmt(q['edge_length']['min'])}, mean {_fmt(q['edge_length']['mean'])}, max {_fmt(q['edge_length']['max'])}",
              f"  face area: min {_fmt(q['area']['min'])}, mean {_fmt(q['area']['mean'])}, max {_fmt(q['area']['max'])}",
              f"  valence: " + ", ".join(f"{k}: {n}" for k, n in enumerate(q["valence_counts"]) if n),
              f"  wagon wheels (valence >= {o['wagon_wheel_valence']}): {len(q['wagon_wheels'])}",
              f"  degenerate faces {len(q['degenerate_faces'])}, degenerate edges {len(q['degenerate_edges'])} "
              f"(tolerance {_fmt(q['degeneracy_length'])} = {o['degeneracy_tolerance']} x mean edge length)", ""]
    if "self_intersections" in r:
        s = r["self_intersections"]
        lines += [f"Self-intersections: {s['n_pairs']} pairs of faces, {s['n_faces']} faces involved", ""]
    for method, c in r.get("curvature", {}).items():
        lines.append(f"Curvature ({method}; positive = convex with outward normals)")
        for qn in CURVATURE_QUANTITIES:
            d = c[qn]
            if d.get("count", 0):
                lines.append(f"  {qn:10s} min {_fmt(d['min'])}, median {_fmt(d['median'])}, mean {_fmt(d['mean'])}, max {_fmt(d['max'])}")
        lines.append(f"  boundary vertices {c['boundary_vertices']}")
        lines.append("")
    if "fidelity" in r:
        f = r["fidelity"]
        lines += ["Fidelity (distance to the reference)",
                  f"  Hausdorff {_fmt(f['hausdorff'])} ({_fmt(100 * f['relative_hausdorff'], 4)} % of the diagonal), "
                  f"RMS {_fmt(f['rms'])} ({_fmt(100 * f['relative_rms'], 4)} %)",
                  f"  mesh -> reference: max {_fmt(f['a_to_b']['max'])}, rms {_fmt(f['a_to_b']['rms'])}; "
                  f"reference -> mesh: max {_fmt(f['b_to_a']['max'])}, rms {_fmt(f['b_to_a']['rms'])}", ""]
    return "\n".join(lines)


def write_report(report_dict, path_stem):
    """Write report_dict as <path_stem>.json and a readable <path_stem>.txt; returns both paths.
    Raises OSError when a file cannot be written."""
    stem = os.fspath(path_stem)
    json_path, txt_path = stem + ".json", stem + ".txt"
    with open(json_path, "w", encoding="utf-8") as f:
        json.dump(_plain(report_dict), f, indent=1, allow_nan=False)
    with open(txt_path, "w", encoding="utf-8") as f:
        f.write(_text(report_dict))
    return json_path, txt_path


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _figure():
    """(figure, axes) of one plot, the size every plot here has."""
    return _pyplot().subplots(figsize=(6, 3.5), dpi=100)


def _bars(ax, h, color):
    """The bars of the histogram h ({"counts", "lo", "hi"}: equal bins over lo..hi) on ax."""
    counts = np.asarray(h["counts"])
    edges = np.linspace(h["lo"], h["hi"], counts.size + 1)
    ax.bar(edges[:-1], counts, width=np.diff(edges), align="edge", color=color, edgecolor="white")


def _distribution_bars(ax, d, signed):
    """The histogram of distribution d (_distribution) on ax, with a line at 0 when signed values
    span it; nothing for an empty one."""
    if d.get("count", 0):
        h = d["histogram"]
        _bars(ax, h, "#2a9d8f")
        if signed and h["lo"] < 0 < h["hi"]:
            ax.axvline(0, color="black", lw=0.8)


def _save(fig, ax, path, xlabel, ylabel, title):
    """Labels the plot, writes it as a PNG to path and returns path."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path)
    _pyplot().close(fig)
    return path


def plot_angle_histogram(report_dict, path):
    """Bar chart of the face-angle histogram (degrees) with the min/max thresholds marked, written as
    a PNG to path (returned). report_dict is a report() dict."""
    o = report_dict["quality"]["options"]
    fig, ax = _figure()
    _bars(ax, report_dict["quality"]["angle_histogram"], "#3b75af")
    ax.axvline(o["min_angle_deg"], color="#c03030", ls="--", label=f"min {o['min_angle_deg']:g}°")
    ax.axvline(o["max_angle_deg"], color="#c08030", ls="--", label=f"max {o['max_angle_deg']:g}°")
    ax.set_xlim(0, 180)
    ax.legend()
    return _save(fig, ax, path, "face angle (degrees)", "angles", "Angle distribution")


def plot_valence(report_dict, path):
    """Bar chart of the vertex valence distribution, wagon wheels highlighted, written as a PNG to
    path (returned). report_dict is a report() dict."""
    counts = np.asarray(report_dict["quality"]["valence_counts"])
    n = report_dict["quality"]["options"]["wagon_wheel_valence"]
    k = np.arange(counts.size)
    fig, ax = _figure()
    ax.bar(k, counts, color=np.where(k >= n, "#c03030", "#3b75af"))
    return _save(fig, ax, path, f"valence (red: wagon wheels, >= {n})", "vertices", "Valence distribution")


def plot_curvature(report_dict, path, method=None, quantity="mean"):
    """Histogram of one curvature quantity (1st..99th percentile range) as a PNG at path (returned).

    method: a key of report_dict["curvature"] (default: the first); quantity: one of mean,
    gaussian, k1, k2, deviatoric. Raises ValueError when the report has no curvature, or not by
    method, or for an unknown quantity."""
    curv = report_dict.get("curvature", {})
    if not curv:
        raise ValueError("the report has no curvature (curvature_methods was empty)")
    method = method or next(iter(curv))
    if method not in curv:
        raise ValueError(f"the report has no curvature by {method!r} (has {sorted(curv)})")
    if quantity not in CURVATURE_QUANTITIES:
        raise ValueError(f"quantity must be one of {CURVATURE_QUANTITIES}, got {quantity!r}")
    fig, ax = _figure()
    _distribution_bars(ax, curv[method][quantity], quantity in SIGNED_QUANTITIES)
    return _save(fig, ax, path, f"{quantity} curvature ({method})", "vertices",
                 f"Curvature distribution: {quantity}")


def plot_report(report_dict, path_stem):
    """Write <stem>_angles.png, <stem>_valence.png and <stem>_curvature.png (if the report has
    curvature); returns the paths written. Raises OSError when a file cannot be written."""
    stem = os.fspath(path_stem)
    paths = [plot_angle_histogram(report_dict, stem + "_angles.png"), plot_valence(report_dict, stem + "_valence.png")]
    if report_dict.get("curvature"):
        paths.append(plot_curvature(report_dict, stem + "_curvature.png"))
    return paths


def plot_values_histogram(values, path, label="value", title=None, bins=40, lo_pct=1.0, hi_pct=99.0,
                          signed=False):
    """Histogram PNG of any per-element values (e.g. one curvature quantity) over the lo_pct..hi_pct
    percentile range (values outside are clipped into the end bins); a line marks 0 when signed."""
    fig, ax = _figure()
    _distribution_bars(ax, _distribution(values, bins=bins, lo_pct=lo_pct, hi_pct=hi_pct), signed)
    return _save(fig, ax, path, label, "count", title or f"Distribution: {label}")
