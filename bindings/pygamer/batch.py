"""Mesh every object of a segmented volume (or a folder of meshes) as Dask tasks (docs/batch.md).

    python3 -m pygamer.batch INPUT OUTPUT [--workers N | --scheduler tcp://HOST:8786] [--recipe FILE]
                             [--voxel-size X Y Z] [--origin X Y Z] [--dataset PATH] [--tetrahedralize]
    pygamer.batch.run(input, output, ...)

INPUT: an OME-Zarr image, a zarr array or an N5 dataset (read chunk by chunk), a .tif/.tiff/.mrc/
.npy label image, or a folder of surface meshes. One chunked pass finds every label (its voxel count
and bounding box); each object is then meshed from its crop with one voxel of margin (shared
interfaces as in label_surfaces), repaired, conditioned by the recipe, reported on, optionally
tetrahedralized and written to OUTPUT/objects/. OUTPUT/manifest.csv has one row per object,
OUTPUT/summary.json the totals. Running again into the same OUTPUT resumes: objects done are kept,
failed ones are retried with --retry-failed.
"""
import argparse
import json
import os
import sys
import time

from . import _batch_dask, _batch_manifest, _batch_recipe, _batch_scan
from ._batch_recipe import RecipeError
from ._batch_source import MeshFolderSource, SourceError, open_source
from ._core import FileError
from .tetrahedralize import check_options as check_tet_options

__all__ = ["run", "read_manifest", "select_rows", "main", "BatchError", "RecipeError", "SourceError", "DEFAULT_MAX_CROP_VOXELS"]

read_manifest = _batch_manifest.read_manifest
select_rows = _batch_manifest.select_rows
# A crop this large (512^3) needs a few GB to contour and condition: bigger objects are refused
# (status "skipped", with the reason) instead of taking their worker past its memory limit.
DEFAULT_MAX_CROP_VOXELS = 512 ** 3


class BatchError(ValueError):
    """A run that cannot start: bad input, recipe or output folder (the message says which)."""


def _output(output, settings):
    """Make OUTPUT/objects; refuse a folder holding results made from another input or recipe."""
    objects = os.path.join(output, "objects")
    os.makedirs(objects, exist_ok=True)
    run_file = os.path.join(output, "run.json")
    if os.path.exists(run_file):
        with open(run_file, encoding="utf-8") as f:
            before = json.load(f)
        changed = sorted(k for k in settings if before.get(k) != settings[k])
        if changed:
            raise BatchError(f"{output}: holds the results of a run with other {', '.join(changed)}; "
                             "resume only with the same input and recipe, or use a new output folder")
    else:
        _batch_manifest.write_json(run_file, settings)
    return objects


def _objects(source, output, log):
    """{label: {"voxels", "lo", "hi"} or {"file"}}: for a volume from the object-finding pass
    (kept in OUTPUT/objects.json, so a resumed run does not read the volume again)."""
    if isinstance(source, MeshFolderSource):
        return {i: {"file": f} for i, f in enumerate(source.files, 1)}
    cache = os.path.join(output, "objects.json")
    if os.path.exists(cache):
        with open(cache, encoding="utf-8") as f:
            return {int(k): v for k, v in json.load(f).items()}
    start = time.perf_counter()
    found = _batch_scan.find_objects(source)
    log(f"found {len(found)} objects in {time.perf_counter() - start:.1f} s")
    _batch_manifest.write_json(cache, {str(k): v for k, v in found.items()})
    return found


def _name(label, source):
    if isinstance(source, MeshFolderSource):
        return os.path.splitext(source.files[label - 1])[0]
    return f"label_{label}"


def _job(label, obj, source, objects_dir, steps, tet, max_crop_voxels):
    """The task of one object, or its "skipped" row when its crop is too large to mesh."""
    job = {"label": label, "name": _name(label, source), "out": objects_dir, "source": source,
           "recipe": steps, "tetrahedralize": tet}
    if "file" in obj:
        return {**job, "file": obj["file"]}, None
    lo = [max(0, a - 1) for a in obj["lo"]]
    hi = [min(n, b + 1) for b, n in zip(obj["hi"], source.shape)]
    box = {"voxels": obj["voxels"], "bbox_lo": " ".join(map(str, obj["lo"][::-1])),
           "bbox_hi": " ".join(map(str, obj["hi"][::-1]))}
    crop = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2])
    if crop > max_crop_voxels:
        row = {"label": label, "name": job["name"], "status": "skipped", **box,
               "message": f"too large: its crop of {crop:,} voxels is above max_crop_voxels {max_crop_voxels:,} "
                          "(the per-object memory bound); mesh it from a coarser level of the volume (dataset=) "
                          "or raise the bound (max_crop_voxels=, with more memory_limit=): docs/batch.md says why "
                          "such objects are not split"}
        return None, row
    return {**job, "lo": lo, "hi": hi, "box": box}, None


