"""A label volume of shapes with analytic answers, for the pygamer.batch tests and benchmark.

Cells of a regular grid hold one shape each, in turn: an ellipsoid (genus 0, volume 4/3 pi a b c), a
torus around an axis tilted from z (genus 1, volume 2 pi^2 R r^2) and an ellipsoid cut in two by a plane x = p near its
centre into two labels that touch (each genus 0; the part x < p has volume pi b c (s + a - (s^3 +
a^3) / 3a^2) with s = p - centre, the other the rest; their interface is the ellipse of area
pi b c (1 - s^2/a^2)). The plane lies midway between voxel centres, where the voxels' faces put
the interface. Sizes and centres are drawn from a seeded generator; a voxel belongs to a shape
when its centre does (origin + index x voxel size). Arrays are [z, y, x], as OME-Zarr stores them.

The labelled voxels' volume scatters around the analytic one by about 0.4 % at the default voxel
size (5, 5, 6) nm and 1.5 % at (8, 8, 9.6) nm, for every kind (225 cells, three seeds).
"""
import json

import numpy as np

VOXEL_SIZE = (5.0, 5.0, 6.0)       # x, y, z in nm: anisotropic, so a swapped axis order shows
ORIGIN = (1000.0, 2000.0, 3000.0)  # x, y, z in nm
CELL_NM = (200.0, 208.0, 208.0)    # a grid cell (z, y, x): room for the largest shape and its offset


def _grid(shape_zyx, lo_zyx, size):
    """Physical x, y, z of the voxel centres of a box."""
    z, y, x = np.meshgrid(*(np.arange(a, a + n) for a, n in zip(lo_zyx, shape_zyx)), indexing="ij")
    return ORIGIN[0] + x * size[0], ORIGIN[1] + y * size[1], ORIGIN[2] + z * size[2]


def make_volume(cells_zyx, seed=0, voxel_size=VOXEL_SIZE):
    """(labels (z, y, x) uint32, truth {label: {"kind", "volume", "genus", "partner", "interface_area"}})
    for a grid of cells_zyx cells; voxel_size (x, y, z) in nm."""
    rng = np.random.default_rng(seed)
    cell = tuple(int(np.ceil(n / voxel_size[2 - i])) for i, n in enumerate(CELL_NM))
    cz, cy, cx = cell
    labels = np.zeros((cells_zyx[0] * cz, cells_zyx[1] * cy, cells_zyx[2] * cx), dtype=np.uint32)
    truth, label = {}, 0
    for k, (i, j, m) in enumerate(np.ndindex(*cells_zyx)):
        lo = (i * cz, j * cy, m * cx)
        x, y, z = _grid(cell, lo, voxel_size)
        centre = [ORIGIN[d] + (lo[2 - d] + cell[2 - d] / 2 + rng.uniform(-1, 1)) * voxel_size[d] for d in range(3)]
        dx, dy, dz = x - centre[0], y - centre[1], z - centre[2]
        box = labels[lo[0]:lo[0] + cz, lo[1]:lo[1] + cy, lo[2]:lo[2] + cx]
        kind = ("ellipsoid", "torus", "pair")[k % 3]
        if kind == "torus":
            R, r = rng.uniform(54, 58), rng.uniform(37, 39)
            # Its axis tilted 25-45 degrees from z: about an axis of the grid, every azimuth would
            # see the tube's cross-section sampled by the same voxel layers, and the voxels' volume
            # would scatter by 2 % around the analytic one (0.4 % tilted, at 5 nm).
            theta, phi = np.radians(rng.uniform(25, 45)), rng.uniform(0, 2 * np.pi)
            n = (np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta))
            along = dx * n[0] + dy * n[1] + dz * n[2]
            across = np.sqrt(np.maximum(dx * dx + dy * dy + dz * dz - along * along, 0))
            inside = (across - R) ** 2 + along ** 2 <= r * r
            label += 1
            box[inside] = label
            truth[label] = {"kind": kind, "volume": 2 * np.pi ** 2 * R * r * r, "genus": 1}
            continue
        a, b, c = rng.uniform(60, 80), rng.uniform(60, 80), rng.uniform(70, 84)
        inside = (dx / a) ** 2 + (dy / b) ** 2 + (dz / c) ** 2 <= 1
        if kind == "ellipsoid":
            label += 1
            box[inside] = label
            truth[label] = {"kind": kind, "volume": 4 / 3 * np.pi * a * b * c, "genus": 0}
        else:
            # The voxel boundary nearest the centre, as an offset s from it.
            s = ORIGIN[0] + (np.round((centre[0] - ORIGIN[0]) / voxel_size[0] - 0.5) + 0.5) * voxel_size[0] - centre[0]
            left = np.pi * b * c * (s + a - (s ** 3 + a ** 3) / (3 * a * a))
            box[inside & (dx < s)] = label + 1
            box[inside & (dx >= s)] = label + 2
            disc = np.pi * b * c * (1 - s * s / (a * a))
            for me, other, volume in ((label + 1, label + 2, left), (label + 2, label + 1, 4 / 3 * np.pi * a * b * c - left)):
                truth[me] = {"kind": kind, "volume": volume, "genus": 0, "partner": other, "interface_area": disc}
            label += 2
    return labels, truth


def write_ome_zarr(path, labels, chunks=(16, 32, 32), voxel_size=VOXEL_SIZE):
    """labels as an OME-Zarr (NGFF 0.4) image at path: one level "0", axes z, y, x in nm, the voxel
    size (x, y, z) as the level's scale and ORIGIN as its translation."""
    import zarr
    root = zarr.open_group(str(path), mode="w")
    root.create_dataset("0", data=labels, chunks=chunks, compressor=zarr.Blosc(cname="zstd", clevel=3))
    root.attrs["multiscales"] = [{
        "version": "0.4", "name": "labels",
        "axes": [{"name": n, "type": "space", "unit": "nanometer"} for n in "zyx"],
        "datasets": [{"path": "0", "coordinateTransformations": [
            {"type": "scale", "scale": [voxel_size[2], voxel_size[1], voxel_size[0]]},
            {"type": "translation", "translation": [ORIGIN[2], ORIGIN[1], ORIGIN[0]]}]}]}]
    return path


def save_truth(path, truth):
    with open(path, "w") as f:
        json.dump({str(k): v for k, v in truth.items()}, f)
