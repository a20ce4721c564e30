"""pygamer.batch's fault tolerance on real Dask clusters and real processes: a worker killed mid-run,
a segmentation fault in one kind of object, an interrupted run resumed, failed objects retried
only when asked."""
import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import pytest

from pygamer import batch

import batch_shapes

# Coarse voxels: small objects (a few thousand faces), so these runs are quick.
COARSE = (10.0, 10.0, 12.0)
RECIPE = [{"step": "smooth_surface", "iterations": 2}, {"step": "normal_smooth"}]


@pytest.fixture(scope="module")
def volume(tmp_path_factory):
    """8 labels (2 ellipsoids, 2 tori, 2 touching pairs) in an OME-Zarr; returns (path, truth)."""
    root = tmp_path_factory.mktemp("faults")
    labels, truth = batch_shapes.make_volume((1, 2, 3), seed=5, voxel_size=COARSE)
    return batch_shapes.write_ome_zarr(root / "cell.zarr", labels, voxel_size=COARSE), truth


def _results(out):
    return sorted((out / "objects").glob("*.result.json"))


def _wait_for(condition, what, timeout=300):
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            pytest.fail(f"timed out waiting for {what}")
        time.sleep(0.1)


def test_killing_a_worker_mid_run_loses_no_object(volume, tmp_path):
    from distributed import Client, LocalCluster
    path, truth = volume
    out = tmp_path / "out"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        pids = list(client.run(os.getpid).values())
        done = []
        run = threading.Thread(target=lambda: done.append(
            batch.run(path, out, recipe=RECIPE, scheduler=cluster.scheduler_address)))
        run.start()
        _wait_for(lambda: _results(out), "the first object")
        os.kill(pids[0], signal.SIGKILL)
        run.join(timeout=600)
    summary = done[0]
    rows = batch.read_manifest(summary["manifest"])
    assert [r["label"] for r in rows] == sorted(truth)
    assert all(r["status"] == "ok" for r in rows), [r["message"] for r in rows if r["status"] != "ok"]
    assert summary["ok"] == len(truth)


def _tori_rows(summary, truth):
    """The rows of the two tori, once every other object is found ok."""
    rows = {r["label"]: r for r in batch.read_manifest(summary["manifest"])}
    tori = sorted(k for k, t in truth.items() if t["kind"] == "torus")
    assert len(tori) == 2 and sorted(rows) == sorted(truth)
    assert [r["status"] for k, r in rows.items() if k not in tori] == ["ok"] * (len(truth) - 2)
    assert summary["error"] == 2 and summary["ok"] == len(truth) - 2
    return [rows[k] for k in tori]


def test_a_segfault_in_some_objects_is_their_error_row_and_the_rest_finish(volume, tmp_path):
    path, truth = volume
    recipe = [{"step": "python", "function": "batch_steps:segfault_on_tori"}] + RECIPE
    summary = batch.run(path, tmp_path / "out", recipe=recipe, workers=2, crash_retries=1)
    for r in _tori_rows(summary, truth):
        assert r["status"] == "error" and r["attempts"] == 2, r
        assert r["message"].startswith("the worker process died 2 times while meshing this object "
                                       "(a crash in compiled code, such as a segmentation fault"), r
        assert "KilledWorker" in r["message"]


def test_workers_slow_to_restart_are_waited_for(volume, tmp_path):
    """Dask's cluster closes a nanny for good when its worker is not back lost-worker-timeout after a
    death; under heavy load a restart outlasts the default 15 s, and the run lost both workers and
    recorded healthy objects as errors. Here every worker start takes 4 s against a 1-s timeout."""
    import dask
    path, truth = volume
    preload = str(pathlib.Path(__file__).with_name("slow_worker_start.py"))
    recipe = [{"step": "python", "function": "batch_steps:segfault_on_tori"}] + RECIPE
    with dask.config.set({"distributed.deploy.lost-worker-timeout": "1s", "distributed.worker.preload": [preload]}):
        summary = batch.run(path, tmp_path / "out", recipe=recipe, workers=2, crash_retries=0,
                            workerless_timeout=60)
    for r in _tori_rows(summary, truth):
        assert r["status"] == "error" and r["message"].startswith("the worker process died once"), r


