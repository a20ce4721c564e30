"""Repair of self-intersecting surfaces: cut out the tangled faces (and pleats), re-fill the holes.
Defaults live in C++ (pygamer.RepairIntersectionsOptions)."""
from . import _core, _validate
from ._core import RepairIntersectionsOptions
from .smoothing import _defaults, _mesh, _progress


def repair_self_intersections(mesh, progress=None, **options):
    mesh = _mesh(mesh, "repair_self_intersections")
    o = _validate.options(RepairIntersectionsOptions, options, "repair_self_intersections")
    return _core._repair_self_intersections(mesh, o, _progress(progress))


repair_self_intersections.__doc__ = f"""Remove the self-intersections of a closed surface by cutting out the
intersecting faces with a small neighbourhood and re-filling the holes (fill_holes: refined to the
surrounding edge length, faired), repeated until none is left or max_iterations is reached. With
pleat_angle > 0 the faces of pleats (edges whose two face normals differ by more than pleat_angle
degrees, where the surface folds back on itself) are cut too, unless cutting them would separate
the surface.

Options (C++ defaults): {_defaults(RepairIntersectionsOptions)}.

The mesh is changed in place only on success; a surface without intersections and pleats is left
exactly as it was, otherwise the vertices and faces are renumbered. New faces take the marker of
the region they replace when all of its faces had one marker, otherwise 0. Returns a dict:
pairs_before/after (intersecting face pairs), pleat_faces_before/after, faces_before/after,
faces_removed/added and vertices_removed/added (summed over the iterations), holes_filled,
specks_dropped (cut-off pieces removed), pleat_regions_kept (left because they separate the
surface), iterations, volume_before/after, euler_before/after (a cut region that held a handle
lowers the genus) and faces_left (int32 rows of the faces still intersecting).
progress: optional callable(fraction, message), called before every iteration and at the end;
returning False raises pygamer.Cancelled with the mesh unchanged.
Raises TypeError for a mesh that is not a SurfaceMesh, ValueError for an unknown or invalid option
(naming it and the value), MeshError (mesh unchanged) for an input with intersections that is not closed, manifold
and consistently oriented, a hole that cannot be filled, a component larger than max_speck_faces
that would be cut away whole, or no face left.
"""
