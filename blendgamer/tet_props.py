"""Tetrahedralization settings and the last result (Scene.gamer.tet), no behaviour.

The per-domain settings (hole, marker, volume constraint, region point) live on each object
(domain_props.GAMerDomain); this group holds what applies to the whole run: TetGen quality bounds
and switches, the files to write and the status line of the last run. Defaults are the core's
(gamer/tetrahedralization/tetrahedralize.h, docs/tetrahedralization.md). See docs/blender-tetrahedralization.md.
"""
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty
from bpy.types import PropertyGroup

from .compat import blend_relative_path_options
from .optional_props import optional_value, positive_value, property_mixin

# (property name, file format label, description); the order of the checkboxes in the panel.
FORMATS = (
    ("write_dolfin", "DOLFIN XML",
     "Legacy FEniCS/DOLFIN XML (<name>.xml) with cell and facet markers"),
    ("write_xdmf", "XDMF + HDF5",
     "XDMF + HDF5 (<name>.xdmf, <name>.h5) with cell_tags and facet_tags as dolfinx reads them"),
    ("write_vtu", "VTU",
     "VTK XML unstructured grid (<name>.vtu) with cell markers, plus the marked "
     "boundary faces (<name>_faces.vtu)"),
    ("write_gmsh", "Gmsh MSH", "Gmsh MSH 4.1 (<name>.msh) with physical groups from the markers"),
    ("write_tetgen", "TetGen", "TetGen .node/.ele/.face files"),
    ("write_comsol", "COMSOL mphtxt", "COMSOL text mesh (<name>.mphtxt)"),
    ("write_mcell", "MCell MDL", "MCell MDL geometry of each domain surface (<name>_<object>.mdl) "
     "with surface regions from the face markers"),
)
# Property name -> format key of pygamer.write_tet (MCell is written by the operator from the
# surfaces, not from the tet mesh).
FORMAT_KEYS = {"write_dolfin": "dolfin_xml", "write_xdmf": "xdmf", "write_vtu": "vtu",
               "write_gmsh": "gmsh", "write_tetgen": "tetgen", "write_comsol": "comsol"}

# Export Curvature item -> pygamer.curvature method ("none": no curvature written); the batch jobs'
# --export-curvature takes the methods' names.
CURVATURE_ITEMS = {'NONE': "none", 'MDSB': "mdsb", 'JET': "jet"}
CURVATURE_ITEM_OF = {method: item for item, method in CURVATURE_ITEMS.items()}

_INT_MAX = 2**31 - 1


def _fmt(name, label, description, default=False):
    return BoolProperty(name=label, description=description, default=default)


# The core's bounds of the TetGen options (check_tet_options in gamer/tetrahedralize.h), the one table
# both property sets below take them from; tests/blender/test_tetrahedralize.py compares it with
# pygamer.TET_OPTION_BOUNDS, so the add-on cannot drift from the core. (The add-on reads it without
# pygamer, which loads lazily.) None = no bound.
BOUNDS = {
    "max_radius_edge_ratio": (0.0, None),
    "min_dihedral_angle": (0.0, 70.5),
    "optimization_level": (0, 10),
    "optimization_max_dihedral": (90.0, 180.0),
    "time_limit": (0.0, None),
    "gradation": (1.0, None),
}


def _bounded(prop, option, **kw):
    """A property of the option with its bounds from BOUNDS."""
    lo, hi = BOUNDS[option]
    if hi is not None:
        kw["max"] = hi
    return prop(min=lo, **kw)


# The positive values Tetrahedralize applies only when their checkbox "use_<key>" is on:
# key -> (checkbox label, checkbox description, value label, default, value description).
SWITCHED = {
    "max_volume": ("Global Max Volume", "Limit the volume of every tetrahedron (TetGen a<volume>); the "
                   "per-domain constraints apply as well", "Max Volume", 1.0,
                   "Largest tetrahedron volume anywhere (mesh units cubed; must be > 0)"),
    "surface_size": ("Fixed Surface Size", "Use one edge length at the marked faces; off: each vertex's "
                     "own boundary edge lengths", "Surface Size", 1.0,
                     "Tetrahedron edge length at the marked faces (mesh units; must be > 0)"),
    "max_size": ("Max Size", "Cap the edge length the size field grows to", "Max Size", 10.0,
                 "Largest tetrahedron edge length of the size field (mesh units; must be > 0)"),
}


def _switched(key, options):
    """The checkbox use_<key> and the value <key> of SWITCHED[key], with the given property options."""
    switch_name, switch_description, name, default, description = SWITCHED[key]
    return optional_value(f"use_{key}", switch_name, switch_description, key,
                          positive_value(name, default, description, options), options)


