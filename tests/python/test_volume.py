"""pygamer volume bindings: MRC (written with mrcfile), TIFF, npy, raw; surfaces of masks, grey levels, labels."""
import os

import numpy as np
import pytest

import pygamer
from pygamer import _core

DATA = os.environ.get("GAMER_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data"))
MITO = os.path.join(DATA, "volumes", "mitograph")

from test_molecule import check_closed_oriented, options  # noqa: E402


def ball(n=24, r=8.0):
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float32)
    c = (n - 1) / 2
    return np.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2) < r


def test_mrc_voxel_size_origin_and_axes(tmp_path):
    mrcfile = pytest.importorskip("mrcfile")
    data = np.zeros((10, 12, 14), dtype=np.float32)  # (z, y, x)
    data[2:8, 3:9, 4:11] = 1.0
    path = str(tmp_path / "box.mrc")
    with mrcfile.new(path) as m:
        m.set_data(data)
        m.voxel_size = (0.5, 0.75, 2.0)  # x, y, z in A
        m.header.origin = (10.0, -5.0, 3.0)
    v = _core.read_volume(path)
    assert v["data"].shape == (10, 12, 14)
    assert np.array_equal(v["data"], data)
    assert v["spacing"] == pytest.approx((0.5, 0.75, 2.0))
    assert v["origin"] == pytest.approx((10.0, -5.0, 3.0))
    V, F, st = _core.volume_surface(v["data"], v["spacing"], v["origin"], options(_core.VolumeSurfaceOptions, mode="mask"))
    check_closed_oriented(V, F)
    # Vertices at half-voxel offsets from the box's samples, in physical coordinates.
    assert V[:, 0].min() == pytest.approx(10.0 + 0.5 * 3.5)
    assert V[:, 0].max() == pytest.approx(10.0 + 0.5 * 10.5)
    assert V[:, 2].min() == pytest.approx(3.0 + 2.0 * 1.5)
    assert st["inside_voxels"] == data.sum()
    # int16 and a big-endian map too
    path2 = str(tmp_path / "i16.mrc")
    with mrcfile.new(path2) as m:
        m.set_data((data * 300).astype(np.int16))
    assert np.array_equal(_core.read_volume(path2)["data"], data * 300)
    path3 = str(tmp_path / "be.mrc")
    with mrcfile.new(path3) as m:
        m.set_data(data.astype(">f4"))
    assert np.array_equal(_core.read_volume(path3)["data"], data)


def test_npy_and_raw_round_trip(tmp_path):
    a = np.random.default_rng(1).random((5, 6, 7)).astype(np.float32)
    np.save(tmp_path / "a.npy", a)
    assert np.array_equal(_core.read_volume(str(tmp_path / "a.npy"))["data"], a)
    np.save(tmp_path / "f.npy", np.asfortranarray(a.astype(">f8")))
    assert np.allclose(_core.read_volume(str(tmp_path / "f.npy"))["data"], a)
    (tmp_path / "a.raw").write_bytes(b"HEAD" + (a * 1000).astype("<u2").tobytes())
    r = _core.read_raw(str(tmp_path / "a.raw"), (7, 6, 5), dtype="uint16", header_bytes=4, spacing=(1, 2, 3))
    assert np.array_equal(r["data"], (a * 1000).astype(np.uint16).astype(np.float32))
    assert r["spacing"] == (1, 2, 3)


def test_mitochondria_tiff_grey_level():
    tifffile = pytest.importorskip("tifffile")
    path = os.path.join(MITO, "123002002001.tif")
    v = _core.read_volume(path)
    assert np.array_equal(v["data"], tifffile.imread(path).astype(np.float32))
    iso = 90.0
    V, F, st = _core.volume_surface(v["data"], v["spacing"], options=options(_core.VolumeSurfaceOptions, mode="isovalue", isovalue=iso))
    vol = check_closed_oriented(V, F)
    assert st["inside_voxels"] == int((v["data"] >= iso).sum())
    assert vol == pytest.approx(st["voxel_volume"], rel=0.08)


def test_mask_volume_equals_voxel_count_and_smoothing():
    m = ball().astype(np.float32)
    V, F, st = _core.volume_surface(m, (0.5, 0.5, 0.5), options=options(_core.VolumeSurfaceOptions, mode="mask"))
    vol = check_closed_oriented(V, F)
    assert vol == pytest.approx(m.sum() * 0.125, rel=0.03)
    V2, F2, _ = _core.volume_surface(m, (0.5, 0.5, 0.5), options=options(_core.VolumeSurfaceOptions, mode="mask", smooth_sigma=0.5))
    # Smoothing shrinks a ball of radius R by about sigma^2 / R (0.06 here): 3 x 0.06 / 4 = 5 % volume.
    v2 = check_closed_oriented(V2, F2)
    assert 0.90 * vol < v2 < vol
    with pytest.raises(ValueError, match="mode must be"):
        options(_core.VolumeSurfaceOptions, mode="labels")
    with pytest.raises(ValueError, match=r"3D array indexed \[z, y, x\]"):
        _core.volume_surface(m[0])


def test_touching_labels_share_interface():
    lab = np.zeros((12, 12, 16), dtype=np.float32)
    lab[2:10, 2:10, 2:8] = 1
    lab[2:10, 2:10, 8:14] = 2
    V, F, pairs, labels, st = _core.volume_label_surfaces(lab)
    assert labels == [1, 2]
    assert pairs.shape == (len(F), 2) and np.all(pairs[:, 0] > pairs[:, 1])
    shared = np.where((pairs[:, 0] == 2) & (pairs[:, 1] == 1))[0]
    assert len(shared) > 0
    surfaces = {}
    for label in labels:
        LV, LF, LM = _core.label_surface(V, F, pairs, label)
        surfaces[label] = (LV, LF, LM)
        check_closed_oriented(LV, LF)
    # The 1|2 interface: the same triangles (by positions) in both labels, opposite orientation.
    def tris(LV, LF, LM, other, flip):
        out = set()
        for f in LF[LM == other]:
            f = f[[0, 2, 1]] if flip else f
            pts = [tuple(LV[i]) for i in f]
            k = pts.index(min(pts))
            out.add(tuple(pts[k:] + pts[:k]))
        return out
    assert tris(*surfaces[1], 2, False) == tris(*surfaces[2], 1, True)


def test_volume_errors():
    with pytest.raises(pygamer.FileError, match="unknown volume file extension"):
        _core.read_volume("x.vtk")
    with pytest.raises(OSError):
        _core.read_volume("/nonexistent/x.mrc")
