"""Layout of the Tetrahedralization panel below the domain list (no computation here):
TetGen settings, formats, output, the Tetrahedralize button and the status of the last run."""
import textwrap

from .tet_props import FORMATS


def _wrapped(col, context, text, icon):
    region_width = context.region.width if context.region is not None else 300
    width = max(20, int((region_width - 40) / (7.0 * context.preferences.view.ui_scale)))
    for i, line in enumerate(textwrap.wrap(text, width, break_on_hyphens=False) or [""]):
        col.label(text=line, icon=icon if i == 0 else 'BLANK1')


def draw_tet_settings(layout, context):
    from . import metadata
    settings = context.scene.gamer.tet
    editable = not metadata.read_only_reason()

    box = layout.box()
    box.enabled = editable
    box.label(text="Quality", icon='MOD_MESHDEFORM')
    col = box.column(align=True)
    col.prop(settings, "quality")
    sub = col.column(align=True)
    sub.active = settings.quality
    sub.prop(settings, "max_radius_edge_ratio")
    sub.prop(settings, "min_dihedral_angle")
    col = box.column(align=True)
    col.prop(settings, "optimization_level")
    col.prop(settings, "keep_input_surface")
    row = col.row(align=True)
    row.prop(settings, "use_max_volume", text="")
    sub = row.row()
    sub.active = settings.use_max_volume
    sub.prop(settings, "max_volume", text="Global Max Volume")
    col.prop(settings, "second_order")
    col.prop(settings, "time_limit")

    box = layout.box()
    box.enabled = editable
    box.label(text="Export", icon='EXPORT')
    grid = box.grid_flow(row_major=True, columns=0, even_columns=True, align=True)
    for prop, _, _ in FORMATS:
        grid.prop(settings, prop)
    col = box.column(align=True)
    col.prop(settings, "output_dir", text="Folder")
    col.prop(settings, "file_name", text="Name")
    box.prop(settings, "load_result")

    layout.operator("gamer.tetrahedralize", icon='MESH_ICOSPHERE')
    if settings.status:
        box = layout.box()
        col = box.column(align=True)
        col.alert = settings.status_error
        _wrapped(col, context, settings.status, 'ERROR' if settings.status_error else 'CHECKMARK')
