"""Coarsening (vertex removal) and hole filling. Defaults live in C++ (pygamer._core.*Options)."""
import numpy as np

from . import _core, _validate
from .smoothing import _progress  # the progress check every conditioning call shares

#: Why a vertex whose criterion was met was kept (the strings of stats["kept_reasons"]).
KEEP_REASONS = ("boundary", "nonmanifold", "marker_interface", "masked", "no_valid_triangulation",
                "inconsistent_orientation", "would_lower_min_angle", "would_intersect")

# The C++ defaults, read once: the keyword defaults of the functions below are these fields.
_DENSE, _FLAT, _BOTH = _core.CoarsenDenseOptions(), _core.CoarsenFlatOptions(), _core.CoarsenOptions()


def _given(**options):
    """The options given a value (None keeps the C++ default)."""
    return {k: v for k, v in options.items() if v is not None}


def _mesh(mesh):
    if not isinstance(mesh, _core.SurfaceMesh):
        raise TypeError(f"mesh must be a pygamer.SurfaceMesh, got {type(mesh).__name__}")
    return mesh


def coarsen_dense(mesh, rate=_DENSE.rate, weight=_DENSE.weight, iterations=_DENSE.iterations,
                  smooth_iterations=_DENSE.smooth_iterations, mask=None, progress=None,
                  guard_intersections=_DENSE.guard_intersections, *, sliver_angle=_DENSE.sliver_angle,
                  keep_volume=_DENSE.keep_volume):
    """Remove vertices where (longest incident edge / mean edge length)**weight < rate.

    The defaults are the C++ ones (CoarsenDenseOptions; None also means the default).
    iterations: passes, each re-evaluating the criterion; smooth_iterations: local smoothing steps
    of the holes' rim vertices after each pass (0 = none); guard_intersections: keep a vertex whose
    re-triangulated hole would meet another face (reason would_intersect).
    sliver_angle: degrees in [0, 60); after the criterion, the corners of faces with a smaller
    angle are removed too where that raises the smallest angle of their hole (0 = off).
    keep_volume: give the volume a removal cuts off (a cap where the surface is curved) back by
    moving the hole's rim along its normals (False = GAMer's removal, which shrinks curved parts).
    mask: optional (n_vertices,) bool, True where a vertex may be removed or moved (the Edit-Mode
    selection); False vertices are kept bit for bit. Changes mesh in place and returns a stats dict:
    vertices_before/after, faces_before/after, removed_per_pass (list), sliver_vertices_removed (of
    those, by the sliver rounds), min_angle_before/after_deg, kept (int32 rows of vertices whose
    criterion was met but that were kept), kept_reasons (str array, see KEEP_REASONS),
    kept_reason_codes (int32) and vertex_source (int32, for each vertex row after the call the row
    it had before the call).
    Raises TypeError for a mesh that is not a SurfaceMesh, ValueError for a wrong mask or an invalid
    option value (naming the option and the value: a rate that is not positive, a sliver_angle
    outside [0, 60), a keep_volume that is not True or False, ...).
    progress: optional callable(fraction, message), called before every pass and at the end;
    returning False restores the mesh and raises pygamer.Cancelled.
    """
    _mesh(mesh)
    o = _validate.options(_core.CoarsenDenseOptions,
                          _given(rate=rate, weight=weight, iterations=iterations,
                               smooth_iterations=smooth_iterations, guard_intersections=guard_intersections,
                               sliver_angle=sliver_angle, keep_volume=keep_volume), "coarsen_dense")
    return _core._coarsen_dense(mesh, o, _validate.mask(mask, mesh.n_vertices), _progress(progress))


def coarsen_flat(mesh, rate=_FLAT.rate, weight=_FLAT.weight, rings=_FLAT.rings, iterations=_FLAT.iterations,
                 smooth_iterations=_FLAT.smooth_iterations, mask=None, progress=None,
                 guard_intersections=_FLAT.guard_intersections, *, sliver_angle=_FLAT.sliver_angle,
                 keep_volume=_FLAT.keep_volume):
    """Remove vertices where (lambda2 / lambda1)**weight < rate, from the local structure tensor
    over rings rings (1..5).

    The defaults are the C++ ones (CoarsenFlatOptions; None also means the default). The other
    options, mask, progress, the returned stats and the errors raised as in coarsen_dense.
    """
    _mesh(mesh)
    o = _validate.options(_core.CoarsenFlatOptions,
                          _given(rate=rate, weight=weight, rings=rings, iterations=iterations,
                               smooth_iterations=smooth_iterations, guard_intersections=guard_intersections,
                               sliver_angle=sliver_angle, keep_volume=keep_volume), "coarsen_flat")
    return _core._coarsen_flat(mesh, o, _validate.mask(mask, mesh.n_vertices), _progress(progress))


def coarsen(mesh, rate=_BOTH.rate, dense_weight=_BOTH.dense_weight, flat_weight=_BOTH.flat_weight,
            rings=_BOTH.rings, iterations=_BOTH.iterations, smooth_iterations=_BOTH.smooth_iterations, mask=None,
            progress=None, guard_intersections=_BOTH.guard_intersections, *, sliver_angle=_BOTH.sliver_angle,
            keep_volume=_BOTH.keep_volume):
    """GAMer's combined coarse: remove where density**dense_weight * flatness**flat_weight < rate.

    The defaults are the C++ ones (CoarsenOptions; None also means the default); a weight of 0
    leaves its factor out. The other options, mask, progress, the returned stats and the errors
    raised as in coarsen_dense (a ValueError also when both weights are 0).
    """
    _mesh(mesh)
    o = _validate.options(_core.CoarsenOptions,
                          _given(rate=rate, dense_weight=dense_weight, flat_weight=flat_weight, rings=rings,
                               iterations=iterations, smooth_iterations=smooth_iterations,
                               guard_intersections=guard_intersections, sliver_angle=sliver_angle,
                               keep_volume=keep_volume), "coarsen")
    return _core._coarsen(mesh, o, _validate.mask(mask, mesh.n_vertices), _progress(progress))


def fill_holes(mesh, max_hole_edges=None, marker=None, refine=None, fair=None, density=None, progress=None):
    """Close boundary loops (Liepa 2003: triangulate, refine to the surrounding edge length, fair).

    Defaults (C++): max_hole_edges 1000 (larger loops are left open), marker 0 (new faces are
    unmarked), refine True, fair True, density sqrt(2). Loops through a non-manifold boundary vertex
    are reported and left open. Returns a dict: holes_found, holes_filled, faces_added,
    vertices_added, min_angle_new_deg, holes (list of dicts: status in "filled", "too_large",
    "nonmanifold", "no_valid_triangulation"; loop = int32 vertex rows; faces_added; vertices_added)
    and unfilled_vertices (int32 rows of every loop left open). progress: optional
    callable(fraction, message), called before every hole and at the end; returning False restores
    the mesh and raises pygamer.Cancelled.
    Raises TypeError for a mesh that is not a SurfaceMesh, ValueError for a max_hole_edges that is
    not a non-negative integer or a density that is not positive.
    """
    _mesh(mesh)
    if max_hole_edges is not None and (isinstance(max_hole_edges, bool) or int(max_hole_edges) != max_hole_edges
                                       or max_hole_edges < 0):
        raise ValueError(f"max_hole_edges must be a non-negative integer, got {max_hole_edges!r}")
    o = _validate.options(_core.FillHolesOptions, _given(max_hole_edges=max_hole_edges, marker=marker,
                                                       refine=refine, fair=fair, density=density),
                          "fill_holes")
    return _core._fill_holes(mesh, o, _progress(progress))
