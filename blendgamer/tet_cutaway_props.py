"""Cut-away settings and its legend (Scene.gamer_cutaway), no behaviour.

The cut-away shows the tetrahedra of the last Tetrahedralize run that lie behind a plane (an Empty:
its XY plane cuts, its Z axis points to the side cut away), as a mesh object coloured by min
dihedral angle or by region (tet_cutaway_ops.py, docs/blender-tetrahedralization.md).
"""
import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatVectorProperty,
                       IntProperty, PointerProperty, StringProperty)
from bpy.types import PropertyGroup

from .tet_cutaway_ops import refresh_from_property

_INT_MAX = 2**31 - 1

KEEP_ITEMS = (
    ('CENTROID', "Centroid", "Keep the tetrahedra whose centroid is behind the plane"),
    ('ALL_VERTICES', "Whole Tet", "Keep only the tetrahedra with all four corners behind the plane "
     "(the ones the plane crosses are cut away too)"),
)
COLOR_ITEMS = (
    ('MIN_DIHEDRAL', "Min Dihedral", "Colour each tetrahedron by its smallest dihedral angle "
     "(viridis: dark = small)"),
    ('REGION', "Region", "Colour each tetrahedron by its region marker"),
)


def _is_empty(_self, obj):
    return obj.type == 'EMPTY'


def _is_mesh(_self, obj):
    return obj.type == 'MESH'


class GAMerCutawayLegendRow(PropertyGroup):
    """One colour of the cut-away: what it means and how many tetrahedra of the mesh have it."""
    label: StringProperty(name="Meaning", description="Dihedral range or region", default="")
    color: FloatVectorProperty(name="Colour", description="Colour of these tetrahedra in the "
                               "cut-away", subtype='COLOR', size=4, min=0.0, max=1.0,
                               default=(1.0, 1.0, 1.0, 1.0))
    count: IntProperty(name="Tetrahedra", description="Tetrahedra of the whole mesh in this row",
                       default=0, min=0, max=_INT_MAX)


class GAMerCutawaySettings(PropertyGroup):
    """Scene.gamer_cutaway: the cut plane, how the cut is shown, and its last result."""
    after_run: BoolProperty(
        name="Cut-Away After Run", default=False,
        description="With Load Result, also show the cut-away when Tetrahedralize finishes")
    plane: PointerProperty(
        type=bpy.types.Object, name="Cut Plane", poll=_is_empty,
        description="Empty whose XY plane cuts the mesh; its Z axis points to the side that is "
        "cut away. Show Cut-Away adds one when none is set")
    cut_object: PointerProperty(
        type=bpy.types.Object, name="Cut-Away Object", poll=_is_mesh,
        description="Mesh object showing the tetrahedra behind the plane (made by Show Cut-Away)")
    keep_rule: EnumProperty(name="Keep", description="Which tetrahedra stay", items=KEEP_ITEMS,
                            default='CENTROID', update=refresh_from_property)
    color_by: EnumProperty(name="Colour By", description="What the colours show", items=COLOR_ITEMS,
                           default='MIN_DIHEDRAL', update=refresh_from_property)
    live: BoolProperty(
        name="Follow Plane", default=True,
        description="Update the cut whenever the plane moves or turns in the viewport")
    status: StringProperty(name="Status", default="", description="Result of the last cut")
    status_error: BoolProperty(name="Status Is Error", default=False,
                               description="The last cut failed")
    kept_cells: IntProperty(name="Kept Tetrahedra", default=0, min=0, max=_INT_MAX,
                            description="Tetrahedra behind the plane in the last cut")
    shown_faces: IntProperty(name="Shown Faces", default=0, min=0, max=_INT_MAX,
                             description="Faces of the cut-away object")
    legend: CollectionProperty(type=GAMerCutawayLegendRow, name="Legend",
                               description="Colours of the cut-away and their tetrahedron counts")
    legend_title: StringProperty(name="Legend Title", default="",
                                 description="What the legend rows count")


_classes = (GAMerCutawayLegendRow, GAMerCutawaySettings)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.gamer_cutaway = PointerProperty(type=GAMerCutawaySettings)


def unregister():
    del bpy.types.Scene.gamer_cutaway
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
