"""Tetrahedralization settings of an object (Object.gamer.domain), read by tetrahedralization.

A closed surface object takes part in tetrahedralization when `is_domain` is set. A hole (`is_hole`)
is left empty; every other domain is a region whose tetrahedra get `region_marker`, optionally with
a maximum tetrahedron volume (`use_volume_constraint` + `volume_constraint`) and an optional region
point (an Empty whose world location lies inside the region; none = chosen automatically).
The Tetrahedralization panel lists the domains of the scene (objects with is_domain set).
"""
import bpy
from bpy.props import BoolProperty, IntProperty, PointerProperty
from bpy.types import PropertyGroup

from .optional_props import optional_value, positive_value, property_mixin

DEFAULT_VOLUME_CONSTRAINT = 10.0


def _is_empty(self, obj):
    return obj.type == 'EMPTY'


# use_volume_constraint and volume_constraint, a switched value as Tetrahedralize's Max Volume is.
_VolumeConstraint = property_mixin("VolumeConstraint", optional_value(
    "use_volume_constraint", "Constrain Volume", "Limit the volume of the tetrahedra of this region",
    "volume_constraint", positive_value("Max Volume", DEFAULT_VOLUME_CONSTRAINT,
                                        "Largest tetrahedron volume in this region (mesh units cubed)")))


class GAMerDomain(_VolumeConstraint, PropertyGroup):
    """Per-object tetrahedralization settings."""
    is_domain: BoolProperty(
        name="Domain", description="Tetrahedralize the inside of this closed surface",
        default=False)
    is_hole: BoolProperty(
        name="Hole", description="Leave the inside of this surface empty (no tetrahedra)",
        default=False)
    region_marker: IntProperty(
        name="Region Marker", description="Marker given to the tetrahedra of this region",
        default=1, min=-(2**31 - 1), max=2**31 - 1)
    region_point: PointerProperty(
        type=bpy.types.Object, name="Region Point", poll=_is_empty,
        description="Optional Empty whose location is inside this region "
        "(none: chosen automatically)")


def domain_settings(obj):
    """What tetrahedralization reads for one domain object (pygamer.SurfaceMesh's domain fields):
    {"is_hole": bool, "marker": int, "max_volume": float or None (no constraint),
     "region_point": (x, y, z) world location of the region-point Empty, or None}.
    A region point that is not an Empty (possible from Python; the panel offers Empties only)
    is ignored."""
    d = obj.gamer.domain
    point = d.region_point
    return {
        "is_hole": bool(d.is_hole),
        "marker": int(d.region_marker),
        "max_volume": float(d.volume_constraint) if d.use_volume_constraint else None,
        "region_point": tuple(point.matrix_world.translation)
        if point is not None and point.type == 'EMPTY' else None,
    }


def scene_domains(scene):
    """Mesh objects of the scene marked as domains, in name order."""
    return sorted((o for o in scene.objects if o.type == 'MESH' and o.gamer.domain.is_domain),
                  key=lambda o: o.name)


_classes = (GAMerDomain,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
