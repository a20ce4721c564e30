"""pygamer.batch's other inputs: the MitoGraph segmentations as a label TIFF, the CRU organelles as a
folder of meshes, N5 and NPY giving the OME-Zarr's objects, label subsets and too-large objects."""
import json

import numpy as np
import pytest

import pygamer
from pygamer import batch

import batch_shapes

LIGHT = [{"step": "smooth_surface", "iterations": 2}, {"step": "normal_smooth"}]
COARSE = (10.0, 10.0, 12.0)
# Columns that depend on where the files went, when and by which process.
CIRCUMSTANCES = ("seconds", "worker_pid", "surface", "report")


def _mitograph_labels(path):
    """The binary segmentation of a MitoGraph STRUCTURED_POINTS file, its connected components
    labelled 1..n (scipy.ndimage.label, faces-connected), as a (z, y, x) uint16 array."""
    from scipy import ndimage
    text = path.read_text()
    dims = [int(v) for v in text.split("DIMENSIONS")[1].split("\n")[0].split()]
    values = np.array(text.split("COLOR_SCALARS scalars 1")[1].split(), dtype=float)
    mask = values.reshape(dims[::-1]) > 0.5
    labels, n = ndimage.label(mask)
    return labels.astype(np.uint16), n


def test_mitograph_segmentation_as_a_label_tiff(data_dir, tmp_path):
    import tifffile
    labels, n = _mitograph_labels(data_dir / "volumes/mitograph/020714_1_61_binary.vtk")
    # The README: 6,563 voxels are 1; MitoGraph's surface has 3 components.
    assert np.count_nonzero(labels) == 6563 and n >= 3
    tifffile.imwrite(tmp_path / "mito.tif", labels, imagej=True)
    s = batch.run(tmp_path / "mito.tif", tmp_path / "out", voxel_size=(1, 1, 1), recipe=LIGHT, workers=0)
    rows = batch.read_manifest(s["manifest"])
    assert len(rows) == n and all(r["status"] == "ok" and r["solid"] for r in rows), rows
    assert sum(r["voxels"] for r in rows) == 6563
    big = [r for r in rows if r["voxels"] >= 500]
    assert big
    for r in big:       # mask contours enclose the voxel count within 3 % (molecules-and-volumes.md)
        assert r["volume"] == pytest.approx(r["voxels"], rel=0.03), r["label"]


def test_cru_organelles_as_a_folder_of_meshes(data_dir, tmp_path):
    cru = pygamer.read(data_dir / "cell_meshes/cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj")
    folder = tmp_path / "organelles"
    folder.mkdir()
    for i, part in enumerate(pygamer.split_components(cru)):
        part.write(str(folder / f"organelle_{i}.off"))
    s = batch.run(folder, tmp_path / "out", recipe=LIGHT, workers=0)
    rows = batch.read_manifest(s["manifest"])
    # The README: 4 components, Euler characteristic -4 (so the genera add up to 6), volume 2.646e7.
    assert [r["name"] for r in rows] == [f"organelle_{i}" for i in range(4)]
    assert all(r["status"] == "ok" and r["components"] == 1 and r["solid"] for r in rows), rows
    assert sum(r["genus"] for r in rows) == 6
    assert sum(r["volume"] for r in rows) == pytest.approx(2.646e7, rel=0.01)
    assert s["source"] == {"kind": "meshes", "path": str(folder), "files": 4, "unit": None}


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """4 labels (an ellipsoid, a torus, a touching pair) at coarse voxels, and their OME-Zarr run."""
    root = tmp_path_factory.mktemp("inputs")
    labels, truth = batch_shapes.make_volume((1, 1, 3), seed=7, voxel_size=COARSE)
    zarr_path = batch_shapes.write_ome_zarr(root / "cell.zarr", labels, voxel_size=COARSE)
    return root, labels, batch.run(zarr_path, root / "zarr_out", recipe=LIGHT, workers=0)


def _figures(summary):
    return [{k: v for k, v in r.items() if k not in CIRCUMSTANCES} for r in batch.read_manifest(summary["manifest"])]


