"""blendgamer/batch.py run the way the README's main job runs it: a real headless Blender."""
import json
import os
import pathlib

import pytest

from blender_under_test import run_batch

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
pytestmark = pytest.mark.blender


def test_check_topology_job_writes_the_report_and_the_blend(tmp_path):
    r = run_batch("check-topology", str(SOURCE / "docs/examples/data/single-TT.off"), "--output", str(tmp_path))
    assert r.returncode == 0, r.stderr + r.stdout
    report = json.loads((tmp_path / "topology.json").read_text())
    # single-TT.off: 4,980 vertices, 9,956 faces, closed genus 0 (shared/data README).
    assert (report["n_vertices"], report["n_faces"], report["euler_characteristic"]) == (4980, 9956, 2)
    assert report["closed"] and report["manifold"] and report["consistently_oriented"]
    assert (tmp_path / "single-TT.blend").stat().st_size > 0
    assert f"GAMer batch check-topology: outputs in {tmp_path}" in r.stdout.splitlines()


def test_missing_input_fails_with_the_file_named(tmp_path):
    missing = tmp_path / "nope.off"
    r = run_batch("check-topology", str(missing), "--output", str(tmp_path / "out"))
    assert r.returncode != 0
    assert f"GAMer batch check-topology: error: {missing}:0: cannot open for reading" in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "out").exists()
