"""Layout of the Surface Mesh Conditioning panel (the panel class is in panels.py)."""


def panel_column(layout, context, title):
    """A column of the Surface Mesh Conditioning panel headed "<title> (whole mesh)", or
    "(selected vertices)" in Edit Mode: what the operators drawn into it work on."""
    col = layout.column(align=True)
    where = "selected vertices" if context.mode == 'EDIT_MESH' else "whole mesh"
    col.label(text=f"{title} ({where})")
    return col


def draw_conditioning(layout, context):
    col = panel_column(layout, context, "Smoothing")
    col.operator("gamer.smooth_surface", icon='MOD_SMOOTH')
    col.operator("gamer.normal_smooth", icon='NORMALS_FACE')
    col.operator("gamer.refine", icon='MOD_SUBSURF')
    col = panel_column(layout, context, "Coarsening")
    col.operator("gamer.coarsen_dense", icon='MOD_DECIM')
    col.operator("gamer.coarsen_flat", icon='MOD_DECIM')
    layout.operator("gamer.fill_holes", icon='MOD_TRIANGULATE')
    layout.operator("gamer.repair_self_intersections", icon='MOD_MESHDEFORM')
