"""BlendGAMer: GAMer's mesh conditioning, analysis and tetrahedralization in Blender.

This file holds the add-on metadata and registration only. The layers (DESIGN.md section 2):
*_props.py and properties.py (data), *_ops.py (operators: read arrays, call pygamer, write back,
report), panels.py and *_panel.py (layout), mesh_io.py (Blender mesh <-> numpy arrays), markers.py
(face markers and boundary colours), _pygamer.py (finds the module). Imports go one way, at the top
of each module (tests/python/test_addon_layering.py).
"""

bl_info = {
    "name": "GAMer: Geometry-preserving Adaptive MeshER",
    "author": "GAMer developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport > Sidebar > GAMer",
    "description": "Surface mesh conditioning, topology and quality checks, boundary marking "
                   "and tetrahedralization for biophysical models",
    "doc_url": "https://gamer.readthedocs.io",
    "category": "Mesh",
    "support": "COMMUNITY",
}

from . import (batch_import_ops, boundary_ops, boundary_panel, boundary_props, coarsen_ops,  # noqa: E402
               domain_ops, domain_panel, domain_props, domain_tools_ops, import_ops, metadata,
               migrate_blendgamer2, panels, properties, quality_ops, quality_panels, quality_props,
               repair_ops, smooth_ops, tet_cutaway_live, tet_cutaway_ops, tet_cutaway_panel,
               tet_cutaway_props, tet_ops, tet_props, topology_ops)

# Registration order: data first (operators and panels refer to it), layout last; the Mesh
# Quality and Cut-Away sub-panels after panels (their parents).
_modules = (boundary_props, domain_props, tet_props, migrate_blendgamer2, properties, quality_props,
            tet_cutaway_props, topology_ops, boundary_ops, domain_ops, coarsen_ops, repair_ops, smooth_ops,
            domain_tools_ops, import_ops, batch_import_ops, quality_ops, tet_ops, tet_cutaway_ops,
            tet_cutaway_live, metadata, boundary_panel, domain_panel, panels, quality_panels,
            tet_cutaway_panel)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
