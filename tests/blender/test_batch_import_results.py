"""File > Import > GAMer Batch Results (import_scene.gamer_batch_results) on a real pygamer.batch run:
all objects, the largest, a volume range, the errors; expected objects from the label volume."""
import os
import sys

import bmesh
import bpy
import numpy as np
import pytest

from blendgamer import _pygamer

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import batch_shapes  # noqa: E402

VOXEL = (10.0, 10.0, 12.0)
# The tori fail (a step of the tests' own refuses them), so the run has an error row.
RECIPE = [{"step": "python", "function": "batch_steps:refuse_tori"}, {"step": "normal_smooth"}]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """An ellipsoid (1), a torus (2, refused) and a touching pair (3, 4), meshed serially."""
    root = tmp_path_factory.mktemp("batch")
    labels, truth = batch_shapes.make_volume((1, 1, 3), seed=7, voxel_size=VOXEL)
    np.save(root / "cell.npy", labels)
    _pygamer.load()                 # pygamer as the add-on finds it
    from pygamer import batch
    summary = batch.run(root / "cell.npy", root / "out", voxel_size=VOXEL, origin=batch_shapes.ORIGIN,
                        recipe=RECIPE, workers=0)
    assert (summary["ok"], summary["error"]) == (3, 1)
    return str(root / "out" / "manifest.csv"), labels, truth


def _import(manifest, **options):
    assert bpy.ops.import_scene.gamer_batch_results(filepath=manifest, **options) == {'FINISHED'}
    return bpy.data.collections["Batch out"].objects


def _clear():
    """Remove the imported objects and their collection (a second import reuses the names)."""
    collection = bpy.data.collections["Batch out"]
    for obj in list(collection.objects):
        bpy.data.objects.remove(obj)
    bpy.data.collections.remove(collection)


def _volume(obj):
    bm = bmesh.new()
    bm.from_mesh(obj.data)
    v = bm.calc_volume(signed=True)
    bm.free()
    return v


def test_all_objects_come_in_with_their_boundaries(run):
    manifest, _, truth = run
    objects = _import(manifest)
    assert sorted(o.name for o in objects) == ["label_1", "label_3", "label_4"]
    pair = bpy.data.objects["label_3"]
    # The pair's shared interface is marked with the other label: a boundary of its own.
    assert [b.marker for b in pair.gamer.boundaries] == [4]
    assert pair["gamer_batch_label"] == 3 and pair["gamer_batch_status"] == "ok"
    for o in objects:
        assert _volume(o) == pytest.approx(truth[o["gamer_batch_label"]]["volume"], rel=0.05)


def test_the_largest_and_a_volume_range(run):
    manifest, _, _ = run
    everything = {o.name: _volume(o) for o in _import(manifest)}
    _clear()
    largest = max(everything, key=everything.get)
    assert [o.name for o in _import(manifest, subset='LARGEST', count=1)] == [largest]
    _clear()
    v = everything["label_1"]
    assert [o.name for o in _import(manifest, subset='VOLUME', volume_min=0.999 * v, volume_max=1.001 * v)] == \
        ["label_1"]


def test_errors_only_are_boxes_over_the_failed_objects(run):
    manifest, labels, _ = run
    box, = _import(manifest, subset='ERRORS')
    assert box.name == "label_2 (error)" and box.type == 'EMPTY'
    assert box["gamer_batch_message"] == "conditioning: ValueError: step 1 (python): this test refuses tori"
    z, y, x = np.nonzero(labels == 2)
    size, origin = np.array(VOXEL), np.array(batch_shapes.ORIGIN)
    lo = origin + (np.array([x.min(), y.min(), z.min()]) - 0.5) * size
    hi = origin + (np.array([x.max(), y.max(), z.max()]) + 0.5) * size
    assert np.allclose(box.location, (lo + hi) / 2) and np.allclose(box.scale, (hi - lo) / 2)


def test_a_missing_manifest_is_an_error_and_adds_nothing(tmp_path):
    before = set(bpy.data.objects.keys())
    with pytest.raises(RuntimeError, match="Import batch results: .*nope.csv"):
        bpy.ops.import_scene.gamer_batch_results(filepath=str(tmp_path / "nope.csv"))
    assert set(bpy.data.objects.keys()) == before and "Batch " + tmp_path.name not in bpy.data.collections
