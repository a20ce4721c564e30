"""Layout of the domain rows of the Tetrahedralization panel (the panel class is in panels.py)."""
import bpy
from bpy.types import UIList

from .domain_ops import active_domain_object
from .panel_text import labelled_prop, read_only_box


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


def draw_domains(layout, context):
    editable = read_only_box(layout)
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


_classes = (GAMER_UL_domains,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