def test_n5_and_npy_give_the_ome_zarr_objects(small):
    import zarr
    root, labels, reference = small
    n5 = zarr.open_group(zarr.N5Store(str(root / "cell.n5")), mode="w")
    n5.create_dataset("labels", data=labels, chunks=(16, 16, 16))
    n5["labels"].attrs["pixelResolution"] = {"dimensions": list(COARSE), "unit": "nm"}
    np.save(root / "cell.npy", labels)
    from_n5 = batch.run(root / "cell.n5", root / "n5_out", dataset="labels", origin=batch_shapes.ORIGIN,
                        recipe=LIGHT, workers=0)
    from_npy = batch.run(root / "cell.npy", root / "npy_out", voxel_size=COARSE, origin=batch_shapes.ORIGIN,
                         recipe=LIGHT, workers=0)
    assert from_n5["source"]["voxel_size_xyz"] == list(COARSE) and from_n5["source"]["unit"] == "nm"
    assert from_n5["source"]["format"] == "n5"
    assert _figures(from_n5) == _figures(reference) == _figures(from_npy)
    assert reference["ok"] == 4


def test_labels_subset_and_objects_too_large_to_mesh(small, tmp_path):
    root, labels, _ = small
    s = batch.run(root / "cell.zarr", tmp_path / "some", labels=[2, 4], recipe=LIGHT, workers=0)
    assert [r["label"] for r in batch.read_manifest(s["manifest"])] == [2, 4]
    s = batch.run(root / "cell.zarr", tmp_path / "refused", max_crop_voxels=1000, recipe=LIGHT, workers=0)
    rows = batch.read_manifest(s["manifest"])
    assert s["skipped"] == 4 and s["meshed"] == 0
    z, y, x = np.nonzero(labels == 1)
    crop = (z.max() - z.min() + 3) * (y.max() - y.min() + 3) * (x.max() - x.min() + 3)
    assert rows[0]["message"] == (f"too large: its crop of {crop:,} voxels is above max_crop_voxels 1,000 "
                                  "(the per-object memory bound); mesh it from a coarser level of the volume "
                                  "(dataset=) or raise the bound (max_crop_voxels=, with more memory_limit=): "
                                  "docs/batch.md says why such objects are not split")


def test_tetrahedralized_objects_keep_their_labels_as_markers(small, tmp_path):
    root, _, _ = small
    s = batch.run(root / "cell.zarr", tmp_path / "tets", labels=[3, 4], recipe=LIGHT, workers=0,
                  tetrahedralize=True, tet_formats=("vtu",))
    rows = batch.read_manifest(s["manifest"])
    import meshio
    for r in rows:
        assert r["status"] == "ok" and r["tets"] > 0, r
        m = meshio.read(r["tet_files"].split()[0])
        cells = np.concatenate([d for d in m.cell_data[next(iter(m.cell_data))]])
        assert set(np.unique(cells)) == {r["label"]}


def test_tetrahedralized_objects_with_their_curvature(small, tmp_path):
    root, _, _ = small
    s = batch.run(root / "cell.zarr", tmp_path / "tets", labels=[3], recipe=LIGHT, workers=0,
                  tetrahedralize=True, tet_formats=("xdmf", "dolfin_xml"), tet_curvature="jet")
    [r] = batch.read_manifest(s["manifest"])
    assert r["status"] == "ok", r
    files = r["tet_files"].split()
    stem = files[0][:-len(".xdmf")]
    assert files == [stem + ".xdmf", stem + ".h5", stem + "_curvature.xdmf", stem + ".xml", stem + "_curvature.xml"]
    import meshio
    m = meshio.read(stem + "_curvature.xdmf")
    surface = pygamer.read(r["surface"])           # the conditioned surface the tets were made from
    expected = pygamer.curvature(surface, "jet")["mean"]
    at = {tuple(p): i for i, p in enumerate(m.points.tolist())}
    rows = [at.get(tuple(p)) for p in surface.vertices.tolist()]
    assert None not in rows                        # every surface vertex is a tet vertex
    np.testing.assert_allclose(m.point_data["curvature"][rows], expected, rtol=1e-12, atol=1e-12)
    inside = np.setdiff1d(np.arange(len(m.points)), rows)
    assert inside.size and (m.point_data["curvature"][inside] == 0).all()


