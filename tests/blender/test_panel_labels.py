"""The sidebar's texts read at the default sidebar width: Blender cuts labels that do not fit
("Regi...", "Meth...", "Max Radius-Edge" for "... Ratio"). Budgets measured on the tutorial
screenshots (docs/images/tutorial-*/, default sidebar, UI scale 1): a full-width number field
shows about 22 characters of name and value; a drop-down, object or file field with its name in
the same row keeps only about 6 characters of the name ("Histo..." for "Histogram File")."""
import types

import bpy

from blendgamer import domain_panel, panel_text, panels, quality_panels, tet_cutaway_panel, tet_panel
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
    for width in (229, 400):
        log = []
        context = _context(width)
        panel_text.wrapped_labels(LayoutRecorder(log), context, text, 'CHECKMARK')
        lines = [(k["text"], k["icon"]) for name, a, k in log if name == "label"]
        # The default 229-px sidebar shows 124 px of a boxed label's text (panel_text's screenshot
        # measure); 400 px, 295 px.
        assert all(panel_text.text_width(t) <= (124 if width == 229 else 295) for t, _ in lines)
        assert " ".join(t for t, _ in lines) == text
        assert [i for _, i in lines] == ['CHECKMARK'] + ['BLANK1'] * (len(lines) - 1)
    assert len(lines) < 4          # 400 px: two or three lines, not one per word


def test_wrapped_labels_measure_letters_not_characters():
    """The Tetrahedralization panel's screenshot cut "Warning: the mesh misses" (24 characters) to
    "Warning: the mesh mis..." on the default sidebar while "164.5°, 0 slivers; 6 files" (26) fit."""
    log = []
    panel_text.wrapped_labels(LayoutRecorder(log), _context(None),
                              "164.5°, 0 slivers; 6 files Warning: the mesh misses the bounds", 'ERROR')
    lines = [k["text"] for name, a, k in log if name == "label"]
    assert lines[0] == "164.5°, 0 slivers; 6 files"
    assert "Warning: the mesh misses" not in lines and lines[1] == "Warning: the mesh"


def test_a_word_wider_than_the_sidebar_is_broken_so_all_of_it_shows():
    path = "/home/someone/simulations/cell_with_a_long_name/tetrahedra"
    log = []
    panel_text.wrapped_labels(LayoutRecorder(log), _context(229), f"6 files in {path}.")
    lines = [k["text"] for name, a, k in log if name == "label"]
    assert "".join(lines[1:]) == path + "." and lines[0] == "6 files in"
    assert all(panel_text.text_width(t) <= 124 for t in lines)


def _status_drawn(status):
    tet = bpy.context.scene.gamer.tet
    tet.status, tet.status_error = status, False
    log = []
    tet_panel.draw_tet_settings(LayoutRecorder(log), bpy.context)
    lines = [k["text"] for name, a, k in log if name == "label" and k.get("icon") in ('CHECKMARK', 'BLANK1')]
    toggles = [k["text"] for name, a, k in log if name == "prop" and a[1] == "show_full_status"]
    return lines, toggles


def test_a_long_status_is_folded_to_its_first_lines_until_unfolded():
    """A report of missed bounds wraps to about 40 lines of the default sidebar."""
    words = " ".join(f"word{i}" for i in range(200))
    tet = bpy.context.scene.gamer.tet
    tet.show_full_status = False
    lines, toggles = _status_drawn("1104 vertices, 6396 tets. Warning: " + words)
    everything = panel_text.fitting_lines("1104 vertices, 6396 tets. Warning: " + words,
                                          panel_text.available_width(bpy.context))
    hidden = len(everything) - tet_panel.STATUS_LINES
    assert hidden > 10 and len(lines) == tet_panel.STATUS_LINES
    assert lines[:-1] == everything[:tet_panel.STATUS_LINES - 1] and lines[-1].endswith(" ...")
    assert toggles == [f"Show {hidden} More Lines"]
    tet.show_full_status = True
    lines, toggles = _status_drawn("1104 vertices, 6396 tets. Warning: " + words)
    assert lines == everything and toggles == ["Show Less"]
    tet.show_full_status = False
    lines, toggles = _status_drawn("8 vertices, 6 tets, min dihedral 35.3°")
    assert " ".join(lines) == "8 vertices, 6 tets, min dihedral 35.3°" and toggles == []


def test_labelled_prop_puts_the_name_on_a_row_of_its_own():
    log = []
    panel_text.labelled_prop(LayoutRecorder(log), bpy.context.scene.gamer_quality, "curvature_method",
                             "Method:")
    calls = [(name, k.get("text")) for name, a, k in log if name in ("label", "prop")]
    assert calls == [("label", "Method:"), ("prop", "")]
