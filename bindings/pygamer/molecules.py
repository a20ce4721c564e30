"""Molecules, volumes and enclosing domains as pygamer.SurfaceMesh objects.

Thin wrappers over the array functions of pygamer._core (bindings/bind_molecule.cpp, documented in
docs/molecules-and-volumes.md): they read files, call C++, and wrap (V, F, markers) into
SurfaceMesh objects. Options left at None are not passed on: each call fills the C++ options
struct (MoleculeReadOptions, RadiusOptions, MolecularSurfaceOptions, VolumeSurfaceOptions,
EnclosingDomainOptions), so every default lives in C++; the docstrings quote them from there.
"""
import os

import numpy as np

from . import _core, _validate
from .mesh import SurfaceMesh

__all__ = ["read_molecule", "molecular_surface", "read_volume", "volume_surface",
           "label_surfaces", "enclosing_box", "enclosing_sphere"]

# File extensions of the readers (molecule.h read_molecule, volume.h read_volume).
MOLECULE_EXTENSIONS = (".pdb", ".ent", ".pqr", ".cif", ".mmcif")
VOLUME_EXTENSIONS = (".mrc", ".map", ".ccp4", ".rec", ".st", ".tif", ".tiff", ".npy")


def _given(**kwargs):
    """The keyword arguments that are not None (None = use the C++ default)."""
    return {k: v for k, v in kwargs.items() if v is not None}


def _options(cls, where, **kwargs):
    """cls (a C++ options struct) with its defaults and the keyword arguments that are not None."""
    return _validate.options(cls, _given(**kwargs), where)


def _quote_defaults(fn, *classes):
    """Fills the {option} fields of fn's docstring with the C++ defaults of the options structs."""
    defaults = {k: repr(getattr(o, k)) for o in (cls() for cls in classes) for k in _validate.fields(o)}
    fn.__doc__ = fn.__doc__.format(**defaults)


def _mesh(V, F, markers):
    return SurfaceMesh.from_arrays(V, F, np.asarray(markers, dtype=np.int32))


def read_molecule(path, *, hetatm=None, water=None, all_altlocs=None, model=None, chains=None,
                  hydrogens=None, assign_radii=None, keep_file_radii=None, default_radius=None,
                  radius_overrides=None):
    """Read a PDB (.pdb .ent), PQR (.pqr) or mmCIF (.cif .mmcif) file.

    hetatm ({hetatm}) also HETATM records; water ({water}) with hetatm also waters; all_altlocs
    ({all_altlocs}: first alternate location only); model ({model}; 0 = all models); chains (all; an
    iterable of chain ids, or a string such as "AB" or "A,B"); hydrogens ({hydrogens}); assign_radii
    (True: PQR radii, else the element/residue table); keep_file_radii ({keep_file_radii});
    default_radius ({default_radius} A, for unknown elements); radius_overrides ([("HEM:FE", 1.5),
    ("S", 1.9)]).
    Returns a dict: xyz (n,3) float64 A, radius, charge, occupancy, resseq, serial, line, hetatm
    arrays; element, name, resname, chain lists; format, path, has_radii, default_radius_atoms.
    Raises FileError "path:line: what" for a malformed record, and for a file whose atoms hetatm
    or water leave out entirely (HETATM records only, waters only), naming the option that reads
    them.
    """
    if isinstance(chains, str):
        chains = [c for c in chains.replace(",", " ").split()] if ("," in chains or " " in chains) \
            else list(chains)
    elif chains is not None:
        chains = [str(c) for c in chains]
    if radius_overrides is not None:
        radius_overrides = [(str(k), float(v)) for k, v in
                            (radius_overrides.items() if isinstance(radius_overrides, dict)
                             else radius_overrides)]
    read = _options(_core.MoleculeReadOptions, "read_molecule", hetatm=hetatm, water=water,
                    all_altlocs=all_altlocs, model=model, chains=chains, hydrogens=hydrogens)
    radii = _options(_core.RadiusOptions, "read_molecule", keep_file_radii=keep_file_radii,
                     default_radius=default_radius, overrides=radius_overrides)
    return _core.read_molecule(os.fspath(path), read, radius_options=radii, **_given(assign_radii=assign_radii))


