"""Legacy ASCII VTK (.vtk) of tetrahedra with their markers: what GAMer 2's writeVTK wrote and what
ParaView opens by that extension (our own exports write VTU, docs/exports.md)."""
import os

import numpy as np


def write_tets(path, vertices, cells, cell_markers):
    """Write POINTS (shortest round-trip text), CELLS and CELL_TYPES (10 = tetra) and the cell markers
    as CELL_DATA SCALARS cell_scalars int. Raises OSError when the file cannot be written."""
    V = np.asarray(vertices, dtype=np.float64)
    T = np.asarray(cells, dtype=np.int64)
    with open(os.fspath(path), "w", encoding="ascii") as f:
        f.write("# vtk DataFile Version 2.0\nGAMer tetrahedral mesh\nASCII\nDATASET UNSTRUCTURED_GRID\n")
        f.write(f"POINTS {len(V)} double\n")
        np.savetxt(f, V, fmt="%.17g")
        f.write(f"CELLS {len(T)} {5 * len(T)}\n")
        np.savetxt(f, np.column_stack([np.full(len(T), 4), T]), fmt="%d")
        f.write(f"CELL_TYPES {len(T)}\n")
        np.savetxt(f, np.full(len(T), 10), fmt="%d")
        f.write(f"CELL_DATA {len(T)}\nSCALARS cell_scalars int 1\nLOOKUP_TABLE default\n")
        np.savetxt(f, np.asarray(cell_markers, dtype=np.int64), fmt="%d")
