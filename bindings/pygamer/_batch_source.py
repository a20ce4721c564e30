"""Label volumes and mesh folders as the batch reads them (pygamer.batch, docs/batch.md).

A source is small and picklable: it names the data (path, dataset) and its geometry (shape, voxel
size, origin), and opens the data lazily in whichever process reads from it, so a Dask task carries
the source, never the voxels. Crops are read box by box; zarr and N5 arrays are never read whole.

Axes: boxes and shapes are (z, y, x) array indices, as the arrays are stored; voxel size and origin
are (x, y, z), as in read_volume.
"""
import os
import pathlib

import numpy as np

from .molecules import read_volume

# What each reader reads: a label volume (zarr group/array, N5 dataset, an image file) or a folder
# of surface meshes (pygamer.read's formats).
IMAGE_EXTENSIONS = (".tif", ".tiff", ".mrc", ".map", ".rec", ".npy")
MESH_EXTENSIONS = (".off", ".obj", ".ply", ".stl", ".mesh", ".vtk")
# Labels become int32 face markers (the label on the other side of each face).
MAX_LABEL = 2 ** 31 - 1


class SourceError(ValueError):
    """The input cannot be used: the message names the path and what is wrong with it."""


def _triple(value, what, path):
    t = tuple(float(v) for v in value)
    if len(t) != 3:
        raise SourceError(f"{path}: {what} needs 3 values (x, y, z), got {list(value)}")
    if what == "voxel size" and min(t) <= 0:
        raise SourceError(f"{path}: voxel size must be positive (x, y, z), got {list(t)}")
    return t


class VolumeSource:
    """A 3-D label array, read in boxes: subclasses give _open() (an array-like indexed [z, y, x])."""

    kind = "volume"

    def __init__(self, path, shape, chunks, dtype, voxel_size, origin, unit):
        self.path, self.shape, self.chunks, self.dtype = str(path), tuple(shape), tuple(chunks), str(dtype)
        self.voxel_size, self.origin, self.unit = voxel_size, origin, unit
        self._array = None

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_array"] = None          # reopened by the process that reads
        return state

    def array(self):
        if self._array is None:
            self._array = self._open()
        return self._array

    def read(self, lo, hi):
        """Labels of the box lo..hi (z, y, x; hi exclusive) as an int64 array."""
        box = tuple(slice(int(a), int(b)) for a, b in zip(lo, hi))
        return np.asarray(self.array()[box]).astype(np.int64, copy=False)

    def describe(self):
        return {"kind": self.kind, "path": self.path, "shape_zyx": list(self.shape), "chunks_zyx": list(self.chunks),
                "dtype": self.dtype, "voxel_size_xyz": list(self.voxel_size), "origin_xyz": list(self.origin),
                "unit": self.unit}


class ZarrSource(VolumeSource):
    """A zarr array (a plain array, an OME-Zarr multiscale level, or an N5 dataset)."""

    kind = "zarr"

    def __init__(self, path, dataset, n5, leading, **geometry):
        super().__init__(path, **geometry)
        self.dataset, self.n5, self.leading = dataset, n5, tuple(leading)

    def _open(self):
        import zarr
        store = zarr.N5Store(self.path) if self.n5 else zarr.DirectoryStore(self.path)
        a = zarr.open(store, mode="r", path=self.dataset or None)
        return a if not self.leading else _Leading(a, self.leading)

    def describe(self):
        return {**super().describe(), "dataset": self.dataset, "format": "n5" if self.n5 else "zarr"}


class _Leading:
    """An array with leading size-1 axes (OME-Zarr t, c) indexed by its last three."""

    def __init__(self, a, leading):
        self.a, self.leading = a, leading

    def __getitem__(self, box):
        return self.a[self.leading + box]


class ImageSource(VolumeSource):
    """A TIFF stack or MRC map (read whole by read_volume, once per process) or a NumPy .npy file
    (memory-mapped: only the boxes read are loaded)."""

    kind = "image"

    def _open(self):
        if self.path.lower().endswith(".npy"):
            return np.load(self.path, mmap_mode="r")
        # read_volume gives float32, exact for labels up to 2**24 (checked by the scan).
        return np.rint(read_volume(self.path)["data"])


