"""Add-on data (no behaviour): settings on the scene, results stored on each object.

Scene.gamer  -> GAMerSceneSettings   options shared by the operators
Object.gamer -> GAMerObjectProperties per-object results (the last topology report), boundaries,
                domain settings
Layout, schema versions and the names reserved by BlendGAMer 2: docs/metadata.md.
"""
import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, IntProperty,
                       PointerProperty, StringProperty)
from bpy.types import PropertyGroup

from .boundary_props import GAMerBoundary
from .domain_props import GAMerDomain
from .migrate_blendgamer2 import GAMerBlendGAMer2Settings
from .tet_props import GAMerTetSettings

# Counts are stored in 32-bit ints (Blender IntProperty).
_INT_MAX = 2**31 - 1

NGON_ITEMS = (
    ('TRIANGULATE', "Triangulate",
     "Split polygons with more than 3 corners into triangles when the mesh is read "
     "(the mesh itself is not changed)"),
    ('REJECT', "Reject", "Refuse meshes that contain polygons with more than 3 corners"),
)


def ngon_property():
    """The N-gons setting, of the scene and of Check Topology (which the panel passes it to)."""
    return EnumProperty(name="N-gons", description="What to do with polygons that have more than 3 "
                        "corners", items=NGON_ITEMS, default='TRIANGULATE')


def _count(name, description):
    return IntProperty(name=name, description=description, default=0, min=0, max=_INT_MAX)


class GAMerTopologyReport(PropertyGroup):
    """The result of the last Check Topology run on an object."""
    checked: BoolProperty(
        name="Checked", description="Check Topology has run on this object", default=False)
    error: StringProperty(
        name="Error", description="Why the last Check Topology failed (empty when it succeeded)",
        default="")
    mesh_name: StringProperty(
        name="Mesh", description="Name of the mesh datablock that was checked", default="")
    n_vertices: _count("Vertices", "Number of vertices of the checked mesh")
    n_edges: _count("Edges", "Number of edges of the checked triangle mesh")
    n_faces: _count("Faces", "Number of triangles of the checked mesh")
    n_triangulated: _count(
        "Triangulated Polygons", "Polygons with more than 3 corners split into triangles for the check")
    duplicate_faces: _count(
        "Duplicate Faces", "Triangles with the same three vertices as an earlier one; ignored")
    components: _count("Components", "Number of connected pieces (pieces touching at a single vertex count as one)")
    boundary_edges: _count("Boundary Edges", "Edges with exactly one face (holes, open borders)")
    nonmanifold_edges: _count("Non-manifold Edges", "Edges shared by three or more faces")
    nonmanifold_vertices: _count(
        "Non-manifold Vertices", "Vertices whose faces form more than one fan (bow-ties)")
    isolated_vertices: _count("Isolated Vertices", "Vertices used by no face")
    inconsistent_edges: _count(
        "Inconsistent Edges", "Edges whose two faces wind in opposite directions (flipped faces)")
    euler_characteristic: IntProperty(
        name="Euler Characteristic", description="V - E + F of the triangle mesh (2 for a sphere)",
        default=0, min=-_INT_MAX, max=_INT_MAX)
    orientable: BoolProperty(
        name="Orientable", description="Every component can be wound consistently", default=False)
    consistently_oriented: BoolProperty(
        name="Consistently Oriented", description="Every edge's two faces wind the same way",
        default=False)
    closed: BoolProperty(name="Closed", description="The mesh has no boundary edges", default=False)
    manifold: BoolProperty(
        name="Manifold", description="No non-manifold edges or vertices", default=False)


class GAMerObjectProperties(PropertyGroup):
    """Per-object GAMer data (Object.gamer)."""
    topology: PointerProperty(type=GAMerTopologyReport, name="Topology Report",
                              description="Result of the last Check Topology")
    # Boundary marking, domains, schema (boundary_props.py, domain_props.py, metadata.py)
    schema_version: IntProperty(
        name="Schema Version", description="Layout version of this object's GAMer data "
        "(0 = not stamped yet)", default=0, min=0, max=_INT_MAX)
    boundaries: CollectionProperty(
        type=GAMerBoundary, name="Boundaries",
        description="Named boundaries; their faces carry the marker in gamer_marker")
    active_boundary_index: IntProperty(
        name="Active Boundary", description="Index of the highlighted boundary in the list",
        default=0, min=0, max=_INT_MAX)
    boundary_message: StringProperty(
        name="Boundary Message", description="Why the last marker value edit was refused "
        "(empty after an accepted edit)", default="")
    domain: PointerProperty(type=GAMerDomain, name="Domain",
                            description="Tetrahedralization settings of this object")


class GAMerSceneSettings(PropertyGroup):
    """Options shared by the GAMer operators (Scene.gamer)."""
    ngon_handling: ngon_property()
    select_offenders: BoolProperty(
        name="Select Problems",
        description="In Edit Mode, Check Topology selects the vertices and edges it reports "
                    "(boundary, non-manifold, isolated and inconsistently wound)",
        default=True)
    # Metadata and the domain list (metadata.py, domain_ops.py)
    schema_version: IntProperty(
        name="Schema Version", description="Layout version of this scene's GAMer data "
        "(0 = not stamped yet)", default=0, min=0, max=_INT_MAX)
    migration_log: StringProperty(
        name="Migration Log", description="What the last metadata migration changed", default="")
    active_domain_index: IntProperty(
        name="Active Domain", description="Highlighted row of the domain list (an index into "
        "bpy.data.objects)", default=0, min=0, max=_INT_MAX)
    tet: PointerProperty(type=GAMerTetSettings, name="Tetrahedralization",
                         description="Tetrahedralization settings and the last result")
    blendgamer2: PointerProperty(type=GAMerBlendGAMer2Settings, name="BlendGAMer 2 Settings",
                                 description="Settings migrated from a BlendGAMer 2 file")


_classes = (GAMerTopologyReport, GAMerObjectProperties, GAMerSceneSettings)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Object.gamer = PointerProperty(type=GAMerObjectProperties, name="GAMer",
                                             description="GAMer data of this object")
    bpy.types.Scene.gamer = PointerProperty(type=GAMerSceneSettings, name="GAMer",
                                            description="GAMer settings of this scene")


def unregister():
    del bpy.types.Scene.gamer
    del bpy.types.Object.gamer
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