def test_tet_curvature_is_checked_before_any_object(small, tmp_path):
    root, _, _ = small
    with pytest.raises(ValueError, match="tet_curvature must be 'mdsb' or 'jet', got 'median'"):
        batch.run(root / "cell.zarr", tmp_path / "a", tetrahedralize=True, tet_curvature="median", workers=0)
    with pytest.raises(ValueError, match="tet_curvature needs keep_input_surface"):
        batch.run(root / "cell.zarr", tmp_path / "b", tetrahedralize=True, tet_curvature="mdsb", workers=0,
                  tet_options={"keep_input_surface": False})
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()


def test_the_command_line_size_field_refines_the_tetrahedra(tmp_path):
    # A 6-voxel cube of side 6: the field's cap of 0.5 refines it beyond TetGen's own mesh.
    labels = np.zeros((10, 10, 10), dtype=np.uint8)
    labels[2:8, 2:8, 2:8] = 1
    np.save(tmp_path / "cube.npy", labels)
    common = [str(tmp_path / "cube.npy"), "--voxel-size", "1", "1", "1", "--workers", "0", "--tetrahedralize",
              "--no-progress", "--recipe", str(_recipe(tmp_path))]
    assert batch.main(common[:1] + [str(tmp_path / "plain")] + common[1:]) == 0
    assert batch.main(common[:1] + [str(tmp_path / "field")] + common[1:] +
                      ["--size-gradation", "1.3", "--max-size", "0.5"]) == 0
    plain, = batch.read_manifest(tmp_path / "plain" / "manifest.csv")
    field, = batch.read_manifest(tmp_path / "field" / "manifest.csv")
    assert plain["status"] == field["status"] == "ok"
    assert field["tets"] > 2 * plain["tets"]
    tet = json.loads((tmp_path / "field" / "run.json").read_text())["tetrahedralize"]
    assert tet["options"] == {"size_field": {"surface_size": None, "gradation": 1.3, "max_size": 0.5}}


def _recipe(tmp_path):
    path = tmp_path / "recipe.json"
    path.write_text(json.dumps(LIGHT))
    return path


def test_a_coarser_multiscale_level_brings_its_own_voxel_size(small, tmp_path):
    """--dataset 1 names the pyramid's second level: its scale (twice level 0's) and translation come
    from that level's coordinateTransformations, so the objects keep their size in nm."""
    import zarr
    _, labels, _ = small
    path = batch_shapes.write_ome_zarr(tmp_path / "pyramid.zarr", labels, voxel_size=COARSE)
    root = zarr.open_group(str(path), mode="a")
    root.create_dataset("1", data=labels[::2, ::2, ::2], chunks=(16, 32, 32))
    # Every second voxel centre of level 0, from the same first one: the same origin, twice the size.
    multiscales = root.attrs["multiscales"]
    multiscales[0]["datasets"].append({"path": "1", "coordinateTransformations": [
        {"type": "scale", "scale": [2 * COARSE[2], 2 * COARSE[1], 2 * COARSE[0]]},
        {"type": "translation", "translation": list(batch_shapes.ORIGIN[::-1])}]})
    root.attrs["multiscales"] = multiscales
    _, truth = batch_shapes.make_volume((1, 1, 3), seed=7, voxel_size=COARSE)
    s = batch.run(path, tmp_path / "out", dataset="1", recipe=LIGHT, workers=0)
    assert s["source"]["voxel_size_xyz"] == [2 * v for v in COARSE]
    assert s["source"]["origin_xyz"] == list(batch_shapes.ORIGIN) and s["source"]["unit"] == "nanometer"
    rows = batch.read_manifest(s["manifest"])
    assert [r["status"] for r in rows] == ["ok"] * 4
    for r in rows:      # 4-6 voxels across at this level: within 15 % of the analytic volume
        assert r["volume"] == pytest.approx(truth[r["label"]]["volume"], rel=0.15), r["label"]
    explicit = batch.run(path, tmp_path / "given", dataset="1", voxel_size=(1, 1, 1), recipe=LIGHT, workers=0)
    assert explicit["source"]["voxel_size_xyz"] == [1.0, 1.0, 1.0]    # an option overrides the file