_quote_defaults(read_molecule, _core.MoleculeReadOptions, _core.RadiusOptions)


def _atoms(molecule, read_options):
    """(xyz, radius, molecule dict or None) from a path, a read_molecule dict or (xyz, radius)."""
    if isinstance(molecule, (str, os.PathLike)):
        m = read_molecule(molecule, **read_options)
        return m["xyz"], m["radius"], m
    if read_options:
        raise TypeError(f"reader options {sorted(read_options)} need a file path, not atoms")
    if isinstance(molecule, dict):
        return molecule["xyz"], molecule["radius"], molecule
    if isinstance(molecule, (tuple, list)) and len(molecule) == 2:
        xyz = np.asarray(molecule[0], dtype=np.float64)
        radius = np.asarray(molecule[1], dtype=np.float64)
        return xyz, radius, None
    raise TypeError("molecule must be a file path, a read_molecule() dict or an (xyz, radius) pair, "
                    f"got {type(molecule).__name__}")


def molecular_surface(molecule, method=None, *, spacing=None, probe_radius=None, blobbyness=None,
                      isovalue=None, keep_cavities=None, marker=None, edge_margin=None, progress=None,
                      **read_options):
    """Closed, oriented, manifold molecular surface as a SurfaceMesh.

    Parameters::

        molecule       a file path (read with read_molecule(path, **read_options)), a read_molecule()
                       dict, or an (xyz (n,3), radius (n,)) pair
        method         "ses" (solvent excluded), "sas" (solvent accessible), "gaussian" ({method})
        spacing        grid spacing in A ({spacing}), used exactly
        probe_radius   SAS/SES probe radius in A ({probe_radius})
        blobbyness     Gaussian decay, < 0 ({blobbyness})
        isovalue       Gaussian level, > 0 ({isovalue})
        keep_cavities  keep internal cavity surfaces ({keep_cavities}; False: fill them)
        marker         marker of every face ({marker})
        edge_margin    no vertex nearer than this fraction of the spacing to a grid sample, in
                       [0, 0.5) ({edge_margin}; 0 = the exact interpolated crossings, with their slivers)
        progress       callable(fraction, message); returning False cancels (pygamer.Cancelled)

    Returns (mesh, stats); stats as _core.molecular_surface (grid_dims, spacing, atoms, vertices,
    faces, components, cavity_volumes, cavities_kept, volume, area, seconds) plus "molecule" (the
    read_molecule dict, or None for atom arrays).
    Raises FileError for an unreadable file, TypeError for reader options given with atoms or a
    molecule of another type, ValueError for mismatched atom arrays, MeshError for invalid options
    (an unknown method, no atoms), Cancelled when progress returned False.
    """
    xyz, radius, mol = _atoms(molecule, read_options)
    o = _options(_core.MolecularSurfaceOptions, "molecular_surface", method=method, spacing=spacing,
                 probe_radius=probe_radius, blobbyness=blobbyness, isovalue=isovalue,
                 keep_cavities=keep_cavities, marker=marker, edge_margin=edge_margin)
    V, F, stats = _core.molecular_surface(xyz, radius, o, progress)
    stats["molecule"] = mol
    return _mesh(V, F, np.full(len(F), o.marker, dtype=np.int32)), stats


_quote_defaults(molecular_surface, _core.MolecularSurfaceOptions)


def read_volume(path, *, dims=None, dtype=None, big_endian=None, header_bytes=None,
                spacing=None, origin=None):
    """Read a volume: MRC/CCP4 (.mrc .map .ccp4 .rec .st), TIFF stack (.tif .tiff), NumPy (.npy),
    or raw samples (any other extension, with dims=(nx, ny, nz) and dtype ("uint8"), big_endian,
    header_bytes). spacing / origin (x, y, z), when given, replace the file's voxel size / origin.
    Returns a dict: data (nz, ny, nx) float32, spacing, origin, unit, format, dtype, path.
    Raises FileError for an unreadable or malformed file, ValueError for dims that are not three
    numbers or a spacing that is not positive.
    """
    path = os.fspath(path)
    if dims is not None:
        v = _core.read_raw(path, list(dims), **_given(dtype=dtype, big_endian=big_endian,
                                                      header_bytes=header_bytes))
    else:
        v = _core.read_volume(path)
    if spacing is not None:
        v["spacing"] = _triple(spacing, "spacing")
    if origin is not None:
        v["origin"] = _triple(origin, "origin")
    return v


