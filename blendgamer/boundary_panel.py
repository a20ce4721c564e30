"""Layout of the Boundary Marking panel (the panel class is in panels.py)."""
import bpy
from bpy.types import UIList

from .markers import active_boundary
from .panel_text import read_only_box, wrapped_labels


class GAMER_UL_boundaries(UIList):
    """Boundaries of the active object: colour, name, marker value."""

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        sub = row.row()
        sub.ui_units_x = 1.2
        sub.prop(item, "color", text="")
        row.prop(item, "name", text="", emboss=False)
        sub = row.row()
        sub.ui_units_x = 2.6
        sub.prop(item, "marker", text="")


def draw_boundary_marking(layout, context):
    editable = read_only_box(layout)
    obj = context.active_object
    if obj is None or obj.type != 'MESH':
        layout.label(text="Select a mesh object", icon='INFO')
        return
    g = obj.gamer
    row = layout.row()
    row.enabled = editable
    row.template_list("GAMER_UL_boundaries", "", g, "boundaries", g, "active_boundary_index",
                      rows=4)
    col = row.column(align=True)
    col.operator("gamer.boundary_add", icon='ADD', text="")
    col.operator("gamer.boundary_remove", icon='REMOVE', text="")
    col.separator()
    col.operator("gamer.boundary_remove_all", icon='X', text="")
    if g.boundary_message:
        wrapped_labels(layout, context, g.boundary_message, 'ERROR')

    b = active_boundary(obj)
    if obj.mode == 'EDIT':
        box = layout.box()
        box.label(text=f"Faces of '{b.name}'" if b else "Faces", icon='FACESEL')
        row = box.row(align=True)
        row.operator("gamer.boundary_assign", text="Assign")
        row.operator("gamer.boundary_unassign", text="Remove")
        row = box.row(align=True)
        row.operator("gamer.boundary_select", text="Select").deselect = False
        row.operator("gamer.boundary_select", text="Deselect").deselect = True
        row = box.row(align=True)
        row.operator("gamer.select_marked_faces", text="All Marked").unmarked = False
        row.operator("gamer.select_marked_faces", text="All Unmarked").unmarked = True
    else:
        layout.label(text="Edit Mode: assign and select faces", icon='INFO')
    layout.operator("gamer.show_marker_colors", icon='COLOR')


_classes = (GAMER_UL_boundaries,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
