"""pygamer.batch on a small generated OME-Zarr of shapes (batch_shapes.py): shared interfaces as
label_surfaces gives them on the whole volume, the voxel size and origin from the metadata, and a
2-worker LocalCluster giving the serial run's results object by object, with small objects sharing
tasks. (The analytic volumes and genera, on 300 objects, are test_pygamer_batch_known_answers'.)"""
import numpy as np
import pytest

import pygamer
from pygamer import batch

import batch_shapes

# A light conditioning, so the test stays quick; the GAMer recipe is the benchmark's.
RECIPE = [{"step": "smooth_surface", "iterations": 3}, {"step": "coarsen_dense", "iterations": 1},
          {"step": "normal_smooth"}]
# Coarse voxels: objects of ~1,000 voxels, two to a task (_batch_tasks), so the cluster run's tasks
# hold several objects each.
COARSE = (10.0, 10.0, 12.0)
# Columns that say when and where an object was meshed, not what came out.
CIRCUMSTANCES = ("seconds", "worker_pid", "surface", "report", "attempts")


@pytest.fixture(scope="module")
def shapes(tmp_path_factory):
    """Two cells of each kind (8 labels), chunked (16, 32, 32) so objects straddle chunks, meshed
    serially and on a 2-worker LocalCluster."""
    root = tmp_path_factory.mktemp("shapes")
    labels, truth = batch_shapes.make_volume((1, 2, 3), seed=3, voxel_size=COARSE)
    batch_shapes.write_ome_zarr(root / "cell.zarr", labels, voxel_size=COARSE)
    serial = batch.run(root / "cell.zarr", root / "serial", recipe=RECIPE, workers=0)
    messages = []
    cluster = batch.run(root / "cell.zarr", root / "cluster", recipe=RECIPE, workers=2, log=messages.append)
    return truth, labels, serial, cluster, messages


def _rows(summary):
    return {r["label"]: r for r in batch.read_manifest(summary["manifest"])}


def _corners(V, F):
    """The distinct corner positions of faces F, rounded to 1e-6 nm, sorted."""
    return np.unique(np.round(V[F].reshape(-1, 3), 6), axis=0)


def test_touching_pairs_share_their_interface(shapes):
    truth, labels, serial, _, _ = shapes
    rows = _rows(serial)
    pairs = [(a, t["partner"]) for a, t in truth.items() if t.get("partner") and a < t["partner"]]
    assert len(pairs) == 2
    whole, _ = pygamer.label_surfaces(labels, spacing=COARSE, origin=batch_shapes.ORIGIN)
    for a, b in pairs:
        assert (rows[a]["neighbours"], rows[b]["neighbours"]) == (str(b), str(a))
        ma, mb = pygamer.read(rows[a]["surface"]), pygamer.read(rows[b]["surface"])
        fa, fb = ma.faces[ma.markers == b], mb.faces[mb.markers == a]
        assert len(fa) == len(fb) > 0
        # The same triangles: the same corner positions (interfaces are frozen during conditioning),
        # and those of label_surfaces on the whole volume, though each object saw only its crop.
        w = whole[a]
        assert np.array_equal(_corners(ma.vertices, fa), _corners(mb.vertices, fb))
        assert np.array_equal(_corners(ma.vertices, fa), _corners(w.vertices, w.faces[w.markers == b]))


def test_voxel_size_and_origin_come_from_the_ome_zarr_metadata(shapes):
    truth, labels, serial, _, _ = shapes
    assert serial["source"]["voxel_size_xyz"] == list(COARSE)
    assert serial["source"]["origin_xyz"] == list(batch_shapes.ORIGIN)
    assert serial["source"]["unit"] == "nanometer"
    rows = _rows(serial)
    size, origin = np.array(COARSE), np.array(batch_shapes.ORIGIN)
    for label in truth:
        z, y, x = np.nonzero(labels == label)
        lo = origin + np.array([x.min(), y.min(), z.min()]) * size
        hi = origin + np.array([x.max(), y.max(), z.max()]) * size
        V = pygamer.read(rows[label]["surface"]).vertices
        # The surface runs between the object's voxel centres and its neighbours': within one voxel.
        assert np.all(V.min(axis=0) >= lo - size) and np.all(V.max(axis=0) <= hi + size), label
        assert rows[label]["bbox_lo"] == f"{x.min()} {y.min()} {z.min()}"


def test_two_workers_give_the_serial_results_object_by_object(shapes):
    _, _, serial, cluster, _ = shapes
    assert cluster["workers"] == 2 and serial["workers"] == 0
    a, b = _rows(serial), _rows(cluster)
    assert sorted(a) == sorted(b)
    for label in a:
        assert {k: v for k, v in a[label].items() if k not in CIRCUMSTANCES} == \
               {k: v for k, v in b[label].items() if k not in CIRCUMSTANCES}, label
        ma, mb = pygamer.read(a[label]["surface"]), pygamer.read(b[label]["surface"])
        assert np.array_equal(ma.vertices, mb.vertices) and np.array_equal(ma.faces, mb.faces)
        assert np.array_equal(ma.markers, mb.markers)
    assert len({r["worker_pid"] for r in b.values()}) == 2      # both workers meshed objects


def test_the_dashboard_link_is_shown_when_the_scheduler_has_a_dashboard(shapes):
    import importlib.util
    messages = shapes[4]
    assert messages[0].startswith("found 8 objects in ")
    assert messages[1] == "8 objects: 0 done before, 8 to mesh, 0 too large"
    links = [m for m in messages if m.startswith("Dask dashboard: http://")]
    # The dashboard needs bokeh (not a dependency of Debian's python3-distributed).
    assert len(links) == (1 if importlib.util.find_spec("bokeh") else 0), messages


def test_the_progress_bar_counts_objects_with_rate_and_time_left(tmp_path, capsys):
    labels = np.zeros((6, 6, 14), dtype=np.uint8)
    labels[1:5, 1:5, 1:5], labels[1:5, 1:5, 8:12] = 1, 2
    np.save(tmp_path / "two.npy", labels)
    batch.run(tmp_path / "two.npy", tmp_path / "out", voxel_size=(1, 1, 1), recipe=RECIPE, workers=0, progress=True)
    err = capsys.readouterr().err
    assert "meshing: 100%" in err and "| 2/2 [" in err and "object/s]" in err, err
