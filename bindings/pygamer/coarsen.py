"""Coarsening (vertex removal) and hole filling. Defaults live in C++ (pygamer._core.*Options)."""
import numpy as np

from . import _core
from .smoothing import _progress  # the progress check every conditioning call shares

#: Why a vertex whose criterion was met was kept (the strings of stats["kept_reasons"]).
KEEP_REASONS = ("boundary", "nonmanifold", "marker_interface", "masked", "no_valid_triangulation",
                "inconsistent_orientation", "would_lower_min_angle")


def _mesh(mesh):
    if not isinstance(mesh, _core.SurfaceMesh):
        raise TypeError(f"mesh must be a pygamer.SurfaceMesh, got {type(mesh).__name__}")
    return mesh


def _mask(mesh, mask):
    """None, or (n_vertices,) bool: True where the operation may change the vertex."""
    if mask is None:
        return None
    a = np.asarray(mask)
    if a.dtype != bool:
        raise ValueError(f"mask must be a boolean array (True = may change), got dtype {a.dtype}")
    if a.ndim != 1 or a.shape[0] != mesh.n_vertices:
        raise ValueError(f"mask must have shape ({mesh.n_vertices},) (one entry per vertex), got shape {a.shape}")
    return np.ascontiguousarray(a)


def _options(cls, given):
    o = cls()
    for name, value in given.items():
        if value is None:
            continue
        if not hasattr(o, name):
            raise TypeError(f"unknown option {name!r}")
        setattr(o, name, value)
    return o


def coarsen_dense(mesh, rate=None, weight=None, iterations=None, smooth_iterations=None, mask=None, progress=None,
                  guard_intersections=None):
    """Remove vertices where (longest incident edge / mean edge length)**weight < rate.

    Defaults (C++): rate 1.6, weight 10, iterations 1, smooth_iterations 1, guard_intersections True
    (keep a vertex whose re-triangulated hole would meet another face). mask: optional
    (n_vertices,) bool, True where a vertex may be removed or moved (the Edit-Mode selection);
    False vertices are kept bit for bit. Changes mesh in place and returns a stats dict:
    vertices_before/after, faces_before/after, removed_per_pass (list), min_angle_before/after_deg,
    kept (int32 rows of vertices whose criterion was met but that were kept), kept_reasons (str
    array, see KEEP_REASONS), kept_reason_codes (int32) and vertex_source (int32, for each vertex
    row after the call the row it had before, when the mesh was built from arrays).
    Raises TypeError for a mesh that is not a SurfaceMesh or an unknown option, ValueError for a
    wrong mask, MeshError for invalid option values (e.g. a rate that is not positive).
    progress: optional callable(fraction, message), called before every pass and at the end;
    returning False restores the mesh and raises pygamer.Cancelled.
    """
    _mesh(mesh)
    o = _options(_core.CoarsenDenseOptions, dict(rate=rate, weight=weight, iterations=iterations,
                                                 smooth_iterations=smooth_iterations,
                                                 guard_intersections=guard_intersections))
    return _core._coarsen_dense(mesh, o, _mask(mesh, mask), _progress(progress))


def coarsen_flat(mesh, rate=None, weight=None, rings=None, iterations=None, smooth_iterations=None, mask=None,
                 progress=None, guard_intersections=None):
    """Remove vertices where (lambda2 / lambda1)**weight < rate, from the local structure tensor.

    Defaults (C++): rate 0.016, weight 0.5, rings 2, iterations 1, smooth_iterations 1,
    guard_intersections True. mask,
    progress, the returned stats and the errors raised as in coarsen_dense.
    """
    _mesh(mesh)
    o = _options(_core.CoarsenFlatOptions, dict(rate=rate, weight=weight, rings=rings, iterations=iterations,
                                                smooth_iterations=smooth_iterations,
                                                 guard_intersections=guard_intersections))
    return _core._coarsen_flat(mesh, o, _mask(mesh, mask), _progress(progress))


def coarsen(mesh, rate=None, dense_weight=None, flat_weight=None, rings=None, iterations=None,
            smooth_iterations=None, mask=None, progress=None, guard_intersections=None):
    """GAMer's combined coarse: remove where density**dense_weight * flatness**flat_weight < rate.

    Defaults (C++): rate 1.6, dense_weight 10, flat_weight 0.5, rings 2, iterations 1,
    smooth_iterations 1, guard_intersections True; a weight of
    0 leaves its factor out. mask, progress, the returned stats and the errors raised as in coarsen_dense
    (MeshError also when both weights are 0).
    """
    _mesh(mesh)
    o = _options(_core.CoarsenOptions, dict(rate=rate, dense_weight=dense_weight, flat_weight=flat_weight,
                                            rings=rings, iterations=iterations, smooth_iterations=smooth_iterations,
                                                 guard_intersections=guard_intersections))
    return _core._coarsen(mesh, o, _mask(mesh, mask), _progress(progress))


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
    Raises TypeError for a mesh that is not a SurfaceMesh or an unknown option, ValueError for a
    max_hole_edges that is not a non-negative integer, MeshError for a density that is not positive.
    """
    _mesh(mesh)
    if max_hole_edges is not None and (isinstance(max_hole_edges, bool) or int(max_hole_edges) != max_hole_edges
                                       or max_hole_edges < 0):
        raise ValueError(f"max_hole_edges must be a non-negative integer, got {max_hole_edges!r}")
    o = _options(_core.FillHolesOptions, dict(max_hole_edges=max_hole_edges, marker=marker, refine=refine,
                                              fair=fair, density=density))
    return _core._fill_holes(mesh, o, _progress(progress))