def _triple(value, name):
    t = tuple(float(x) for x in np.broadcast_to(np.asarray(value, dtype=np.float64), (3,)))
    if name == "spacing" and min(t) <= 0:
        raise ValueError(f"spacing must be positive (x, y, z), got {t}")
    return t


def _volume(volume, spacing, origin, read_options):
    """(data, spacing, origin, volume dict or None) from a path, a read_volume dict or an array."""
    if isinstance(volume, (str, os.PathLike)):
        v = read_volume(volume, spacing=spacing, origin=origin, **read_options)
        return v["data"], v["spacing"], v["origin"], v
    if read_options:
        raise TypeError(f"reader options {sorted(read_options)} need a file path, not an array")
    if isinstance(volume, dict):
        data = volume["data"]
        spacing = volume.get("spacing") if spacing is None else spacing
        origin = volume.get("origin") if origin is None else origin
    else:
        data = volume
    data = np.asarray(data)
    if data.ndim != 3:
        raise ValueError(f"volume must be a 3D array indexed [z, y, x], got shape {data.shape}")
    return (data, _triple(1.0 if spacing is None else spacing, "spacing"),
            _triple(0.0 if origin is None else origin, "origin"), None)


def volume_surface(volume, mode=None, *, isovalue=None, inside_above=None, smooth_sigma=None,
                   keep_cavities=None, marker=None, spacing=None, origin=None, progress=None,
                   **read_options):
    """Closed, oriented, manifold surface of a volume as a SurfaceMesh.

    Parameters::

        volume         a file path (read_volume(path, **read_options)), a read_volume() dict, or a
                       3D array indexed [z, y, x]
        mode           ({mode} by default) "isovalue": grey levels, inside where value >= isovalue;
                       "threshold": the binary mask value >= isovalue (<= with inside_above=False),
                       contoured as a mask, so the volume equals the voxel count x voxel volume;
                       "mask": inside where value != 0
        isovalue       level / threshold ({isovalue})
        inside_above   inside is at or above the isovalue ({inside_above})
        smooth_sigma   Gaussian pre-smoothing, standard deviation in length units ({smooth_sigma}; 0 = none)
        keep_cavities  keep internal cavity surfaces ({keep_cavities})
        marker         marker of every face ({marker})
        spacing/origin (x, y, z) voxel size and origin, replacing the file's (or (1,1,1) / (0,0,0)
                       for an array)

    Returns (mesh, stats); stats as _core.volume_surface (dims, spacing, inside_voxels,
    voxel_volume, vertices, faces, components, cavity_volumes, volume, seconds) plus "origin",
    "unit" and "path" (None for arrays).
    Raises FileError for an unreadable file, ValueError for an array that is not 3D, an unknown mode
    or a spacing that is not positive, TypeError for reader options given with an array, MeshError
    for invalid values (a negative smooth_sigma), Cancelled when progress returned False.
    """
    data, spacing, origin, v = _volume(volume, spacing, origin, read_options)
    core_mode = mode
    if mode == "threshold":
        defaults = _core.VolumeSurfaceOptions()
        level = defaults.isovalue if isovalue is None else float(isovalue)
        above = defaults.inside_above if inside_above is None else bool(inside_above)
        data = (data >= level) if above else (data <= level)
        core_mode, isovalue, inside_above = "mask", None, None
    o = _options(_core.VolumeSurfaceOptions, "volume_surface", mode=core_mode, isovalue=isovalue,
                 inside_above=inside_above, smooth_sigma=smooth_sigma, keep_cavities=keep_cavities,
                 marker=marker)
    V, F, stats = _core.volume_surface(data, list(spacing), list(origin), o, progress)
    stats["origin"] = tuple(origin)
    stats["unit"] = v["unit"] if v else None
    stats["path"] = v["path"] if v else None
    return _mesh(V, F, np.full(len(F), o.marker, dtype=np.int32)), stats


_quote_defaults(volume_surface, _core.VolumeSurfaceOptions)


