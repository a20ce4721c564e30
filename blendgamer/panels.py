"""The GAMer tab of the 3D viewport sidebar: its panels, declared once each (layout only; the
rows of each panel are drawn by its *_panel.py)."""
import bpy
from bpy.types import Panel

from . import boundary_panel, conditioning_panel, info_panel, tet_panel, topology_panel


class GAMerPanelMixin:
    """Shared placement of every GAMer panel: 3D viewport, sidebar (N panel), "GAMer" tab."""
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "GAMer"


def panel(idname, label, rows, order=None, parent=None):
    """The panel class `idname` titled `label` whose rows are drawn by rows(layout, context): a
    top-level panel of the tab at position `order`, or a sub-panel of the panel `parent`."""
    where = {"bl_order": order} if parent is None else {"bl_parent_id": parent}
    return type(idname, (GAMerPanelMixin, Panel), dict(
        where, bl_label=label, bl_idname=idname, draw=lambda self, context: rows(self.layout, context)))


GAMER_PT_surface_conditioning = panel("GAMER_PT_surface_conditioning", "Surface Mesh Conditioning",
                                      conditioning_panel.draw_conditioning, order=0)
GAMER_PT_mesh_quality = panel("GAMER_PT_mesh_quality", "Mesh Quality", topology_panel.draw_mesh_quality, order=1)
GAMER_PT_boundary_marking = panel("GAMER_PT_boundary_marking", "Boundary Marking",
                                  boundary_panel.draw_boundary_marking, order=2)
GAMER_PT_tetrahedralization = panel("GAMER_PT_tetrahedralization", "Tetrahedralization",
                                    tet_panel.draw_tetrahedralization, order=3)
GAMER_PT_info = panel("GAMER_PT_info", "Info", info_panel.draw_info, order=4)

_classes = (GAMER_PT_surface_conditioning, GAMER_PT_mesh_quality, GAMER_PT_boundary_marking,
            GAMER_PT_tetrahedralization, GAMER_PT_info)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
