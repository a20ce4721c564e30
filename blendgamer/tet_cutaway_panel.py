"""Layout only: the Cut-Away sub-panel of the Tetrahedralization panel (plane, what to keep and
colour, the buttons, the status of the last cut and the legend with the tet counts per colour)."""
import bpy

from .panel_text import available_width, text_width, wrapped_labels
from .panels import panel


def _choice(layout, settings, prop, label):
    # Label on a row of its own: beside it, half a sidebar cuts the choices ("Min Dih...").
    col = layout.column(align=True)
    col.label(text=label)
    col.row(align=True).prop(settings, prop, expand=True)


LABEL_SHARE = 0.34            # of the row, for a colour's meaning beside its bar and count


def draw_legend(layout, context, settings):
    """The histogram with the colour key: one row per colour with its meaning, a bar of that
    colour as long as its share of the tets, and the number of tets. Meanings too wide for their
    share of the row (the regions' names) get rows of their own above their bars, for every colour
    alike."""
    box = layout.box()
    wrapped_labels(box, context, settings.legend_title, 'COLOR')
    most = max((row.count for row in settings.legend), default=0) or 1
    room = LABEL_SHARE * available_width(context)
    own_rows = any(text_width(row.label) > room for row in settings.legend)
    col = box.column(align=True)
    for row in settings.legend:
        if own_rows:
            col.label(text=row.label)
            split = col.split(factor=0.7)
        else:
            split = col.split(factor=LABEL_SHARE)
            split.label(text=row.label)
            split = split.split(factor=0.7)
        if row.count:
            bar = split.split(factor=max(row.count / most, 0.04), align=True)
            bar.prop(row, "color", text="")
            bar.label(text="")
        else:
            split.label(text="")
        split.label(text=str(row.count))


def draw_cutaway(layout, context):
    settings = context.scene.gamer_cutaway
    layout.prop(settings, "after_run")
    layout.prop(settings, "plane", text="Plane")
    _choice(layout, settings, "keep_rule", "Keep a tet if behind:")
    _choice(layout, settings, "color_by", "Colour by:")
    layout.prop(settings, "live")
    col = layout.column(align=True)
    col.operator("gamer.tet_cutaway", icon='MOD_BOOLEAN')
    col.operator("gamer.tet_cutaway_update", icon='FILE_REFRESH')
    if settings.status:
        wrapped_labels(layout.box(), context, settings.status,
                       'ERROR' if settings.status_error else 'INFO', settings.status_error)
    if len(settings.legend):
        draw_legend(layout, context, settings)


GAMER_PT_tet_cutaway = panel("GAMER_PT_tet_cutaway", "Cut-Away", draw_cutaway,
                             parent="GAMER_PT_tetrahedralization")

_classes = (GAMER_PT_tet_cutaway,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
