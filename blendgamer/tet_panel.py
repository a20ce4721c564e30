"""Layout of the Tetrahedralization panel (no computation here): the domain list (domain_panel.py),
then the TetGen settings, formats, output, the Tetrahedralize button and the status of the last
run."""
from . import metadata
from .domain_panel import draw_domains
from .panel_text import wrapped_labels
from .tet_props import FORMATS

STATUS_LINES = 8


def draw_tetrahedralization(layout, context):
    """The whole panel: the domain list, Add Enclosing Domain, then the settings below."""
    draw_domains(layout, context)
    layout.operator("gamer.add_enclosing_domain", icon='CUBE')
    draw_tet_settings(layout, context)


def draw_tet_settings(layout, context):
    settings = context.scene.gamer.tet
    editable = not metadata.read_only_reason()

    box = layout.box()
    box.enabled = editable
    box.label(text="Quality", icon='MOD_MESHDEFORM')
    col = box.column(align=True)
    col.prop(settings, "quality")
    sub = col.column(align=True)
    sub.active = settings.quality
    # "Max Radius-Edge Ratio 1.300" does not fit the default sidebar width (the tooltip has it).
    sub.prop(settings, "max_radius_edge_ratio", text="Radius-Edge")
    sub.prop(settings, "min_dihedral_angle")
    col = box.column(align=True)
    col.prop(settings, "optimization_level")
    col.prop(settings, "optimization_max_dihedral")
    col.prop(settings, "keep_input_surface")
    # Checkbox and value on one row cut the name ("Global Max Vol"): a row each.
    col.prop(settings, "use_max_volume")
    sub = col.row()
    sub.active = settings.use_max_volume
    sub.prop(settings, "max_volume", text="Volume")
    col.prop(settings, "second_order")
    col.prop(settings, "time_limit")

    box = layout.box()
    box.enabled = editable
    box.prop(settings, "use_size_field")
    col = box.column(align=True)
    col.active = settings.use_size_field
    col.prop(settings, "use_surface_size")
    sub = col.row()
    sub.active = settings.use_size_field and settings.use_surface_size
    sub.prop(settings, "surface_size", text="Size")
    col.prop(settings, "gradation")
    col.prop(settings, "use_max_size", text="Cap Size")
    sub = col.row()
    sub.active = settings.use_size_field and settings.use_max_size
    sub.prop(settings, "max_size", text="Size")

    box = layout.box()
    box.enabled = editable
    box.label(text="Export", icon='EXPORT')
    grid = box.grid_flow(row_major=True, columns=0, even_columns=True, align=True)
    for prop, _, _ in FORMATS:
        grid.prop(settings, prop)
    # The name would be cut beside a drop-down: a label row, then the three choices as buttons.
    col = box.column(align=True)
    col.label(text="Export Curvature:")
    col.row(align=True).prop(settings, "export_curvature", expand=True)
    col = box.column(align=True)
    col.prop(settings, "output_dir", text="Folder")
    col.prop(settings, "file_name", text="Name")
    box.prop(settings, "load_result")

    layout.operator("gamer.tetrahedralize", icon='MESH_ICOSPHERE')
    if settings.status:
        box = layout.box()
        # A report of the bounds it missed runs to 40 lines of the sidebar: folded to its first
        # STATUS_LINES (the whole text is in the Info editor too) unless the user unfolds it.
        hidden = wrapped_labels(box, context, settings.status,
                                'ERROR' if settings.status_error else 'CHECKMARK', settings.status_error,
                                max_lines=None if settings.show_full_status else STATUS_LINES)
        if hidden or settings.show_full_status:
            box.prop(settings, "show_full_status", emboss=False,
                     icon='TRIA_UP' if settings.show_full_status else 'TRIA_DOWN',
                     text="Show Less" if settings.show_full_status else f"Show {hidden} More Lines")
