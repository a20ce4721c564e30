"""The sidebar's texts read at the default sidebar width: Blender cuts labels that do not fit
("Regi...", "Meth...", "Max Radius-Edge" for "... Ratio"). Budgets measured on the tutorial
screenshots (docs/images/tutorial-*/, default sidebar, UI scale 1): a full-width number field
shows about 22 characters of name and value; a drop-down, object or file field with its name in
the same row keeps only about 6 characters of the name ("Histo..." for "Histogram File")."""
import types

import bpy

from blendgamer import domain_panel, panel_text, panels, quality_panels, tet_cutaway_panel
from helpers import CUBE_F, CUBE_V, LayoutRecorder, add_object

NUMBER_NAME_MAX = 18          # + a value of about 4 characters
INLINE_NAME_MAX = 7           # "N-gons" fits beside its drop-down; "Method" did not always


def _context(width):
    """What panel_text reads of a context: the region (None when no region draws) and the UI
    scale (1 in factory settings)."""
    region = None if width is None else types.SimpleNamespace(width=width)
    return types.SimpleNamespace(region=region, preferences=bpy.context.preferences)


def _shown_name(data, prop, kwargs):
    text = kwargs.get("text")
    return data.bl_rna.properties[prop].name if text is None else text


def _draw_everything(log):
    for cls in panels._classes + quality_panels._classes[1:] + tet_cutaway_panel._classes:
        cls.draw(types.SimpleNamespace(layout=LayoutRecorder(log)), bpy.context)


def test_every_field_name_fits_the_default_sidebar():
    obj = add_object("a_rather_long_object_name", CUBE_V, CUBE_F)
    obj.gamer.domain.is_domain = True
    bpy.context.scene.gamer.active_domain_index = bpy.data.objects.find(obj.name)
    bpy.ops.gamer.boundary_add()
    obj.gamer_findings.summary = "a: min angle 45°; 0 wagon wheels; 0 degenerate faces; " \
        "0 intersecting pairs; solid, 1 components, Betti [1, 0, 1], genus 0"
    bpy.context.scene.gamer.tet.status = "8 vertices, 6 tets, min dihedral 35.3°, max 90.0°, " \
        "0 slivers; 1 file in /tmp"
    log = []
    _draw_everything(log)
    props = [(args[0], args[1], kwargs) for name, args, kwargs in log if name == "prop"]
    assert len(props) > 30, "the panels drew almost nothing: the recorder no longer works"
    too_long = []
    for data, prop, kwargs in props:
        rna = data.bl_rna.properties[prop]
        shown = _shown_name(data, prop, kwargs)
        if rna.type in ('INT', 'FLOAT') and getattr(rna, "array_length", 0) == 0:
            if len(shown) > NUMBER_NAME_MAX:
                too_long.append((prop, shown))
        elif rna.type in ('POINTER', 'STRING') or (rna.type == 'ENUM' and not kwargs.get("expand")):
            if len(shown) > INLINE_NAME_MAX:
                too_long.append((prop, shown))
    assert too_long == []
    # The long names that were cut are drawn with a label row of their own or a short text.
    names = {p: _shown_name(d, p, k) for d, p, k in props}
    assert names["region_point"] == names["curvature_method"] == names["histogram_path"] == ""
    assert names["max_radius_edge_ratio"] == "Radius-Edge"
    labels = [kwargs.get("text", "") for name, args, kwargs in log if name == "label"]
    assert "Region Point (optional):" in labels and "Method:" in labels


def test_domain_rows_give_the_name_the_whole_row():
    box = add_object("Enclosing Box", CUBE_V, CUBE_F)
    hole = add_object("2jho", CUBE_V, CUBE_F)
    box.gamer.domain.region_marker = 2
    hole.gamer.domain.is_hole = True
    for obj, expected in ((box, [("Enclosing Box", 'MESH_DATA'), ("2", 'NONE')]),
                          (hole, [("2jho", 'SELECT_SUBTRACT')])):
        log = []
        domain_panel.GAMER_UL_domains.draw_item(None, bpy.context, LayoutRecorder(log), None, obj,
                                                   0, None, "", 0)
        drawn = [(k.get("text"), k.get("icon", 'NONE')) for name, a, k in log if name == "label"]
        assert drawn == expected


def test_wrapped_labels_break_at_the_region_width_and_keep_every_word():
    text = "Enclosing Box: box around single-TT, margin 58.1, edge length 12.01 (target 12), " \
        "14044 triangles with marker 10"
    for width in (200, 400):
        log = []
        context = _context(width)
        panel_text.wrapped_labels(LayoutRecorder(log), context, text, 'CHECKMARK')
        lines = [(k["text"], k["icon"]) for name, a, k in log if name == "label"]
        # 200 px: the default sidebar, where 22 characters fit on the screenshots.
        assert all(len(t) <= (22 if width == 200 else 50) for t, _ in lines)
        assert " ".join(t for t, _ in lines) == text
        assert [i for _, i in lines] == ['CHECKMARK'] + ['BLANK1'] * (len(lines) - 1)
    assert len(lines) < 4          # 400 px: two or three lines, not one per word
    # No region (a script drawing the panel): still lines of a sidebar's width.
    assert 20 <= panel_text.line_width(_context(None)) <= 40


def test_labelled_prop_puts_the_name_on_a_row_of_its_own():
    log = []
    panel_text.labelled_prop(LayoutRecorder(log), bpy.context.scene.gamer_quality, "curvature_method",
                             "Method:")
    calls = [(name, k.get("text")) for name, a, k in log if name in ("label", "prop")]
    assert calls == [("label", "Method:"), ("prop", "")]
