"""Benchmarks of pygamer.batch (docs/benchmarks.md, "Batch"), run by hand:

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_batch.py scaling [--cells 10 10 8] [--repeat 5]
    PYTHONPATH=build/python /usr/bin/python3 bench/bench_batch.py scan [--shape 512 2048 2048]
    PYTHONPATH=build/python /usr/bin/python3 bench/bench_batch.py throughput [--cells 2 2 3]

scaling     ~1,000 small objects (tests/python/batch_shapes.py at 20 x 20 x 24 nm voxels), GAMer's
            recipe, on 1 and on 2 LocalCluster workers: wall times, speed-up, and the scheduling
            overhead = 1 - (time the objects took) / (wall time x workers).
scan        the object-finding pass over a generated uint32 label volume (zarr, chunks 64 x 256 x
            256, zstd; written chunk by chunk, deleted afterwards), in a fresh process whose peak
            resident memory is reported.
throughput  mitochondrion-sized objects (batch_shapes at 5 x 5 x 6 nm: ~20k faces each after
            GAMer's recipe) on 2 workers: objects per second per core.
Every line says the time and the load average, since the machine may be shared.
"""
import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "python"))
import batch_shapes  # noqa: E402


def _when():
    return f"{time.strftime('%H:%M UTC', time.gmtime())}, load {os.getloadavg()[0]:.1f}"


def _run(volume, out, workers):
    from pygamer import batch
    start = time.perf_counter()
    s = batch.run(volume, out, workers=workers, progress=False, log=lambda m: None)
    return time.perf_counter() - start, s


def scaling(cells, folder, repeat):
    """1 worker then 2, `repeat` times in turn (a shared machine's load drifts over minutes, so a
    single pair can be off by +-0.15x either way): each pair's speed-up, then their median."""
    labels, truth = batch_shapes.make_volume(cells, seed=11, voxel_size=(20.0, 20.0, 24.0))
    volume = batch_shapes.write_ome_zarr(os.path.join(folder, "small.zarr"), labels,
                                         voxel_size=(20.0, 20.0, 24.0))
    speedups = []
    for run in range(repeat):
        walls = {}
        for workers in (1, 2):
            out = os.path.join(folder, f"out{run}_{workers}")
            wall, s = _run(volume, out, workers)
            shutil.rmtree(out)
            walls[workers] = wall
            overhead = 1 - s["work_seconds"] / (wall * workers)
            print(f"scaling: {s['objects']} objects ({s['ok']} ok, {s['faces'] / max(s['ok'], 1):.0f} faces each), "
                  f"{workers} worker(s): {wall:.1f} s wall, objects {s['work_seconds']:.1f} s, "
                  f"scheduling overhead {100 * overhead:.1f} % ({_when()})")
        speedups.append(walls[1] / walls[2])
        print(f"scaling: speed-up 2 workers / 1 worker = {speedups[-1]:.2f} x ({_when()})")
    if repeat > 1:
        print(f"scaling: median speed-up of {repeat} pairs = {statistics.median(speedups):.2f} x "
              f"(range {min(speedups):.2f}-{max(speedups):.2f}) ({_when()})")


def _write_volume(path, shape, chunks=(64, 256, 256), seed=0):
    """A uint32 label volume with about 20 blobs per chunk, written chunk by chunk."""
    import zarr
    rng = np.random.default_rng(seed)
    a = zarr.open_array(path, mode="w", shape=shape, chunks=chunks, dtype=np.uint32,
                        compressor=zarr.Blosc(cname="zstd", clevel=3))
    label = 0
    z, y, x = np.ogrid[:chunks[0], :chunks[1], :chunks[2]]
    for lo in np.ndindex(*(s // c for s, c in zip(shape, chunks))):
        block = np.zeros(chunks, dtype=np.uint32)
        for _ in range(20):
            c = rng.uniform(0, 1, 3) * chunks
            r = rng.uniform(6, 20)
            label += 1
            block[(z - c[0]) ** 2 + (y - c[1]) ** 2 + (x - c[2]) ** 2 <= r * r] = label
        a[tuple(slice(i * n, (i + 1) * n) for i, n in zip(lo, chunks))] = block
    a.attrs["pixelResolution"] = {"dimensions": [4.0, 4.0, 4.0], "unit": "nm"}
    return label


def _scan_only(path):
    """Runs in a fresh process: the pass alone, then its peak memory."""
    from pygamer._batch_scan import find_objects
    from pygamer._batch_source import open_source
    start = time.perf_counter()
    found = find_objects(open_source(path, voxel_size=(4, 4, 4)))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2 ** 20
    print(f"scan: {len(found)} objects in {time.perf_counter() - start:.1f} s, peak memory {peak:.2f} GB "
          f"({_when()})")


def scan(shape, folder):
    path = os.path.join(folder, "big.zarr")
    start = time.perf_counter()
    n = _write_volume(path, shape)
    size = sum(os.path.getsize(os.path.join(path, f)) for f in os.listdir(path))
    raw = np.prod(shape) * 4
    print(f"scan: wrote {shape} uint32 ({raw / 2 ** 30:.1f} GiB raw, {size / 2 ** 30:.2f} GiB compressed, "
          f"{n} labels) in {time.perf_counter() - start:.0f} s ({_when()})")
    subprocess.run([sys.executable, __file__, "_scan_only", path], check=True)


def throughput(cells, folder):
    labels, _ = batch_shapes.make_volume(cells, seed=12)
    volume = batch_shapes.write_ome_zarr(os.path.join(folder, "mito.zarr"), labels)
    wall, s = _run(volume, os.path.join(folder, "out"), 2)
    print(f"throughput: {s['ok']} objects of {s['faces'] / s['ok']:.0f} faces each after GAMer's recipe, "
          f"2 workers: {wall:.1f} s wall, {s['ok'] / wall / 2:.3f} objects/s/core "
          f"({s['work_seconds'] / s['ok']:.2f} s per object) ({_when()})")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("what", choices=("scaling", "scan", "throughput", "_scan_only"))
    p.add_argument("path", nargs="?")
    p.add_argument("--cells", nargs=3, type=int)
    p.add_argument("--repeat", type=int, default=1, help="scaling: pairs of runs, reported with their median")
    p.add_argument("--shape", nargs=3, type=int, default=(512, 2048, 2048), help="z y x")
    a = p.parse_args()
    if a.what == "_scan_only":
        return _scan_only(a.path)
    folder = tempfile.mkdtemp(prefix="bench_batch_")
    try:
        if a.what == "scaling":
            scaling(a.cells or (10, 10, 8), folder, a.repeat)
        elif a.what == "scan":
            scan(tuple(a.shape), folder)
        else:
            throughput(a.cells or (2, 2, 3), folder)
    finally:
        shutil.rmtree(folder)


if __name__ == "__main__":
    main()
