"""The object-finding pass of pygamer.batch: one chunked read of a label volume that gives every
label's voxel count and bounding box, with memory bounded by the block size, not the volume.

Blocks are whole chunks of the array (so each chunk is decompressed once), grouped up to a voxel
budget. Per block the labelled voxels are sorted by label once and reduced per label (count,
min and max index along each axis); blocks merge into a table of a few numbers per label.
"""
import numpy as np

from ._batch_source import MAX_LABEL, SourceError

# Voxels per block: the block, its int64 copy and the sort's index arrays stay within ~1 GB.
BLOCK_VOXELS = 16 * 2 ** 20


def blocks(shape, chunks, budget=BLOCK_VOXELS):
    """(lo, hi) boxes (z, y, x; hi exclusive) covering shape, made of whole chunks, each of at most
    `budget` voxels unless one chunk alone is larger."""
    cz, cy, cx = chunks
    # Grow the block along x, then y, then z, while it stays within the budget.
    nx = max(1, min(-(-shape[2] // cx), budget // (cz * cy * cx)))
    ny = max(1, min(-(-shape[1] // cy), budget // (cz * cy * cx * nx))) if nx * cx >= shape[2] else 1
    nz = max(1, budget // (cz * cy * cx * nx * ny)) if ny * cy >= shape[1] else 1
    step = (nz * cz, ny * cy, nx * cx)
    for z in range(0, shape[0], step[0]):
        for y in range(0, shape[1], step[1]):
            for x in range(0, shape[2], step[2]):
                lo = (z, y, x)
                yield lo, tuple(min(a + s, n) for a, s, n in zip(lo, step, shape))


def scan_block(labels, lo):
    """{label: [voxels, zmin, ymin, xmin, zmax, ymax, xmax]} (max inclusive, volume indices) of
    the labelled voxels of one block whose first voxel is at lo."""
    flat = labels.reshape(-1)
    where = np.flatnonzero(flat)
    if where.size == 0:
        return {}
    values = flat[where]
    order = np.argsort(values, kind="stable")
    values, where = values[order], where[order]
    starts = np.flatnonzero(np.r_[True, values[1:] != values[:-1]])
    counts = np.diff(np.r_[starts, values.size])
    table = [counts]
    coords = np.unravel_index(where, labels.shape)
    for axis in range(3):
        table.append(np.minimum.reduceat(coords[axis], starts) + lo[axis])
    for axis in range(3):
        table.append(np.maximum.reduceat(coords[axis], starts) + lo[axis])
    rows = np.stack(table, axis=1)
    return {int(v): r for v, r in zip(values[starts], rows)}


def _merge(into, block_table):
    for label, r in block_table.items():
        old = into.get(label)
        if old is None:
            into[label] = r.copy()
        else:
            old[0] += r[0]
            old[1:4] = np.minimum(old[1:4], r[1:4])
            old[4:7] = np.maximum(old[4:7], r[4:7])


def find_objects(source, budget=BLOCK_VOXELS, progress=None):
    """Every label of a volume source: {label: {"voxels", "lo", "hi"}} (lo, hi: (z, y, x) voxel
    indices of the bounding box, hi exclusive), sorted by label. progress(done, total) after each
    block. Raises SourceError for a negative label or one beyond int32 (face markers are int32)."""
    table = {}
    boxes = list(blocks(source.shape, source.chunks, budget))
    for i, (lo, hi) in enumerate(boxes):
        _merge(table, scan_block(source.read(lo, hi), lo))
        if progress:
            progress(i + 1, len(boxes))
    bad = [label for label in table if label < 0 or label > MAX_LABEL]
    if bad:
        raise SourceError(f"{source.path}: label {bad[0]} is outside 1..{MAX_LABEL} (labels become int32 face "
                          "markers); relabel the volume")
    return {label: {"voxels": int(r[0]), "lo": [int(v) for v in r[1:4]], "hi": [int(v) + 1 for v in r[4:7]]}
            for label, r in sorted(table.items())}
