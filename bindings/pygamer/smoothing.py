"""Surface conditioning: smoothing, edge flips, normal smoothing, refinement, transforms,
orientation and components.

Options are keyword arguments named like the fields of the C++ options structs
(pygamer.SmoothOptions, EdgeFlipOptions, NormalSmoothOptions); their defaults live in C++ and are
listed in each docstring. A mask is a (n_vertices,) bool array over the rows of mesh.vertices:
True = selected (may change). A progress callback is called as progress(fraction, message);
returning False cancels: the mesh is restored and pygamer.Cancelled is raised.
Every function changes the mesh in place and returns a dict of what it did.
"""
import numpy as np

from . import _core, _validate
from ._core import EdgeFlipOptions, MeshError, NormalSmoothOptions, SmoothOptions, center_radius, centre  # noqa: F401
from ._core import orient_outward, split_components  # noqa: F401


def _progress(progress):
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be callable(fraction, message) or None, got {type(progress).__name__}")
    return progress


def _mesh(mesh, where):
    if not isinstance(mesh, _core.SurfaceMesh):
        raise TypeError(f"{where}() needs a pygamer.SurfaceMesh, got {type(mesh).__name__}")
    return mesh


def _defaults(cls):
    o = cls()
    return ", ".join(f"{k}={getattr(o, k)!r}" for k in _validate.fields(o) if k != "flip")


def smooth_surface(mesh, mask=None, progress=None, **options):
    _refuse_ridge_fields_in_flip(options.get("flip"))
    o = _validate.options(SmoothOptions, options, "smooth_surface", nested={"flip": EdgeFlipOptions})
    return _core._smooth_surface(_mesh(mesh, "smooth_surface"), o, _validate.mask(mask, mesh.n_vertices),
                                 _progress(progress))


def _refuse_ridge_fields_in_flip(flip):
    """The flips of smooth_surface take preserve_ridges and ridge_angle from smooth_surface's own
    options (a ridge kept still must not be flipped away); set inside flip they would be ignored."""
    if isinstance(flip, dict):
        given = sorted({"preserve_ridges", "ridge_angle"} & set(flip))
        if given:
            raise ValueError(f"smooth_surface: set {' and '.join(given)} on smooth_surface itself, not "
                             "inside flip: its flips take them from there")


smooth_surface.__doc__ = f"""Angle-weighted vertex smoothing damped by the local structure tensor, with
quality edge flips in every iteration (GAMer's smooth; Yu et al. 2008).

Options (C++ defaults): {_defaults(SmoothOptions)}; flip: dict or EdgeFlipOptions with
{_defaults(EdgeFlipOptions)}; its preserve_ridges and ridge_angle are smooth_surface's own (setting
them inside flip is a ValueError).
ridge_angle is in degrees. keep_volume takes the volume-changing part out of the angle move (False
gives GAMer's move, which shrinks curved parts); noise_weight weighs the normal-noise term (0 gives
GAMer's target). Boundary, non-manifold and unselected vertices do not move; with
preserve_ridges edges sharper than ridge_angle are never flipped, a vertex on two of them (a ridge
line) moves only along them, and one on one or on three or more (a ridge's end, a corner) stays. cap_flips removes caps at creases (a face with an angle above 120 degrees whose long edge
cannot be flipped without changing the shape): the edge is flipped and the cap's apex moves onto
it (not with preserve_ridges). Returns a dict: iterations, free_vertices, fixed_vertices,
ridge_vertices (fixed ridge ends and corners), ridge_sliding, vertices_moved, flips, flips_per_iteration, cap_flips (of the flips), moves_put_back
and flips_refused (by the intersection guard), max_displacement, min/max_angle_before/after
(degrees).
Raises ValueError for an unknown or invalid option (naming the option and the value, e.g. a
keep_volume that is not True or False) or mask, TypeError for a mesh that is not a SurfaceMesh."""


