"""Valid but useless inputs (issue 20, section 4), shared by the pygamer tests, the Blender tests
and the FAQ check (numpy only)."""
import numpy as np

# Two zinc ions and no protein: valid PDB, but HETATM records are not read by default.
IONS_PDB = ("HEADER    two ions\n"
            "HETATM    1 ZN    ZN A 201      10.000  11.000  12.000  1.00  0.00          ZN\n"
            "HETATM    2 ZN    ZN A 202      13.000  11.000  12.000  1.00  0.00          ZN\n")


def one_labelled_voxel(shape=(2, 3, 4), at=(1, 2, 3), label=5):
    """A label image [z, y, x] of zeros with one voxel `at` ([z, y, x]) labelled."""
    labels = np.zeros(shape, dtype=np.int32)
    labels[at] = label
    return labels


def flat_tetrahedron():
    """(V, F): the outward unit tetrahedron with its apex pushed into its base (0.25, 0.25, 0):
    closed, faces not degenerate, no volume."""
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.25, 0.25, 0]], dtype=float)
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    return V, F
