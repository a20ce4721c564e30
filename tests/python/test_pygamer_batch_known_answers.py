"""pygamer.batch against analytic answers on 300 objects: the ellipsoids, tori (genus 1) and
touching pairs of batch_shapes.py in a chunked OME-Zarr written here, meshed on a 2-worker
LocalCluster. Every object's volume is within 2 % of its analytic value, its genus is right, and
every touching pair shares its interface (the same triangles on both sides, of the analytic area)."""
import collections

import numpy as np
import pytest

import pygamer
from pygamer import batch

import batch_shapes

# A light conditioning, so the test stays quick.
# 8 nm voxels: the voxels' own volume is within 1.5 % of the analytic one (batch_shapes), and the
# objects are small enough (~10k faces) for 300 of them to take about a minute on 2 workers.
VOXEL_SIZE = (8.0, 8.0, 9.6)
RECIPE = [{"step": "smooth_surface", "iterations": 3}, {"step": "coarsen_dense", "iterations": 1},
          {"step": "normal_smooth"}]


@pytest.fixture(scope="module")
def known(tmp_path_factory):
    """225 grid cells, a third of them a pair of labels: 300 objects in 105 x 130 x 234 voxels,
    chunked (32, 32, 32) so that most objects straddle chunks."""
    root = tmp_path_factory.mktemp("known")
    labels, truth = batch_shapes.make_volume((5, 5, 9), seed=19, voxel_size=VOXEL_SIZE)
    assert labels.shape == (105, 130, 234)
    path = batch_shapes.write_ome_zarr(root / "cell.zarr", labels, chunks=(32, 32, 32), voxel_size=VOXEL_SIZE)
    summary = batch.run(path, root / "out", recipe=RECIPE, workers=2, progress=False, log=lambda m: None)
    return labels, truth, summary, {r["label"]: r for r in batch.read_manifest(summary["manifest"])}


def test_three_hundred_objects_of_three_kinds_all_meshed(known):
    labels, truth, summary, rows = known
    assert collections.Counter(t["kind"] for t in truth.values()) == {"ellipsoid": 75, "torus": 75, "pair": 150}
    assert sorted(rows) == sorted(truth) == list(range(1, 301))
    assert (summary["ok"], summary["error"], summary["skipped"]) == (300, 0, 0)
    counts = np.bincount(labels.ravel(), minlength=301)
    assert [rows[label]["voxels"] for label in sorted(rows)] == list(counts[1:])


def test_every_volume_is_within_2_percent_and_every_genus_right(known):
    _, truth, _, rows = known
    wrong = []
    for label, t in truth.items():
        r = rows[label]
        error = r["volume"] / t["volume"] - 1
        if abs(error) > 0.02 or (r["genus"], r["components"], r["solid"]) != (t["genus"], 1, True):
            wrong.append((label, t["kind"], f"{100 * error:+.2f} %", r["genus"], r["components"], r["solid"]))
    assert not wrong


def _corners(V, F):
    """The distinct corner positions of faces F, rounded to 1e-6 nm, sorted."""
    return np.unique(np.round(V[F].reshape(-1, 3), 6), axis=0)


def test_every_touching_pair_shares_its_interface_and_nothing_else_touches(known):
    _, truth, _, rows = known
    pairs = [(a, t["partner"]) for a, t in truth.items() if t.get("partner") and a < t["partner"]]
    assert len(pairs) == 75
    alone = [label for label, t in truth.items() if "partner" not in t]
    assert [rows[label]["neighbours"] for label in alone] == [None] * 150
    area_errors = {}
    for a, b in pairs:
        assert (rows[a]["neighbours"], rows[b]["neighbours"]) == (str(b), str(a))
        ma, mb = pygamer.read(rows[a]["surface"]), pygamer.read(rows[b]["surface"])
        fa, fb = ma.faces[ma.markers == b], mb.faces[mb.markers == a]
        assert len(fa) == len(fb) > 0, (a, b)
        assert np.array_equal(_corners(ma.vertices, fa), _corners(mb.vertices, fb)), (a, b)
        V = ma.vertices
        area = 0.5 * np.linalg.norm(np.cross(V[fa[:, 1]] - V[fa[:, 0]], V[fa[:, 2]] - V[fa[:, 0]]), axis=1).sum()
        area_errors[(a, b)] = area / truth[a]["interface_area"] - 1
    # The voxelised ellipse is a staircase disc whose rim the contour cuts: at 8 nm its area is the
    # analytic one within a few percent (-5.1 % seen), at 5 nm within 5 %.
    worst = max(area_errors, key=lambda k: abs(area_errors[k]))
    assert abs(area_errors[worst]) < 0.08, (worst, area_errors[worst])