def flip_edges(mesh, mask=None, **options):
    o = _validate.options(EdgeFlipOptions, options, "flip_edges")
    return _core._flip_edges(_mesh(mesh, "flip_edges"), o, _validate.mask(mask, mesh.n_vertices))


flip_edges.__doc__ = f"""One pass of independent quality edge flips (the flip step of smooth_surface).

Options (C++ defaults): {_defaults(EdgeFlipOptions)}. A flip needs all four vertices of its quad
selected by the mask. Returns a dict: edges_considered, candidates, flipped, rejected_ridge,
rejected_intersection (always 0 here: only smooth_surface guards its flips).
Raises ValueError for an unknown or invalid option or mask, TypeError for a mesh that is not a
SurfaceMesh."""


def normal_smooth(mesh, mask=None, progress=None, **options):
    o = _validate.options(NormalSmoothOptions, options, "normal_smooth")
    return _core._normal_smooth(_mesh(mesh, "normal_smooth"), o, _validate.mask(mask, mesh.n_vertices),
                                _progress(progress))


normal_smooth.__doc__ = f"""Anisotropic normal smoothing (GAMer's normalSmooth): face normals averaged with
weights exp(k n_i . n_j), vertices rotated towards them, area-weighted.

Options (C++ defaults): {_defaults(NormalSmoothOptions)}. Boundary, non-manifold and unselected
vertices do not move; guard_intersections shortens or puts back moves that would make two faces
intersect (as smooth_surface does). Returns a dict: iterations, free_vertices, vertices_moved,
moves_put_back (by the intersection guard), max_displacement, min/max_angle_before/after (degrees). progress(fraction, message) returning False cancels: the mesh
is restored and pygamer.Cancelled is raised. Raises ValueError for an unknown or invalid option or
mask, TypeError for a mesh that is not a SurfaceMesh."""


def refine(mesh, mask=None):
    """1 -> 4 midpoint subdivision; every child keeps its parent's marker. With a mask only faces whose
    three vertices are selected are split 1 -> 4, their neighbours just enough to stay conforming.
    Returns a dict: vertices_before/after, faces_before/after, faces_split, faces_closed.
    Raises ValueError for a wrong mask, TypeError for a mesh that is not a SurfaceMesh."""
    return _core._refine(_mesh(mesh, "refine"), _validate.mask(mask, mesh.n_vertices))


def _vector3(value, name):
    a = np.asarray(value, dtype=float)
    if a.shape != (3,):
        raise ValueError(f"{name} must have 3 components, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} must be finite, got {a.tolist()}")
    return a.tolist()


def translate(mesh, offset):
    """Moves every vertex by offset (3 floats). Raises ValueError for an offset that is not 3 finite
    numbers."""
    _core._translate(_mesh(mesh, "translate"), _vector3(offset, "offset"))


def scale(mesh, factor, center=(0.0, 0.0, 0.0)):
    """Scales about center by a factor (a number, or 3 per-axis factors, none zero). A mirroring scale
    flips every face so the winding stays outward. Raises ValueError for a factor or center that is
    not 1 or 3 finite numbers, or a factor of 0."""
    f = np.asarray(factor, dtype=float)
    if f.ndim == 0:
        f = np.full(3, float(f))
    f = _vector3(f, "factor")
    if 0.0 in f:
        raise ValueError(f"factor must not be 0, got {f}")
    _core._scale(_mesh(mesh, "scale"), f, _vector3(center, "center"))


def transform(mesh, matrix):
    """Applies a 4x4 matrix to column vectors [x, y, z, 1] (divided by w when the last row is
    projective). A matrix with negative determinant flips every face so the winding stays outward.
    Raises ValueError for a wrong shape or non-finite entries, MeshError for a singular matrix or a
    vertex that maps to w <= 0."""
    a = np.asarray(matrix, dtype=float)
    if a.shape != (4, 4):
        raise ValueError(f"matrix must have shape (4, 4), got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError("matrix must be finite")
    _core._transform(_mesh(mesh, "transform"), np.ascontiguousarray(a))