class MeshFolderSource:
    """A folder of surface meshes: each file is one object (label = its rank in name order, from 1)."""

    kind = "meshes"

    def __init__(self, path, files, unit):
        self.path, self.files, self.unit = str(path), list(files), unit

    def describe(self):
        return {"kind": self.kind, "path": self.path, "files": len(self.files), "unit": self.unit}


def _ome_geometry(attrs, path, dataset):
    """(dataset path, voxel size xyz, origin xyz, unit, leading axes) of an OME-Zarr multiscales group."""
    ms = attrs["multiscales"][0]
    axes = [a if isinstance(a, dict) else {"name": a} for a in ms.get("axes", [{"name": n} for n in "zyx"])]
    names = [a["name"] for a in axes]
    if names[-3:] != ["z", "y", "x"]:
        raise SourceError(f"{path}: OME-Zarr axes {names} do not end in z, y, x (a 3-D label image is needed)")
    datasets = ms["datasets"]
    chosen = datasets[0] if dataset is None else next((d for d in datasets if d["path"] == dataset), None)
    if chosen is None:
        raise SourceError(f"{path}: no multiscale level '{dataset}' (levels: {[d['path'] for d in datasets]})")
    scale, translation = np.ones(len(names)), np.zeros(len(names))
    # Level transforms first, then the group's own (OME-NGFF 0.4: both apply, in that order).
    for t in chosen.get("coordinateTransformations", []) + ms.get("coordinateTransformations", []):
        if t["type"] == "scale":
            translation, scale = translation * np.asarray(t["scale"]), scale * np.asarray(t["scale"])
        elif t["type"] == "translation":
            translation = translation + np.asarray(t["translation"])
    units = {a.get("unit") for a in axes[-3:]}
    unit = units.pop() if len(units) == 1 else None
    return chosen["path"], tuple(scale[-3:][::-1]), tuple(translation[-3:][::-1]), unit, len(names) - 3


def _n5_geometry(attrs):
    """(voxel size xyz, origin xyz, unit) from N5 attributes: pixelResolution, resolution (both x, y, z)
    or the COSEM/OpenOrganelle transform (axes z, y, x); (None, None, None) when there are none."""
    if "transform" in attrs:
        t = attrs["transform"]
        order = [t["axes"].index(a) for a in "xyz"]
        units = t.get("units") or [None]
        return (tuple(float(t["scale"][i]) for i in order), tuple(float(t["translate"][i]) for i in order),
                units[0])
    if "pixelResolution" in attrs:
        r = attrs["pixelResolution"]
        return tuple(r["dimensions"]), (0.0, 0.0, 0.0), r.get("unit")
    if "resolution" in attrs:
        return tuple(attrs["resolution"]), tuple(attrs.get("offset", (0.0, 0.0, 0.0))), None
    return None, None, None


def _open_zarr(path, dataset, voxel_size, origin):
    import zarr
    n5 = path.suffix.lower() == ".n5" or (path / "attributes.json").is_file() and not (path / ".zgroup").exists()
    store = zarr.N5Store(str(path)) if n5 else zarr.DirectoryStore(str(path))
    try:
        node = zarr.open(store, mode="r", path=dataset or None)
    except (ValueError, KeyError, zarr.errors.PathNotFoundError) as e:
        raise SourceError(f"{path}: not a zarr or N5 array or group{f' at {dataset!r}' if dataset else ''} ({e})") from None
    file_size, file_origin, unit, leading = None, None, None, 0
    if isinstance(node, zarr.hierarchy.Group):
        attrs = dict(node.attrs)
        if "multiscales" not in attrs:
            raise SourceError(f"{path}{'/' + dataset if dataset else ''}: a zarr group without OME-Zarr multiscales "
                              f"metadata; name the label array with dataset= (arrays here: {sorted(node.array_keys())})")
        level, file_size, file_origin, unit, leading = _ome_geometry(attrs, path, None)
        dataset = f"{dataset}/{level}" if dataset else level
        node = node[level]
    elif (group_attrs := _multiscales_listing(store, dataset)) is not None:
        # A level named directly (--dataset s1 in an OME-Zarr group): its own transforms, not none.
        _, file_size, file_origin, unit, leading = _ome_geometry(group_attrs, path, dataset.rpartition("/")[2])
    elif n5:
        file_size, file_origin, unit = _n5_geometry(dict(node.attrs))
    if node.ndim != 3 + leading or any(s != 1 for s in node.shape[:leading]):
        raise SourceError(f"{path}: array of shape {node.shape} is not a 3-D label image")
    if not np.issubdtype(node.dtype, np.integer):
        raise SourceError(f"{path}: array of {node.dtype} is not a label image (labels are integers)")
    if voxel_size is None and file_size is None:
        raise SourceError(f"{path}: missing voxel size: the array has no OME-Zarr or N5 voxel size metadata; "
                          "give voxel_size=(x, y, z) (--voxel-size X Y Z)")
    return ZarrSource(path, dataset, n5, (0,) * leading, shape=node.shape[leading:], chunks=node.chunks[leading:],
                      dtype=node.dtype, voxel_size=_triple(voxel_size or file_size, "voxel size", path),
                      origin=_triple(origin or file_origin or (0, 0, 0), "origin", path), unit=unit)


