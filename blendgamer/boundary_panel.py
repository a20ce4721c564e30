"""Layout of the Boundary Marking panel and of the domain rows of the Tetrahedralization panel
(the panel classes are in panels.py and call draw_boundary_marking / draw_domains)."""
import bpy
from bpy.types import UIList

from . import metadata
from .boundary_props import active_boundary
from .panel_text import labelled_prop, wrapped_labels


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


class GAMER_UL_domains(UIList):
    """Objects of the scene that are tetrahedralization domains (a filter over bpy.data.objects)."""

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        # The whole row for the name (a second label halved it: "Encl..."); the icon says hole or
        # region, the region's marker is a narrow number column.
        d = item.gamer.domain
        row = layout.row(align=True)
        row.label(text=item.name, icon='SELECT_SUBTRACT' if d.is_hole else 'MESH_DATA')
        if not d.is_hole:
            sub = row.row()
            sub.alignment = 'RIGHT'
            sub.label(text=str(d.region_marker))

    def filter_items(self, context, data, propname):
        objects = getattr(data, propname)
        in_scene = context.scene.objects
        flags = [self.bitflag_filter_item
                 if o.type == 'MESH' and o.gamer.domain.is_domain and
                 in_scene.get(o.name) is not None else 0 for o in objects]
        return flags, []


def _read_only_box(layout):
    reason = metadata.read_only_reason()
    if reason:
        box = layout.box()
        box.label(text="Newer GAMer data: read-only", icon='ERROR')
        box.label(text="Update the add-on to edit it")
    return reason is None


def draw_boundary_marking(layout, context):
    editable = _read_only_box(layout)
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


def draw_domains(layout, context):
    editable = _read_only_box(layout)
    scene = context.scene
    layout.label(text="Domains")
    row = layout.row()
    row.enabled = editable
    row.template_list("GAMER_UL_domains", "", bpy.data, "objects", scene.gamer,
                      "active_domain_index", rows=3)
    col = row.column(align=True)
    col.operator("gamer.domain_add_selected", icon='ADD', text="")
    col.operator("gamer.domain_remove", icon='REMOVE', text="")
    col.separator()
    col.operator("gamer.domain_remove_all", icon='X', text="")
    from .domain_ops import active_domain_object
    obj = active_domain_object(context)
    if obj is None:
        return
    d = obj.gamer.domain
    box = layout.box()
    box.enabled = editable
    box.label(text=obj.name, icon='MESH_DATA')
    box.prop(d, "is_hole")
    col = box.column()
    col.active = not d.is_hole
    col.prop(d, "region_marker")
    row = col.row(align=True)
    row.prop(d, "use_volume_constraint", text="")
    sub = row.row()
    sub.active = d.use_volume_constraint
    sub.prop(d, "volume_constraint")
    labelled_prop(col, d, "region_point", "Region Point (optional):")


_classes = (GAMER_UL_boundaries, GAMER_UL_domains)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
