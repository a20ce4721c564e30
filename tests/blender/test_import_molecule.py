"""File > Import > Molecule as GAMer surface (import_scene.gamer_molecule) in headless Blender."""
import os

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, import_ops, typed_values
from helpers import check_closed_oriented, scene_snapshot


def _pdb(data_dir):
    return os.path.join(data_dir, "proteins", "2jho.pdb")


def test_menu_entries_are_registered():
    assert hasattr(bpy.ops.import_scene, "gamer_molecule")
    assert hasattr(bpy.ops.import_scene, "gamer_volume")
    assert import_ops._menu_import in bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize()


def test_2jho_ses_is_closed_oriented_and_matches_pygamer(data_dir):
    path = _pdb(data_dir)
    assert bpy.ops.import_scene.gamer_molecule(filepath=path, method='SES', spacing=1.0) \
        == {'FINISHED'}
    obj = bpy.context.active_object
    assert obj.name == "2jho" and obj.select_get()
    assert np.allclose(np.array(obj.matrix_world), np.eye(4))
    arrays, vol = check_closed_oriented(obj)
    mesh, stats = _pygamer.load().molecular_surface(path, "ses", spacing=1.0)
    assert len(obj.data.vertices) == mesh.n_vertices
    assert len(obj.data.polygons) == mesh.n_faces
    # The same coordinates (Blender stores float32) and the same triangles in the same order.
    assert np.allclose(arrays.vertices, mesh.vertices, atol=1e-4)
    assert np.array_equal(arrays.faces, mesh.faces)
    assert vol == pytest.approx(stats["volume"], rel=1e-5)
    assert "gamer_marker" not in obj.data.attributes      # nothing to mark


def test_dialog_options_reach_pygamer(data_dir):
    """Gaussian with chain filter, HETATM and cavities: the operator's mesh equals the library
    call with the same options (and differs from the defaults' mesh)."""
    path = _pdb(data_dir)
    pygamer = _pygamer.load()
    chain = sorted(set(pygamer.read_molecule(path)["chain"]))[0]
    opts = dict(method='GAUSSIAN', spacing=1.2, blobbyness=-0.4, isovalue=1.2, hetatm=True,
                chains=chain, keep_cavities=True)
    assert bpy.ops.import_scene.gamer_molecule(filepath=path, **opts) == {'FINISHED'}
    obj = bpy.context.active_object
    check_closed_oriented(obj)
    mesh, stats = pygamer.molecular_surface(path, "gaussian", spacing=1.2, blobbyness=-0.4,
                                            isovalue=1.2, hetatm=True, chains=chain,
                                            keep_cavities=True)
    assert (len(obj.data.vertices), len(obj.data.polygons)) == (mesh.n_vertices, mesh.n_faces)
    assert stats["atoms"] > len(pygamer.read_molecule(path, chains=chain)["xyz"])  # HETATMs
    plain, _ = pygamer.molecular_surface(path, "gaussian", spacing=1.2)
    assert plain.n_faces != mesh.n_faces


def test_property_defaults_equal_the_library_defaults():
    """The dialog repeats pygamer's C++ defaults; they must not drift apart."""
    pygamer = _pygamer.load()
    defaults = pygamer._core.MolecularSurfaceOptions()
    props = import_ops.GAMER_OT_import_molecule.__annotations__
    for name in ("spacing", "probe_radius", "blobbyness", "isovalue"):
        assert props[name].keywords["default"] == pytest.approx(getattr(defaults, name)), name
    assert props["keep_cavities"].keywords["default"] is defaults.keep_cavities
    assert props["method"].keywords["default"] == defaults.method.upper()


def test_float_properties_reach_pygamer_as_typed():
    """Blender keeps FloatProperty values as float32; the operators pass the typed decimal on
    (a spacing of 1.2 must be 1.2, not 1.2000000477)."""
    for value in (1.2, 0.6, 1.4, -0.2, 0.05, 90.0, 1e-4):
        stored = float(np.float32(value))
        assert typed_values.typed(stored) == value
    assert typed_values.typed(None) is None            # an optional bound left unset
    op = import_ops.GAMER_OT_import_volume
    assert typed_values.typed3([np.float32(0.1)] * 3) == (0.1, 0.1, 0.1)
    assert op.bl_idname == "import_scene.gamer_volume"


def test_malformed_file_is_an_error_naming_file_and_line(data_dir, tmp_path):
    lines = open(_pdb(data_dir)).read().splitlines()
    k = [i for i, line in enumerate(lines) if line.startswith("ATOM")][5]
    lines[k] = lines[k][:30] + "  abc.de" + lines[k][38:]
    bad = tmp_path / "broken.pdb"
    bad.write_text("\n".join(lines) + "\n")
    before = scene_snapshot()
    with pytest.raises(RuntimeError, match=rf"Import molecule: .*broken\.pdb:{k + 1}: bad x"):
        bpy.ops.import_scene.gamer_molecule(filepath=str(bad), spacing=1.0)
    assert scene_snapshot() == before


def test_missing_file_and_bad_chain_are_errors(tmp_path, data_dir):
    before = scene_snapshot()
    with pytest.raises(RuntimeError, match="Import molecule: .*nothere.pdb"):
        bpy.ops.import_scene.gamer_molecule(filepath=str(tmp_path / "nothere.pdb"))
    with pytest.raises(RuntimeError, match="Import molecule: "):
        bpy.ops.import_scene.gamer_molecule(filepath=_pdb(data_dir), chains="Q", spacing=1.0)
    assert scene_snapshot() == before
