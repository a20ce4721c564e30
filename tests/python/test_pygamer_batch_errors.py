"""Every way pygamer.batch refuses to start says what is wrong and where: the input, the voxel size,
the recipe (file, step, option), the output folder, the labels; the command exits 2 with the message."""
import json
import subprocess
import sys

import numpy as np
import pytest

from pygamer import batch
from pygamer.batch import BatchError, RecipeError, SourceError

LIGHT = [{"step": "normal_smooth", "iterations": 1}]


@pytest.fixture
def npy(tmp_path):
    labels = np.zeros((8, 8, 8), dtype=np.uint8)
    labels[2:6, 2:6, 2:6] = 1
    np.save(tmp_path / "cube.npy", labels)
    return tmp_path / "cube.npy"


def _zarr_array(path, data):
    import zarr
    zarr.save_array(str(path), data, chunks=(4,) * data.ndim)
    return path


def test_a_missing_input_is_named(tmp_path):
    with pytest.raises(SourceError, match=f"^{tmp_path / 'nope.zarr'}: no such file or folder$"):
        batch.run(tmp_path / "nope.zarr", tmp_path / "out")


def test_inputs_that_are_not_label_volumes(tmp_path):
    (tmp_path / "notes.txt").write_text("labels?")
    with pytest.raises(SourceError, match=r"notes.txt: not a label volume \(OME-Zarr/zarr/N5 folder"):
        batch.run(tmp_path / "notes.txt", tmp_path / "out")
    (tmp_path / "empty").mkdir()
    with pytest.raises(SourceError, match="empty: neither a zarr/N5 container nor a folder of surface meshes"):
        batch.run(tmp_path / "empty", tmp_path / "out")
    grey = _zarr_array(tmp_path / "grey.zarr", np.zeros((4, 4, 4), dtype=np.float32))
    with pytest.raises(SourceError, match=r"grey.zarr: array of float32 is not a label image \(labels are integers\)"):
        batch.run(grey, tmp_path / "out", voxel_size=(1, 1, 1))
    flat = _zarr_array(tmp_path / "flat.zarr", np.zeros((4, 4), dtype=np.uint8))
    with pytest.raises(SourceError, match=r"flat.zarr: array of shape \(4, 4\) is not a 3-D label image"):
        batch.run(flat, tmp_path / "out", voxel_size=(1, 1, 1))


def test_a_missing_voxel_size_is_asked_for(tmp_path, npy):
    with pytest.raises(SourceError, match=r"cube.npy: missing voxel size: .npy files carry none; "
                                          r"give voxel_size=\(x, y, z\) \(--voxel-size X Y Z\)"):
        batch.run(npy, tmp_path / "out")
    plain = _zarr_array(tmp_path / "plain.zarr", np.load(npy))
    with pytest.raises(SourceError, match="plain.zarr: missing voxel size: the array has no OME-Zarr or N5"):
        batch.run(plain, tmp_path / "out")
    with pytest.raises(SourceError, match=r"cube.npy: voxel size needs 3 values \(x, y, z\), got \[1, 2\]"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 2))
    with pytest.raises(SourceError, match=r"cube.npy: voxel size must be positive \(x, y, z\), got \[1.0, 0.0, 1.0\]"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 0, 1))


def test_ome_zarr_axes_that_are_not_z_y_x(tmp_path):
    import zarr
    g = zarr.open_group(str(tmp_path / "img.zarr"), mode="w")
    g.create_dataset("0", data=np.zeros((4, 4, 4), dtype=np.uint8))
    g.attrs["multiscales"] = [{"axes": [{"name": n} for n in "xyz"], "datasets": [{"path": "0"}]}]
    with pytest.raises(SourceError, match=r"img.zarr: OME-Zarr axes \['x', 'y', 'z'\] do not end in z, y, x"):
        batch.run(tmp_path / "img.zarr", tmp_path / "out")