def _multiscales_listing(store, dataset):
    """The attributes of dataset's parent group when its OME-Zarr multiscales list dataset as a
    level, else None."""
    import zarr
    if not dataset:
        return None
    parent, _, level = dataset.rpartition("/")
    try:
        attrs = dict(zarr.open_group(store, mode="r", path=parent or None).attrs)
    except (ValueError, KeyError, zarr.errors.GroupNotFoundError):
        return None
    listed = any(d.get("path") == level for ms in attrs.get("multiscales", [])[:1] for d in ms.get("datasets", []))
    return attrs if listed else None


def _open_image(path, voxel_size, origin):
    if path.suffix.lower() == ".npy":
        a = np.load(path, mmap_mode="r")
        if voxel_size is None:
            raise SourceError(f"{path}: missing voxel size: .npy files carry none; give voxel_size=(x, y, z) "
                              "(--voxel-size X Y Z)")
        shape, dtype, file_size, file_origin, unit = a.shape, a.dtype, None, (0, 0, 0), None
        if not (np.issubdtype(dtype, np.integer) or dtype == bool):
            raise SourceError(f"{path}: array of {dtype} is not a label image (labels are integers)")
    else:
        v = read_volume(path)            # FileError naming the file for anything unreadable
        shape, dtype, file_size, file_origin, unit = v["data"].shape, v["dtype"], v["spacing"], v["origin"], v["unit"]
    if len(shape) != 3:
        raise SourceError(f"{path}: array of shape {tuple(shape)} is not a 3-D label image")
    # Slabs of z slices: the scan reads a memory-mapped .npy a few slices at a time.
    return ImageSource(path, shape=shape, chunks=(1,) + tuple(shape[1:]), dtype=dtype,
                       voxel_size=_triple(voxel_size or file_size, "voxel size", path),
                       origin=_triple(origin or file_origin, "origin", path), unit=unit)


def open_source(path, *, dataset=None, voxel_size=None, origin=None, unit=None):
    """The source at path: an OME-Zarr group, a zarr array or an N5 dataset (a folder; dataset=
    names the array or multiscale group inside it), a .tif/.tiff/.mrc/.map/.rec/.npy label image,
    or a folder of surface meshes. voxel_size / origin (x, y, z) and unit replace the file's.
    Raises SourceError naming the path for anything that is not one of these."""
    source = _open(pathlib.Path(os.fspath(path)), dataset, voxel_size, origin)
    source.unit = unit or source.unit
    return source


def _open(path, dataset, voxel_size, origin):
    if not path.exists():
        raise SourceError(f"{path}: no such file or folder")
    if path.is_dir():
        zarr_like = any((path / m).exists() for m in (".zgroup", ".zarray", "attributes.json")) or dataset
        if zarr_like:
            return _open_zarr(path, dataset, voxel_size, origin)
        meshes = sorted(p.name for p in path.iterdir() if p.suffix.lower() in MESH_EXTENSIONS)
        if not meshes:
            raise SourceError(f"{path}: neither a zarr/N5 container nor a folder of surface meshes "
                              f"({', '.join(MESH_EXTENSIONS)})")
        return MeshFolderSource(path, meshes, None)
    if path.suffix.lower() in IMAGE_EXTENSIONS:
        return _open_image(path, voxel_size, origin)
    raise SourceError(f"{path}: not a label volume (OME-Zarr/zarr/N5 folder, {', '.join(IMAGE_EXTENSIONS)}) "
                      "nor a folder of meshes")

