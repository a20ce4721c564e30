"""The manifest of a batch run: manifest.csv (one row per object) and summary.json, assembled from
the objects' result files (<output>/objects/<name>.result.json), which are also what a rerun
resumes from.
"""
import csv
import glob
import json
import os

# Columns of manifest.csv, in order. Figures are those of the conditioned surface; hausdorff is its
# distance to the raw surface; bbox_lo / bbox_hi are voxel indices x y z (hi exclusive).
COLUMNS = (
    "label", "name", "status", "message", "voxels", "bbox_lo", "bbox_hi", "neighbours", "faces_raw", "repairs",
    "vertices", "faces", "volume", "area", "genus", "components", "solid", "self_intersections",
    "min_angle", "max_angle", "hausdorff", "mean_curvature_mean", "mean_curvature_min", "mean_curvature_max",
    "gaussian_curvature_mean", "gaussian_curvature_min", "gaussian_curvature_max", "tets",
    "surface", "report", "tet_files", "seconds", "attempts", "worker_pid",
)
STATUSES = ("ok", "error", "skipped")
# Columns read back as text even when they look like a number ("3" is a list of one neighbour).
TEXT_COLUMNS = ("name", "status", "message", "bbox_lo", "bbox_hi", "neighbours", "repairs", "surface",
                "report", "tet_files")


def previous_results(objects_dir):
    """{label: row} of the result files an earlier run left (unreadable ones are ignored: their
    object is meshed again)."""
    rows = {}
    for path in glob.glob(os.path.join(objects_dir, "*.result.json")):
        try:
            with open(path, encoding="utf-8") as f:
                row = json.load(f)
            rows[int(row["label"])] = row
        except (OSError, ValueError, KeyError, TypeError):
            continue
    return rows


def write_manifest(path, rows):
    """manifest.csv with one row per object, sorted by label; written to a temporary file and renamed."""
    tmp = path + ".tmp"
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for row in sorted(rows, key=lambda r: r["label"]):
            w.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in COLUMNS})
    os.replace(tmp, path)


def _number(text):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return {"True": True, "False": False}.get(text, text)


def read_manifest(path):
    """The rows of a manifest.csv as dicts, numbers as int/float, empty cells as None."""
    with open(os.fspath(path), newline="", encoding="utf-8") as f:
        return [{k: (None if v == "" else v if k in TEXT_COLUMNS else _number(v))
                 for k, v in row.items()} for row in csv.DictReader(f)]


def summary(rows, **run):
    """The JSON summary: counts by status, totals and the run's settings (run keyword arguments)."""
    counts = {s: sum(1 for r in rows if r["status"] == s) for s in STATUSES}
    ok = [r for r in rows if r["status"] == "ok"]
    work = sum(r.get("seconds") or 0.0 for r in rows)
    return {"objects": len(rows), **counts,
            "errors": [{"label": r["label"], "message": r["message"]} for r in rows if r["status"] == "error"],
            "faces": sum(r.get("faces") or 0 for r in ok), "work_seconds": round(work, 3), **run}


def write_json(path, data):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=1)
    os.replace(tmp, path)


def select_rows(rows, *, largest=None, volume_range=None, errors_only=False):
    """The rows to look at: errors_only (status "error"), or the ok rows with a volume in
    volume_range (lo, hi; inclusive), of which the `largest` by volume, largest first; without
    options every ok row, by label. Raises ValueError for a negative count or a range with lo > hi."""
    if errors_only:
        return [r for r in rows if r["status"] == "error"]
    chosen = [r for r in rows if r["status"] == "ok" and r.get("volume") is not None]
    if volume_range is not None:
        lo, hi = volume_range
        if lo > hi:
            raise ValueError(f"volume range {lo:g}..{hi:g} is empty (minimum above maximum)")
        chosen = [r for r in chosen if lo <= r["volume"] <= hi]
    if largest is not None:
        if largest < 0:
            raise ValueError(f"the number of largest objects must be >= 0, got {largest}")
        chosen = sorted(chosen, key=lambda r: -r["volume"])[:largest]
    return chosen