def test_recipe_errors_name_the_file_and_the_step(tmp_path, npy):
    with pytest.raises(RecipeError, match=r"^recipe: step 2: unknown step 'smoth' \(known: smooth_surface, "):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=[{"step": "normal_smooth"}, {"step": "smoth"}])
    bad_option = tmp_path / "option.json"
    bad_option.write_text(json.dumps([{"step": "coarsen_dense", "rat": 2}]))
    with pytest.raises(RecipeError, match=r"option.json: step 1 \(coarsen_dense\): .*unexpected keyword argument 'rat'"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=bad_option)
    bad_value = tmp_path / "value.yaml"
    bad_value.write_text("- step: smooth_surface\n  iterations: -1\n")
    with pytest.raises(RecipeError, match=r"value.yaml: step 1 \(smooth_surface\): smooth_surface: iterations must be >= 0, got -1"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=bad_value)
    broken = tmp_path / "broken.json"
    broken.write_text('[{"step": "normal_smooth"},\n {"step": ]')
    with pytest.raises(RecipeError, match=r"broken.json:2: not valid JSON"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=broken)
    with pytest.raises(RecipeError, match=r"absent.json: recipe file not found"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=tmp_path / "absent.json")
    with pytest.raises(RecipeError, match=r"recipe: step 1 \(python\): cannot load function 'no_such_module:f'"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=[{"step": "python", "function": "no_such_module:f"}])
    with pytest.raises(RecipeError, match=r"recipe: a recipe is a list of steps, got dict"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe={"step": "normal_smooth"})
    assert not (tmp_path / "out").exists()      # nothing was started


def test_an_output_folder_of_another_run_and_unknown_labels_are_refused(tmp_path, npy):
    batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=LIGHT, workers=0)
    with pytest.raises(BatchError, match=r"out: holds the results of a run with other recipe; resume only with "
                                         r"the same input and recipe, or use a new output folder"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=[{"step": "normal_smooth"}], workers=0)
    with pytest.raises(BatchError, match=r"cube.npy: no object with label 7 \(labels: 1..1\)"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=LIGHT, workers=0, labels=[7])
    with pytest.raises(BatchError, match="workers must be >= 1 with a scheduler, or >= 0 without; got -1"):
        batch.run(npy, tmp_path / "other", voxel_size=(1, 1, 1), recipe=LIGHT, workers=-1)


def test_the_command_exits_2_with_the_message_and_no_traceback(tmp_path, npy):
    r = subprocess.run([sys.executable, "-m", "pygamer.batch", str(npy), str(tmp_path / "out")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.strip() == (f"pygamer.batch: error: {npy}: missing voxel size: .npy files carry none; "
                                "give voxel_size=(x, y, z) (--voxel-size X Y Z)")
    ok = subprocess.run([sys.executable, "-m", "pygamer.batch", str(npy), str(tmp_path / "out"), "--voxel-size",
                         "1", "1", "1", "--workers", "0"], capture_output=True, text=True, timeout=300)
    assert ok.returncode == 0, ok.stderr
    assert ok.stdout.startswith("pygamer.batch: 1 ok, 0 errors, 0 skipped of 1 objects (1 meshed now in ")


def test_a_bad_tetrahedralize_option_stops_the_run_before_the_first_object(tmp_path, npy):
    with pytest.raises(ValueError, match=r"tetrahedralize: size_field.gradation must be a number >= 1, got 0.5"):
        batch.run(npy, tmp_path / "out", voxel_size=(1, 1, 1), recipe=LIGHT, workers=0, tetrahedralize=True,
                  tet_options={"size_field": {"gradation": 0.5}})
    assert not (tmp_path / "out").exists()
    r = subprocess.run([sys.executable, "-m", "pygamer.batch", str(npy), str(tmp_path / "out"), "--voxel-size",
                        "1", "1", "1", "--workers", "0", "--tetrahedralize", "--max-size", "2"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.strip() == ("pygamer.batch: error: --surface-size and --max-size belong to the size field: "
                                "give --size-gradation too")


def test_selecting_rows_refuses_an_empty_range_and_a_negative_count():
    rows = [{"label": 1, "status": "ok", "volume": 2.0}, {"label": 2, "status": "error", "volume": None},
            {"label": 3, "status": "ok", "volume": 5.0}]
    assert [r["label"] for r in batch.select_rows(rows, largest=1)] == [3]
    assert [r["label"] for r in batch.select_rows(rows, volume_range=(1, 3))] == [1]
    assert [r["label"] for r in batch.select_rows(rows, errors_only=True)] == [2]
    with pytest.raises(ValueError, match=r"volume range 3..1 is empty \(minimum above maximum\)"):
        batch.select_rows(rows, volume_range=(3, 1))
    with pytest.raises(ValueError, match="the number of largest objects must be >= 0, got -1"):
        batch.select_rows(rows, largest=-1)