def _cli(*args):
    return subprocess.Popen([sys.executable, "-m", "pygamer.batch", *map(str, args), "--no-progress"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_an_interrupted_run_restarted_meshes_only_the_rest(volume, tmp_path):
    path, truth = volume
    out = tmp_path / "out"
    recipe = tmp_path / "recipe.json"
    recipe.write_text('[{"step": "smooth_surface", "iterations": 2}, {"step": "normal_smooth"}]')
    first = _cli(path, out, "--recipe", recipe, "--workers", "1")
    _wait_for(lambda: len(_results(out)) >= len(truth) // 2, "half of the objects")
    first.send_signal(signal.SIGINT)
    _, err = first.communicate(timeout=300)
    assert first.returncode == 130, err
    assert "interrupted after" in err and "run again with the same output folder" in err
    before = {p.name: p.stat().st_mtime_ns for p in _results(out)}
    assert 0 < len(before) < len(truth), "the run finished before it could be interrupted"
    second = _cli(path, out, "--recipe", recipe, "--workers", "1")
    _, err = second.communicate(timeout=600)
    assert second.returncode == 0, err
    summary = batch.read_manifest(out / "manifest.csv")
    assert [r["label"] for r in summary] == sorted(truth) and all(r["status"] == "ok" for r in summary)
    s = json.loads((out / "summary.json").read_text())
    assert (s["resumed"], s["meshed"]) == (len(before), len(truth) - len(before))
    # The objects of the first run were not meshed again.
    assert {p.name: p.stat().st_mtime_ns for p in _results(out) if p.name in before} == before


def test_failed_objects_are_meshed_again_only_when_asked(volume, tmp_path):
    path, truth = volume
    recipe = [{"step": "python", "function": "batch_steps:refuse_tori"}] + RECIPE
    first = batch.run(path, tmp_path / "out", recipe=recipe, workers=0)
    rows = [r for r in batch.read_manifest(first["manifest"]) if r["status"] == "error"]
    assert [truth[r["label"]]["kind"] for r in rows] == ["torus", "torus"]
    assert rows[0]["message"] == "conditioning: ValueError: step 1 (python): this test refuses tori"
    again = batch.run(path, tmp_path / "out", recipe=recipe, workers=0)
    assert (again["meshed"], again["resumed"], again["error"]) == (0, len(truth), 2)
    retried = batch.run(path, tmp_path / "out", recipe=recipe, workers=0, retry_failed=True)
    assert (retried["meshed"], retried["resumed"], retried["error"]) == (2, len(truth) - 2, 2)


def test_an_object_over_the_memory_limit_is_an_error_naming_memory_and_the_rest_finish(volume, tmp_path):
    path, truth = volume
    recipe = [{"step": "python", "function": "batch_steps:eat_memory_on_tori"}] + RECIPE
    # No retry: the nanny's first restart of a torus's worker ends the torus.
    summary = batch.run(path, tmp_path / "out", recipe=recipe, workers=2, memory_limit="1GiB", crash_retries=0)
    for r in _tori_rows(summary, truth):
        assert r["status"] == "error" and r["attempts"] == 1, r
        assert r["message"].startswith("the worker process died once while meshing this object (its nanny "
                                       "restarted it for going over its memory limit of 1GiB: Worker tcp://"), r
        assert "exceeded 95% memory budget" in r["message"] and "--memory-limit" in r["message"], r


def test_a_cluster_without_workers_ends_the_run_with_every_object_an_error_row(volume, tmp_path):
    # Nannies that cannot start a worker (seen on an overloaded machine) leave a cluster with none:
    # here one that never had any. The run must end, not wait for ever, and say so per object.
    from distributed import LocalCluster
    path, truth = volume
    out = tmp_path / "out"
    with LocalCluster(n_workers=0, processes=True, dashboard_address=None) as cluster:
        start = time.monotonic()
        summary = batch.run(path, out, recipe=RECIPE, scheduler=cluster.scheduler_address, workerless_timeout=2)
        assert time.monotonic() - start < 60
    rows = batch.read_manifest(summary["manifest"])
    assert [r["label"] for r in rows] == sorted(truth) and summary["error"] == len(truth)
    for r in rows:
        assert r["status"] == "error" and r["message"].startswith(
            "not meshed: the cluster has had no worker for 2 s") and "--retry-failed" in r["message"]
    # As the message says: a rerun with retry_failed meshes them all.
    again = batch.run(path, out, recipe=RECIPE, workers=1, retry_failed=True)
    assert again["ok"] == len(truth)


def test_a_bad_workerless_timeout_is_refused_before_anything(volume, tmp_path):
    path, _ = volume
    for bad in (0, -1, "soon", True):
        with pytest.raises(ValueError, match="workerless_timeout must be a number of seconds > 0, None or 'auto'"):
            batch.run(path, tmp_path / "out", workerless_timeout=bad)
    assert not (tmp_path / "out").exists()