class _NoBar:
    """What run() calls on a progress bar, doing nothing (no bar asked for)."""

    def update(self, n):
        pass

    def close(self):
        pass


def _progress_bar(total, initial, enabled):
    """A tqdm bar on stderr (done / total, rate, time left), or nothing. A tqdm object, even a
    disabled one, makes Blender 3.4 crash when it quits (its multiprocessing lock): none is made
    unless asked for."""
    if not enabled:
        return _NoBar()
    from tqdm import tqdm
    return tqdm(total=total, initial=initial, unit="object", desc="meshing", file=sys.stderr, smoothing=0.1)


def _checked_curvature(method, options):
    if method not in ("mdsb", "jet"):
        raise ValueError(f"tet_curvature must be 'mdsb' or 'jet', got {method!r}")
    if options.get("keep_input_surface") is False:
        raise ValueError("tet_curvature needs keep_input_surface: the curvature of a tet vertex is that of the "
                         "surface vertex it was made from")
    return method


def run(input, output, *, dataset=None, voxel_size=None, origin=None, unit=None, recipe=None,
        workers=2, scheduler=None, memory_limit="4GiB", crash_retries=2, tetrahedralize=False,
        tet_formats=("xdmf",), tet_options=None, tet_curvature=None, labels=None, retry_failed=False,
        max_crop_voxels=DEFAULT_MAX_CROP_VOXELS, workerless_timeout="auto", progress=None, log=None):
    """Mesh every object of `input` into the folder `output`; returns the summary dict (also in
    output/summary.json; the rows are in output/manifest.csv, see read_manifest).

    Parameters::

        input            OME-Zarr / zarr / N5 folder, .tif/.tiff/.mrc/.npy label image, or a folder of
                         surface meshes (each file one object)
        dataset          the array or multiscale group inside a zarr / N5 container (default: the
                         container itself; an OME-Zarr group's first, finest level)
        voxel_size       (x, y, z), replacing the file's; needed when the file has none (.npy, plain
                         zarr arrays, N5 without resolution); origin (x, y, z) likewise (default 0);
                         unit (a name for the summary, e.g. "nm")
        recipe           conditioning steps: None (GAMer's: smooth 10, coarsen dense 3, smooth 10,
                         normal smooth), a list of {"step": name, option: value} dicts, or a .json /
                         .yaml file of one
        workers          worker processes of the embedded LocalCluster (0 = in this process, no Dask)
        scheduler        address of a running Dask scheduler ("tcp://host:8786") to use instead
        memory_limit     per worker of the embedded cluster (its nanny restarts a worker beyond it)
        crash_retries    how often an object whose worker died is tried again on a fresh one
        tetrahedralize   also tetrahedralize each surface (tet_options: pygamer.tetrahedralize
                         keywords; tet_formats: write_tet formats; tet_curvature: "mdsb" or "jet" to
                         write the surface's curvature on the tet vertices next to the mesh, in the
                         formats of pygamer.TET_POINT_DATA_FORMATS)
        labels           mesh only these labels (default: all)
        retry_failed     mesh again the objects an earlier run into `output` recorded as errors
        max_crop_voxels  objects whose crop is larger are skipped with the reason
        workerless_timeout  seconds the cluster may have no worker before the objects not meshed yet
                         are error rows and the run ends (None: wait for ever; "auto": 120 s on the
                         embedded cluster, for ever on a scheduler given by address, where an
                         adaptive cluster may have no worker for a while)
        progress         show a progress bar on stderr (default: when stderr is a terminal)
        log              callable(str) for progress messages (default: print to stderr)

    Raises SourceError (the input), RecipeError (the recipe file and step), BatchError (the output
    folder, labels, workers), all ValueErrors, or FileError (an unreadable image), naming what is
    wrong and where, when the run cannot start; objects that fail are rows with status "error".
    """
    log = log or (lambda text: print(f"pygamer.batch: {text}", file=sys.stderr))
    progress = sys.stderr.isatty() if progress is None else progress
    if workers < 0 or (workers == 0 and scheduler):
        raise BatchError(f"workers must be >= 1 with a scheduler, or >= 0 without; got {workers}")
    workerless_timeout = _checked_workerless_timeout(workerless_timeout, scheduler)
    source = open_source(input, dataset=dataset, voxel_size=voxel_size, origin=origin, unit=unit)
    steps = _batch_recipe.load(recipe)
    if tetrahedralize:
        check_tet_options(**(tet_options or {}))  # a bad option stops the run here, not in every object
    tet = {"options": dict(tet_options or {}), "formats": list(tet_formats)} if tetrahedralize else None
    if tet and tet_curvature is not None:    # only then in the run's identity: earlier runs still resume
        tet["curvature"] = _checked_curvature(tet_curvature, tet["options"])
    output = os.fspath(output)
    objects_dir = _output(output, {"source": source.describe(), "recipe": steps, "tetrahedralize": tet})
    found = _objects(source, output, log)
    if labels is not None:
        missing = sorted(set(labels) - set(found))
        if missing:
            raise BatchError(f"{input}: no object with label {missing[0]} (labels: {min(found)}..{max(found)})")
        found = {k: found[k] for k in labels}
    before = _batch_manifest.previous_results(objects_dir)
    keep = {k: r for k, r in before.items() if k in found and (r["status"] == "ok" or not retry_failed)}
    rows, jobs = dict(keep), []
    for label, obj in found.items():
        if label not in keep:
            job, refused = _job(label, obj, source, objects_dir, steps, tet, max_crop_voxels)
            if refused:
                rows[label] = refused
            else:
                jobs.append(job)
    log(f"{len(found)} objects: {len(keep)} done before, {len(jobs)} to mesh, "
        f"{len(found) - len(keep) - len(jobs)} too large")
    bar = _progress_bar(len(found), len(found) - len(jobs), progress)
    meshed = []

    def on_row(row):
        rows[row["label"]] = row
        meshed.append(row["label"])
        bar.update(1)

    start = time.perf_counter()
    where = {"workers": workers, "scheduler": scheduler}
    try:
        if workers == 0:
            _batch_dask.run_serial(jobs, on_row)
        else:
            _on_cluster(jobs, on_row, scheduler, workers, memory_limit, crash_retries, workerless_timeout, log)
    except KeyboardInterrupt:
        log(f"interrupted after {len(meshed)} of {len(jobs)} objects; "
            "run again with the same output folder to finish the rest")
        raise
    finally:
        bar.close()
        summary = _batch_manifest.summary(
            list(rows.values()), meshed=len(meshed), resumed=len(keep), source=source.describe(),
            recipe=steps, seconds=round(time.perf_counter() - start, 3), **where,
            manifest=os.path.join(output, "manifest.csv"))
        _batch_manifest.write_manifest(summary["manifest"], rows.values())
        _batch_manifest.write_json(os.path.join(output, "summary.json"), summary)
    return summary


