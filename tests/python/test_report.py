"""pygamer.report(): JSON-serialisable content, the writer and the plots."""
import json

import numpy as np
import pytest

import pygamer
from test_analysis import cube_arrays, torus_arrays


def test_report_is_strict_json_and_consistent():
    V, F = torus_arrays(nu=40, nv=20)
    m = pygamer.SurfaceMesh.from_arrays(V, F)
    r = pygamer.report(m, curvature_methods=("mdsb", "jet"))
    text = json.dumps(r, allow_nan=False)
    back = json.loads(text)
    assert back["mesh"] == {"n_vertices": 800, "n_edges": 2400, "n_faces": 1600}
    assert back["topology"]["genus"] == 1
    assert back["self_intersections"]["n_pairs"] == 0
    assert sum(back["quality"]["angle_histogram"]["counts"]) == 3 * 1600
    assert set(back["curvature"]) == {"mdsb", "jet"}
    assert back["curvature"]["mdsb"]["k1"]["median"] == pytest.approx(2.0, rel=0.03)
    assert "fidelity" not in back


def test_report_with_reference_measures_the_change():
    V, F = cube_arrays()
    a = pygamer.SurfaceMesh.from_arrays(V, F)
    b = pygamer.SurfaceMesh.from_arrays(V * 1.1, F)  # scaled about the corner (0,0,0)
    r = pygamer.report(a, reference=b, intersections=False, curvature_methods=())
    f = r["fidelity"]
    # a = [0,1]^3 lies inside b = [0,1.1]^3: every point of a is at most 0.1 from b's faces (a's
    # top/side faces are parallel to b's at 0.1); b's far corner is sqrt(3) * 0.1 from a's.
    assert f["a_to_b"]["max"] == pytest.approx(0.1)
    assert f["b_to_a"]["max"] == pytest.approx(0.1 * np.sqrt(3))  # b's corner (1.1,1.1,1.1) to (1,1,1)
    assert "self_intersections" not in r and r["curvature"] == {}


def test_write_report_and_plots(tmp_path):
    V, F = torus_arrays(nu=30, nv=15)
    r = pygamer.report(pygamer.SurfaceMesh.from_arrays(V, F))
    j, t = pygamer.write_report(r, tmp_path / "torus")
    assert json.load(open(j))["topology"]["betti"] == [1, 2, 1]
    txt = open(t).read()
    assert "Betti numbers [1, 2, 1], genus 1" in txt and "Self-intersections: 0 pairs" in txt
    paths = pygamer.plot_report(r, tmp_path / "torus")
    assert [p.rsplit("_", 1)[1] for p in paths] == ["angles.png", "valence.png", "curvature.png"]
    for p in paths:
        with open(p, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    from pygamer.report import plot_curvature
    with pytest.raises(ValueError, match="no curvature by 'jet'"):
        plot_curvature(r, tmp_path / "x.png", method="jet")
    with pytest.raises(ValueError, match="quantity"):
        plot_curvature(r, tmp_path / "x.png", quantity="shape_index")


def test_report_of_empty_mesh_is_still_json():
    m = pygamer.SurfaceMesh.from_arrays(np.zeros((0, 3)), np.zeros((0, 3), dtype=int))
    r = pygamer.report(m, curvature_methods=("mdsb",))
    json.dumps(r, allow_nan=False)
    assert r["mesh"]["n_faces"] == 0
