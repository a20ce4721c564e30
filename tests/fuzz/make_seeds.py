"""Writes small seed files for the fuzz harnesses: OUT/<reader>/ for fuzz_readers.cpp (pdb, pqr, mmcif,
mrc, tiff, npy, raw), from excerpts of the shared proteins (DATA/proteins) and small generated volumes,
and OUT/io/ for fuzz_io.cpp (a selector byte, then a small test mesh of DATA/test_meshes).

Usage: make_seeds.py DATA OUT
"""
import glob
import io
import os
import struct
import sys

import mrcfile
import numpy as np
import tifffile

RAW_DTYPES = ["uint8", "int8", "uint16", "int16", "uint32", "int32", "float32", "float64"]  # checked_readers.h

MMCIF = """data_SEED
#
loop_
_atom_site.group_PDB
_atom_site.id
_atom_site.type_symbol
_atom_site.label_atom_id
_atom_site.label_alt_id
_atom_site.label_comp_id
_atom_site.label_asym_id
_atom_site.label_seq_id
_atom_site.Cartn_x
_atom_site.Cartn_y
_atom_site.Cartn_z
_atom_site.occupancy
_atom_site.pdbx_formal_charge
_atom_site.pdbx_PDB_model_num
ATOM   1 N N   . MET A 1 27.340 24.430 2.614 1.00 ? 1
ATOM   2 C CA  A MET A 1 26.266 25.413 2.842 0.50 ? 1
ATOM   3 C CA  B MET A 1 26.200 25.400 2.800 0.50 ? 1
HETATM 4 O O   . HOH B . 'x y' 1.5 -2e1 1.00 ? 1
ATOM   5 ZN ZN . ZN C 2 1.0 2.0 3.0 1.00 2 2
;
text field
;
#
"""


# fuzz_io.cpp: the first byte picks the surface reader
IO_SELECTOR = {".off": 0, ".obj": 1, ".ply": 2, ".stl": 3, ".mesh": 4, ".vtk": 5}
IO_SEEDS = ["test_meshes/gamer_small/*.off", "test_meshes/defects/*.obj", "test_meshes/defects/*.off",
            "test_meshes/defects/trimesh_shared.stl", "test_meshes/defects/trimesh_multibody.stl",
            "cell_meshes/neuropil_mesh_tools/meshalyzer_bad1.mesh",
            "cell_meshes/neuropil_mesh_tools/meshalyzer_example1.mesh",
            "cell_meshes/neuropil_mesh_tools/meshheal_a023.mesh"]
# the shared VTK files are large: ASCII POLYDATA with a strip and cell markers
VTK = """# vtk DataFile Version 3.0
t
ASCII
DATASET POLYDATA
POINTS 5 float
0 0 0 1 0 0 1 1 0 0 1 0 2 2 2
VERTICES 1 2
1 4
POLYGONS 2 9
4 0 1 2 3
3 0 2 4
TRIANGLE_STRIPS 1 6
5 0 1 4 2 3
POINT_DATA 5
SCALARS s float
LOOKUP_TABLE default
1 2 3 4 5
CELL_DATA 4
SCALARS marker int 1
LOOKUP_TABLE default
9 5 6 7
"""


def write(out, reader, name, data):
    d = os.path.join(out, reader)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def excerpt(path):
    """A few header records, the first atoms and the first HETATM records: small inputs run fast."""
    with open(path, "rb") as f:
        lines = f.readlines()
    atoms = [ln for ln in lines if ln[:6] in (b"ATOM  ", b"MODEL ", b"ENDMDL")]
    het = [ln for ln in lines if ln.startswith(b"HETATM")]
    other = [ln for ln in lines if ln not in atoms and ln not in het]
    return b"".join(other[:6] + atoms[:24] + het[:6] + other[-2:])


def volumes():
    rng = np.random.default_rng(1)
    a = (rng.random((3, 4, 5)) * 100).astype(np.float32)
    yield "u8", a.astype(np.uint8)
    yield "i16", a.astype(np.int16)
    yield "f32", a


def surfaces(data, out):
    for pattern in IO_SEEDS:
        for path in sorted(glob.glob(os.path.join(data, pattern))):
            selector = IO_SELECTOR[os.path.splitext(path)[1]]
            name = os.path.basename(os.path.dirname(path)) + "_" + os.path.basename(path)
            write(out, "io", name, bytes([selector]) + open(path, "rb").read())
    write(out, "io", "strip_markers.vtk", bytes([IO_SELECTOR[".vtk"]]) + VTK.encode())


def main(data, out):
    surfaces(data, out)
    proteins = os.path.join(data, "proteins")
    for f in sorted(os.listdir(proteins)):
        reader = "pqr" if f.endswith(".pqr") else "pdb"
        write(out, reader, f, excerpt(os.path.join(proteins, f)))
    write(out, "mmcif", "seed.cif", MMCIF.encode())
    for name, a in volumes():
        buf = io.BytesIO()
        np.save(buf, a)
        write(out, "npy", name + ".npy", buf.getvalue())
        buf = io.BytesIO()
        np.save(buf, np.asfortranarray(a))
        write(out, "npy", name + "_fortran.npy", buf.getvalue())
        tmp = os.path.join(out, "tmp.tif")
        tifffile.imwrite(tmp, a, imagej=a.dtype != np.int16, resolution=(2.0, 2.0),
                         metadata={"spacing": 0.5, "unit": "micron"} if a.dtype != np.int16 else None)
        write(out, "tiff", name + ".tif", open(tmp, "rb").read())
        os.remove(tmp)
        if a.dtype != np.uint8:  # MRC has no uint8 mode
            tmp = os.path.join(out, "tmp.mrc")
            with mrcfile.new(tmp, overwrite=True) as m:
                m.set_data(a)
                m.voxel_size = (1.5, 2.0, 2.5)
            write(out, "mrc", name + ".mrc", open(tmp, "rb").read())
            os.remove(tmp)
        dims = struct.pack("<3i", a.shape[2], a.shape[1], a.shape[0])
        for big in (0, 1):
            body = a.astype(a.dtype.newbyteorder(">" if big else "<")).tobytes()
            prefix = dims + bytes([RAW_DTYPES.index(a.dtype.name), big]) + struct.pack("<Q", 0)
            write(out, "raw", f"{name}_{big}.raw", prefix + body)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
