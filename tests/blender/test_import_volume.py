"""File > Import > Volume as GAMer surface (import_scene.gamer_volume) in headless Blender."""
import os

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer
from helpers import check_closed_oriented, np_markers, scene_snapshot

STACK = "123002002001.tif"       # 115 x 157 x 33, 8-bit ImageJ stack


def _stack(data_dir):
    return os.path.join(data_dir, "volumes", "mitograph", STACK)


def test_tiff_stack_threshold_volume_matches_voxels(data_dir):
    path = _stack(data_dir)
    assert bpy.ops.import_scene.gamer_volume(filepath=path, mode='THRESHOLD', isovalue=90) \
        == {'FINISHED'}
    obj = bpy.context.active_object
    assert obj.name == "123002002001"
    arrays, vol = check_closed_oriented(obj)
    pygamer = _pygamer.load()
    mesh, stats = pygamer.volume_surface(path, "threshold", isovalue=90)
    assert (len(obj.data.vertices), len(obj.data.polygons)) == (mesh.n_vertices, mesh.n_faces)
    # Independent: count the voxels at or above the threshold in the image itself.
    v = pygamer.read_volume(path)
    n = int((v["data"] >= 90).sum())
    assert n > 1000
    assert vol == pytest.approx(n * float(np.prod(v["spacing"])), rel=0.03)


def test_grey_level_with_smoothing_and_voxel_override(data_dir):
    path = _stack(data_dir)
    opts = dict(mode='ISOVALUE', isovalue=90, smooth_sigma=0.15, override_voxel_size=True,
                voxel_size=(0.1, 0.1, 0.3), override_origin=True, origin=(5.0, 0.0, -1.0))
    assert bpy.ops.import_scene.gamer_volume(filepath=path, **opts) == {'FINISHED'}
    obj = bpy.context.active_object
    arrays, vol = check_closed_oriented(obj)
    mesh, stats = _pygamer.load().volume_surface(path, "isovalue", isovalue=90,
                                                 smooth_sigma=0.15, spacing=(0.1, 0.1, 0.3),
                                                 origin=(5.0, 0.0, -1.0))
    assert (len(obj.data.vertices), len(obj.data.polygons)) == (mesh.n_vertices, mesh.n_faces)
    assert stats["spacing"] == pytest.approx((0.1, 0.1, 0.3))
    # The override puts the first sample at the origin: nothing below it minus a voxel.
    assert np.all(arrays.vertices.min(0) >= np.array([5.0, 0.0, -1.0]) - [0.1, 0.1, 0.3])


def test_labels_give_one_object_per_label_with_shared_interface(tmp_path):
    lab = np.zeros((10, 10, 14), dtype=np.uint8)
    lab[2:8, 2:8, 2:7] = 1
    lab[2:8, 2:8, 7:12] = 2
    path = tmp_path / "cells.npy"
    np.save(path, lab)
    assert bpy.ops.import_scene.gamer_volume(filepath=str(path), mode='LABELS') == {'FINISHED'}
    a, b = bpy.data.objects["cells_label1"], bpy.data.objects["cells_label2"]
    assert a.select_get() and b.select_get()
    for obj, label in ((a, 1), (b, 2)):
        _, vol = check_closed_oriented(obj)
        assert vol == pytest.approx(int((lab == label).sum()), rel=0.05)
    # Markers: the label on the other side; the shared interface has equal face counts.
    ma, mb = np_markers(a), np_markers(b)
    assert set(np.unique(ma)) == {0, 2} and set(np.unique(mb)) == {0, 1}
    assert (ma == 2).sum() == (mb == 1).sum() > 0


def test_malformed_volume_is_an_error_and_adds_nothing(tmp_path):
    bad = tmp_path / "cut.tif"
    bad.write_bytes(b"II*\x00" + b"\x00" * 5)
    before = scene_snapshot()
    with pytest.raises(RuntimeError, match=r"Import volume: .*cut\.tif"):
        bpy.ops.import_scene.gamer_volume(filepath=str(bad))
    empty = tmp_path / "empty.npy"
    np.save(empty, np.zeros((4, 4, 4), dtype=np.float32))
    with pytest.raises(RuntimeError, match="no voxel is inside"):
        bpy.ops.import_scene.gamer_volume(filepath=str(empty), mode='MASK')
    with pytest.raises(RuntimeError, match="labels must be integers"):
        bpy.ops.import_scene.gamer_volume(filepath=str(empty), mode='LABELS', labels="1 x")
    assert scene_snapshot() == before
