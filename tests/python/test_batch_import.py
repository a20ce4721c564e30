"""blendgamer/batch.py import-molecule in a real headless Blender."""
import json
import os
import pathlib

import pytest

from blender_under_test import run_batch

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
DATA = pathlib.Path(os.environ.get("GAMER_DATA_DIR", SOURCE / ".." / "shared" / "data"))
pytestmark = pytest.mark.blender


def test_import_molecule_job_with_enclosing_box(tmp_path):
    pdb = DATA / "proteins" / "1crn.pdb"
    r = run_batch("import-molecule", str(pdb), "--spacing", "1.0", "--enclose", "box",
                  "--output", str(tmp_path))
    assert r.returncode == 0, r.stderr + r.stdout
    summary = json.loads((tmp_path / "surface.json").read_text())
    s, d = summary["surface"], summary["domain"]
    for part in (s, d):
        assert part["closed"] and part["manifold"] and part["consistently_oriented"]
        assert part["volume"] > 0
    assert s["object"] == "1crn" and s["markers"] == [0]
    assert d["object"] == "Enclosing Box" and d["markers"] == [1]
    assert d["volume"] > s["volume"]
    # The same surface as the library call with the same options.
    import pygamer
    mesh, _ = pygamer.molecular_surface(str(pdb), "ses", spacing=1.0)
    assert (s["vertices"], s["faces"]) == (mesh.n_vertices, mesh.n_faces)
    assert (tmp_path / "1crn.blend").stat().st_size > 0
    assert f"GAMer batch import-molecule: outputs in {tmp_path}" in r.stdout.splitlines()


def test_import_molecule_job_bad_file_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.pdb"
    bad.write_text("ATOM      1  N   THR A   1      17.047  14.099\n")
    r = run_batch("import-molecule", str(bad), "--output", str(tmp_path / "out"))
    assert r.returncode != 0
    assert "GAMer batch import-molecule: error: " in r.stderr
    assert f"{bad}:1:" in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "out").exists()
