"""Layout of the Info panel: the add-on's and pygamer's versions (or why pygamer cannot load) and
how to cite GAMer (the panel class is in panels.py)."""
from . import _pygamer, info
from .panel_text import wrapped_labels


def draw_info(layout, context):
    col = layout.column(align=True)
    col.label(text="BlendGAMer " + ".".join(map(str, info.ADDON_VERSION)))
    version = _pygamer.version()
    if version is None:
        col.label(text="pygamer: not available", icon='ERROR')
        # Why, in full (for a module built for another Python: both versions and the
        # download that fits); every operator fails with the same text.
        wrapped_labels(layout, context, _pygamer.error(), alert=True)
    else:
        col.label(text=f"pygamer {version}")
    layout.label(text="Please cite GAMer:")
    for citation in info.CITATIONS:
        box = layout.box()
        wrapped_labels(box, context, citation["text"])
        box.operator("wm.url_open", text="Open DOI", icon='URL').url = citation["url"]