def _checked_workerless_timeout(value, scheduler):
    if value == "auto":
        return None if scheduler else _batch_dask.WORKERLESS_TIMEOUT
    if value is not None and not (isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0):
        raise ValueError(f"workerless_timeout must be a number of seconds > 0, None or 'auto', got {value!r}")
    return value


def _on_cluster(jobs, on_row, scheduler, workers, memory_limit, crash_retries, workerless_timeout, log):
    from distributed import Client
    if scheduler:
        with Client(scheduler) as client:
            _batch_dask.run_dask(jobs, on_row, client, nanny_logs=_batch_dask.scheduler_nanny_logs(client),
                                 workerless_timeout=workerless_timeout)
        return
    with _batch_dask.local_cluster(workers, memory_limit, crash_retries) as cluster, Client(cluster) as client:
        link = _batch_dask.dashboard_link(client)
        if link:
            log(f"Dask dashboard: {link}")
        _batch_dask.run_dask(jobs, on_row, client, tries=crash_retries + 1, memory_limit=memory_limit,
                             nanny_logs=_batch_dask.local_nanny_logs(cluster), workerless_timeout=workerless_timeout)


def _parser():
    p = argparse.ArgumentParser(prog="python3 -m pygamer.batch", description=__doc__.split("\n\n")[0],
                                epilog="docs/batch.md has the details.")
    p.add_argument("input", help="OME-Zarr/zarr/N5 folder, .tif/.tiff/.mrc/.npy label image or folder of meshes")
    p.add_argument("output", help="output folder (a second run into it resumes)")
    p.add_argument("--dataset", help="array or multiscale group inside a zarr/N5 container")
    p.add_argument("--voxel-size", nargs=3, type=float, metavar=("X", "Y", "Z"))
    p.add_argument("--origin", nargs=3, type=float, metavar=("X", "Y", "Z"))
    p.add_argument("--unit", help="length unit of voxel size and origin (for the summary)")
    p.add_argument("--recipe", help="conditioning steps as a .json/.yaml list (default: GAMer's)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes; 0 = no Dask (default 2)")
    p.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--memory-limit", default="4GiB", help="per LocalCluster worker (default 4GiB)")
    p.add_argument("--crash-retries", type=int, default=2, help="tries on a fresh worker after a crash")
    p.add_argument("--tetrahedralize", action="store_true", help="also tetrahedralize every surface")
    p.add_argument("--tet-formats", nargs="+", default=["xdmf"], help="write_tet formats (default xdmf)")
    p.add_argument("--size-gradation", type=float, help="size field of --tetrahedralize: tetrahedra grow away "
                   "from the surface at this gradation (default: no size field)")
    p.add_argument("--surface-size", type=float, help="size field: edge length at the surface (default: the "
                   "local boundary edge lengths)")
    p.add_argument("--max-size", type=float, help="size field: largest edge length (default: no cap)")
    p.add_argument("--tet-curvature", choices=("mdsb", "jet"),
                   help="also write the surface's curvature on the tet vertices (xdmf, dolfin_xml, vtu)")
    p.add_argument("--labels", nargs="+", type=int, help="mesh only these labels")
    p.add_argument("--retry-failed", action="store_true", help="mesh again the objects recorded as errors")
    p.add_argument("--max-crop-voxels", type=int, default=DEFAULT_MAX_CROP_VOXELS,
                   help="skip objects whose crop is larger (default 512^3)")
    p.add_argument("--workerless-timeout", type=float, default=None,
                   help="seconds the cluster may have no worker before the objects not meshed yet are error "
                   "rows and the run ends (default: 120 on the embedded cluster, none with --scheduler)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def _tet_options(a):
    """The pygamer.tetrahedralize keywords of the command line: the size field when asked for."""
    if a.size_gradation is None:
        if a.surface_size is not None or a.max_size is not None:
            raise ValueError("--surface-size and --max-size belong to the size field: give --size-gradation too")
        return None
    return {"size_field": {"surface_size": a.surface_size, "gradation": a.size_gradation, "max_size": a.max_size}}


def main(argv=None):
    """The command line; returns the exit status: 0 all objects ok or skipped, 1 some are errors
    (manifest.csv says which), 2 the run could not start, 130 interrupted."""
    a = _parser().parse_args(argv)
    try:
        s = run(a.input, a.output, dataset=a.dataset, voxel_size=a.voxel_size, origin=a.origin, unit=a.unit,
                recipe=a.recipe, workers=a.workers, scheduler=a.scheduler, memory_limit=a.memory_limit,
                crash_retries=a.crash_retries, tetrahedralize=a.tetrahedralize, tet_formats=a.tet_formats,
                tet_options=_tet_options(a), tet_curvature=a.tet_curvature,
                labels=a.labels, retry_failed=a.retry_failed, max_crop_voxels=a.max_crop_voxels,
                workerless_timeout="auto" if a.workerless_timeout is None else a.workerless_timeout,
                progress=False if a.no_progress else None)
    except (ValueError, FileError) as e:
        print(f"pygamer.batch: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    print(f"pygamer.batch: {s['ok']} ok, {s['error']} errors, {s['skipped']} skipped of {s['objects']} objects "
          f"({s['meshed']} meshed now in {s['seconds']:.1f} s); manifest {s['manifest']}")
    return 1 if s["error"] else 0


if __name__ == "__main__":
    sys.exit(main())