def label_surfaces(volume, labels=None, *, spacing=None, origin=None, **read_options):
    """One closed, outward SurfaceMesh per label of a label image.

    Parameters::

        volume   a file path, a read_volume() dict, or a 3D array [z, y, x] of labels (rounded to
                 integers; 0 = background)
        labels   which labels to mesh (default: every non-zero label; the others count as 0)

    Where two labels touch, both meshes contain the same interface triangles (same vertex
    positions, opposite winding), so a tetrahedralization can conform to it. Each mesh's face
    markers give the label on the other side of the face (0 = background).
    Returns (dict label -> SurfaceMesh, stats); stats as _core.volume_label_surfaces plus
    "labels", "interfaces" (the shared surface as (V, F, face_labels (m,2) with first > second)).
    Raises FileError for an unreadable file, ValueError for an array that is not 3D or a spacing
    that is not positive, TypeError for reader options given with an array, MeshError for an image
    with no labelled voxel (or none of `labels`) or with only one.
    """
    data, spacing, origin, _ = _volume(volume, spacing, origin, read_options)
    V, F, face_labels, found, stats = _core.volume_label_surfaces(
        data, list(spacing), list(origin), **_given(labels=None if labels is None else
                                                    [int(x) for x in labels]))
    meshes = {}
    for label in found:
        LV, LF, LM = _core.label_surface(V, F, face_labels, int(label))
        meshes[int(label)] = _mesh(LV, LF, LM)
    stats["labels"] = [int(x) for x in found]
    stats["interfaces"] = (V, F, face_labels)
    return meshes, stats


def _surfaces(meshes):
    """A list of (V, F) pairs from a SurfaceMesh, a (V, F) pair or a list of either."""
    if isinstance(meshes, SurfaceMesh):
        meshes = [meshes]
    elif isinstance(meshes, tuple) and len(meshes) in (2, 3) and np.ndim(meshes[0]) == 2:
        meshes = [meshes]
    out = []
    for i, m in enumerate(meshes):
        if isinstance(m, SurfaceMesh):
            out.append((m.vertices, m.faces))
        elif isinstance(m, (tuple, list)) and len(m) >= 2:
            out.append((np.asarray(m[0], dtype=np.float64), np.asarray(m[1], dtype=np.int64)))
        else:
            raise TypeError(f"meshes[{i}] must be a SurfaceMesh or a (V, F) pair, "
                            f"got {type(m).__name__}")
    if not out:
        raise ValueError("meshes is empty: give at least one surface to enclose")
    return out


def _enclosing(fn, meshes, margin, relative, edge_length, marker, return_stats):
    V, F, M, stats = fn(_surfaces(meshes), _options(
        _core.EnclosingDomainOptions, fn.__name__, margin=margin, relative=relative, edge_length=edge_length,
        marker=marker))
    mesh = _mesh(V, F, M)
    return (mesh, stats) if return_stats else mesh


def enclosing_box(meshes, margin=None, *, relative=None, edge_length=None, marker=None,
                  return_stats=False):
    """Closed, outward box around one or more surfaces (SurfaceMesh or (V, F)), as a SurfaceMesh.

    Parameters::

        margin       gap between the surfaces' bounding box and the box ({margin})
        relative     margin is a fraction of the largest bounding-box side (True) or a length (False);
                     {relative} by default
        edge_length  target edge length ({edge_length}; 0 = the enclosed surfaces' mean edge length)
        marker       marker of every face of the box ({marker})

    With return_stats=True returns (mesh, stats): lo, hi, centre, radius, margin (absolute),
    edge_length, mean_edge.
    Raises TypeError for an entry that is neither a SurfaceMesh nor a (V, F) pair, ValueError for an
    empty list, MeshError for a negative margin or surfaces without vertices.
    """
    return _enclosing(_core.enclosing_box, meshes, margin, relative, edge_length, marker,
                      return_stats)


_quote_defaults(enclosing_box, _core.EnclosingDomainOptions)


def enclosing_sphere(meshes, margin=None, *, relative=None, edge_length=None, marker=None,
                     return_stats=False):
    """Closed, outward geodesic sphere around one or more surfaces, as a SurfaceMesh; every
    enclosed vertex is at least `margin` inside it. Options as enclosing_box."""
    return _enclosing(_core.enclosing_sphere, meshes, margin, relative, edge_length, marker,
                      return_stats)