def _option_properties(options):
    """The option properties, each with the given Blender property options."""
    return {
        "quality": BoolProperty(
            name="Quality Refinement", default=True, options=options,
            description="Refine the mesh until the radius-edge ratio and minimum dihedral angle "
            "bounds hold (TetGen q); off: constrained Delaunay tetrahedralization only"),
        "max_radius_edge_ratio": _bounded(
            FloatProperty, "max_radius_edge_ratio", name="Max Radius-Edge Ratio", default=1.3, soft_min=1.0,
            soft_max=3.0, precision=3, options=options,
            description="Bound on circumradius / shortest edge of every tetrahedron (TetGen q<ratio>)"),
        "min_dihedral_angle": _bounded(
            FloatProperty, "min_dihedral_angle", name="Min Dihedral Angle", default=10.0, precision=1,
            options=options,
            description="Smallest dihedral angle TetGen aims for, in degrees (TetGen q<ratio>/<angle>)"),
        "optimization_level": _bounded(
            IntProperty, "optimization_level", name="Optimization Level", default=2, options=options,
            description="Mesh optimisation level after refinement, 0 = none (TetGen O<level>)"),
        "optimization_max_dihedral": _bounded(
            FloatProperty, "optimization_max_dihedral", name="Optimize Above", default=165.0, precision=1,
            options=options,
            description="TetGen's optimisation works on tetrahedra whose largest dihedral angle exceeds "
            "this, in degrees (TetGen o/<angle>, default 165 as TetGen's own); 150 removes most "
            "slivers, but its smoothing may then break the radius-edge and volume bounds"),
        "keep_input_surface": BoolProperty(
            name="Keep Input Surface", default=True, options=options,
            description="Add no points on the input surfaces, so the marked faces come back unchanged "
            "(TetGen Y)"),
        **_switched("max_volume", options),
        "second_order": BoolProperty(
            name="Second Order", default=False, options=options,
            description="10-node tetrahedra (TetGen o2); the mid-edge nodes are added to the mesh"),
        "time_limit": _bounded(
            FloatProperty, "time_limit", name="Time Limit", default=0.0, soft_max=3600.0,
            unit='TIME_ABSOLUTE', options=options,
            description="Stop TetGen after this many seconds (0 = no limit)"),
        "use_size_field": BoolProperty(
            name="Size Field", default=False, options=options,
            description="Let tetrahedra grow with the distance from the marked faces (TetGen m), from "
            "the surface size at the faces by the gradation, up to the max size"),
        **_switched("surface_size", options),
        "gradation": _bounded(
            FloatProperty, "gradation", name="Gradation", default=1.3, soft_max=2.0, precision=2,
            options=options,
            description="Size ratio of neighbouring tetrahedra: the edge length grows by (gradation - 1) "
            "times the distance from the marked faces; 1 = the surface size everywhere"),
        **_switched("max_size", options),
    }


def options_mixin(options):
    """A class whose annotations are the options of Tetrahedralize. Scene.gamer.tet holds them for the
    panel (options {'ANIMATABLE'}, Blender's default); the operator has them as its properties
    (bpy.ops.gamer.tetrahedralize(min_dihedral_angle=15)) with {'SKIP_SAVE'}, so one a script does not
    give comes from the panel, never from the previous run."""
    return property_mixin("TetOptionProperties", _option_properties(options))


#: The names of the option properties, in panel order.
OPTION_NAMES = tuple(_option_properties(set()))


class GAMerTetSettings(options_mixin({'ANIMATABLE'}), PropertyGroup):
    """Scene.gamer.tet: options of gamer.tetrahedralize and its last result."""
    load_result: BoolProperty(
        name="Load Result", default=True,
        description="Add the marked boundary faces of the result as an object (with gamer_marker "
            "set) in the collection 'GAMer tetrahedralization', for inspection")

    write_dolfin: _fmt(*FORMATS[0], default=True)
    write_xdmf: _fmt(*FORMATS[1])
    write_vtu: _fmt(*FORMATS[2])
    write_gmsh: _fmt(*FORMATS[3])
    write_tetgen: _fmt(*FORMATS[4])
    write_comsol: _fmt(*FORMATS[5])
    write_mcell: _fmt(*FORMATS[6])
    export_curvature: EnumProperty(
        name="Export Curvature", default='NONE',
        description="Mean curvature of the domain surfaces on the boundary vertices of the mesh (0 inside), "
        "written next to it in the chosen formats that carry per-vertex values: <name>_curvature.xml "
        "(DOLFIN vertex function, as SMART reads it), <name>_curvature.xdmf and point data in the VTU "
        "files. Needs Keep Input Surface",
        items=(('NONE', "None", "Write no curvature"),
               ('MDSB', "MDSB", "Curvature by the Meyer-Desbrun-Schroeder-Barr discrete operators"),
               ('JET', "Jets", "Curvature from jets (quadrics) fitted over two rings of neighbours")))
    output_dir: StringProperty(
        name="Output Folder", subtype='DIR_PATH', default="//",
        options=blend_relative_path_options(),
        description="Folder the mesh files are written to (// = the folder of the .blend file)")
    file_name: StringProperty(
        name="File Name", default="gamer_tetmesh",
        description="Base name of the files written (extensions are added per format)")

    # Result of the last run (shown by the panel)
    status: StringProperty(
        name="Status", default="", description="Summary of the last Tetrahedralize run")
    status_error: BoolProperty(
        name="Status Is Error", default=False, description="The last Tetrahedralize run failed")
    show_full_status: BoolProperty(
        name="Show Full Status", default=False,
        description="Show the whole status of the last run in the panel, not only its first lines")
    result_files: StringProperty(
        name="Files", default="", description="Files written by the last Tetrahedralize run")
    result_vertices: IntProperty(name="Vertices", default=0, min=0, max=_INT_MAX,
                                 description="Vertices of the last tetrahedral mesh")
    result_cells: IntProperty(name="Tetrahedra", default=0, min=0, max=_INT_MAX,
                              description="Tetrahedra of the last tetrahedral mesh")
    result_min_dihedral: FloatProperty(
        name="Min Dihedral", default=0.0, description="Smallest dihedral angle of the last mesh "
            "(degrees)")
    result_max_dihedral: FloatProperty(
        name="Max Dihedral", default=0.0, description="Largest dihedral angle of the last mesh "
            "(degrees)")
    result_slivers: IntProperty(name="Slivers", default=0, min=0, max=_INT_MAX,
                                description="Slivers in the last mesh (see the quality report)")


_classes = (GAMerTetSettings,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
