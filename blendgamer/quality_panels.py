"""Layout only: the Mesh Quality checks, findings list, report and curvature display, drawn as
sub-panels of the Mesh Quality panel (panels.GAMER_PT_mesh_quality)."""
import bpy
from bpy.types import UIList

from .panel_text import labelled_prop, wrapped_labels
from .panels import panel


class GAMER_UL_findings(UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        icons = {'VERT': 'VERTEXSEL', 'EDGE': 'EDGESEL', 'FACE': 'FACESEL'}
        row = layout.row(align=True)
        row.alert = item.count > 0
        row.label(text=item.label, icon=icons[item.domain])
        op = row.operator("gamer.select_finding", text="", icon='RESTRICT_SELECT_OFF')
        op.index = index


def draw_quality_checks(layout, context):
    s = context.scene.gamer_quality
    col = layout.column(align=True)
    # Short texts: "Degeneracy Tolerance" is cut at the default sidebar width, and "Wheel
    # Valence" says more than "Wagon Wheel N" (the tooltips keep the full descriptions).
    col.prop(s, "min_angle")
    col.prop(s, "max_angle")
    col.prop(s, "wagon_wheel_valence", text="Wheel Valence")
    col.prop(s, "degeneracy_tolerance", text="Degen. Tol.")
    grid = layout.grid_flow(columns=2, align=True)
    for check, label in (('ANGLES', "Angles"), ('WAGON_WHEELS', "Wagon Wheels"),
                         ('DEGENERATE', "Degenerate"), ('INTERSECTIONS', "Intersections"),
                         ('SOLID', "Solid")):
        grid.operator("gamer.quality_check", text=label).check = check
    layout.operator("gamer.quality_check", text="Run All Checks", icon='CHECKMARK').check = 'ALL'
    obj = context.active_object
    if obj is None or obj.type != 'MESH':
        return
    f = obj.gamer_findings
    if f.summary:
        wrapped_labels(layout, context, f.summary)
    layout.template_list("GAMER_UL_findings", "", f, "items", f, "active_index", rows=4)
    layout.prop(s, "report_path")
    layout.operator("gamer.mesh_report", icon='TEXT')


def draw_curvature(layout, context):
    s = context.scene.gamer_quality
    # Drop-downs take most of the row and cut their label ("Meth..."): label rows of their own.
    col = layout.column(align=True)
    labelled_prop(col, s, "curvature_method", "Method:")
    labelled_prop(col, s, "curvature_quantity", "Quantity:")
    col.separator()
    col.prop(s, "smoothing_passes")
    layout.prop(s, "range_mode", expand=True)
    # One above the other: side by side, half a sidebar cuts "High %" to "Hig".
    col = layout.column(align=True)
    if s.range_mode == 'PERCENTILE':
        col.prop(s, "percentile_low")
        col.prop(s, "percentile_high")
    else:
        col.prop(s, "fixed_min")
        col.prop(s, "fixed_max")
    labelled_prop(layout, s, "histogram_path", "Histogram PNG (optional):")
    layout.operator("gamer.curvature", icon='COLOR')


GAMER_PT_quality_checks = panel("GAMER_PT_quality_checks", "Quality Checks", draw_quality_checks,
                                parent="GAMER_PT_mesh_quality")
GAMER_PT_curvature = panel("GAMER_PT_curvature", "Curvature", draw_curvature, parent="GAMER_PT_mesh_quality")

_classes = (GAMER_UL_findings, GAMER_PT_quality_checks, GAMER_PT_curvature)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
