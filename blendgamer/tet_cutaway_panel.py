"""Layout only: the Cut-Away sub-panel of the Tetrahedralization panel (plane, what to keep and
colour, the buttons, the status of the last cut and the legend with the tet counts per colour)."""
import bpy
from bpy.types import Panel

from .panel_text import wrapped_labels
from .panels import GAMerPanelMixin

BAR_CHARACTERS = 10        # the longest bar of the legend, in characters


def _choice_row(layout, settings, prop, label):
    split = layout.split(factor=0.3)
    split.label(text=label)
    split.row(align=True).prop(settings, prop, expand=True)


def draw_legend(layout, settings):
    """One row per colour: swatch, meaning, a bar and the number of tets (the histogram)."""
    box = layout.box()
    box.label(text=settings.legend_title, icon='COLOR')
    most = max((row.count for row in settings.legend), default=0) or 1
    col = box.column(align=True)
    for row in settings.legend:
        split = col.split(factor=0.14, align=True)
        split.prop(row, "color", text="")
        split = split.split(factor=0.38)
        split.label(text=row.label)
        bar = "█" * round(BAR_CHARACTERS * row.count / most) or ("▏" if row.count else "")
        split.label(text=f"{bar} {row.count}")


class GAMER_PT_tet_cutaway(GAMerPanelMixin, Panel):
    bl_label = "Cut-Away"
    bl_idname = "GAMER_PT_tet_cutaway"
    bl_parent_id = "GAMER_PT_tetrahedralization"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.gamer_cutaway
        layout.prop(settings, "after_run")
        layout.prop(settings, "plane", text="Plane")
        _choice_row(layout, settings, "keep_rule", "Keep:")
        _choice_row(layout, settings, "color_by", "Colour:")
        layout.prop(settings, "live")
        row = layout.row(align=True)
        row.operator("gamer.tet_cutaway", icon='MOD_BOOLEAN')
        row.operator("gamer.tet_cutaway_update", text="Update", icon='FILE_REFRESH')
        if settings.status:
            wrapped_labels(layout.box(), context, settings.status,
                           'ERROR' if settings.status_error else 'INFO', settings.status_error)
        if len(settings.legend):
            draw_legend(layout, settings)


_classes = (GAMER_PT_tet_cutaway,)


# Registers in order, unregisters in reverse.
register, unregister = bpy.utils.register_classes_factory(_classes)
