"""Cut-away of a tetrahedral mesh by a plane (numpy only, no bpy): which tetrahedra lie behind the
plane, the faces that show them as whole cells, and the colour bins of the display.

Built once per mesh (TetCutaway: face neighbours, per-cell min dihedral and region), a cut is then
a few vectorised passes over the cells with no sorting, so it can follow a plane the user drags:

    cut = TetCutaway(V, T, cell_min_dihedral, cell_markers)
    keep = cut.kept_cells(origin, normal)                 # (c,) bool: the cells behind the plane
    faces, cells = cut.shown_faces(keep)                  # the surface of those cells, wound outward

"Behind" is the side the normal points away from: the plane cuts away what lies in front of it
(the side its normal points to), as a knife held towards the viewer.
"""
import numpy as np

from . import colormap

# Corners of the face opposite vertex k of a positively oriented tetrahedron (a, b, c, d), wound
# counter-clockwise seen from outside: opposite d is (a, c, b), whose normal points away from d.
FACE_CORNERS = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])

KEEP_RULES = ("CENTROID", "ALL_VERTICES")

# Bins of the per-tetrahedron min dihedral angle (degrees): fine at the bad end, where TetGen's
# default bound (10°) and the sliver threshold of the quality report (5°) lie. No tetrahedron has a
# min dihedral above the regular one's, arccos(1/3) = 70.53°.
DIHEDRAL_BIN_EDGES = np.array([0.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.53])

# Region colours (Tableau 10, as matplotlib's "tab10"), repeated when there are more regions.
REGION_PALETTE = np.array([
    [0.122, 0.467, 0.706], [1.000, 0.498, 0.055], [0.173, 0.627, 0.173], [0.839, 0.153, 0.157],
    [0.580, 0.404, 0.741], [0.549, 0.337, 0.294], [0.890, 0.467, 0.761], [0.498, 0.498, 0.498],
    [0.737, 0.741, 0.133], [0.090, 0.745, 0.812]], dtype=np.float32)


def oriented_cells(vertices, cells):
    """cells (c,4) int64 with two corners swapped where a cell is negatively oriented, so that
    FACE_CORNERS winds every face outward whatever the source's convention."""
    cells = np.array(cells, dtype=np.int64)
    a, b, c, d = (vertices[cells[:, k]] for k in range(4))
    negative = np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) < 0
    cells[negative, 0], cells[negative, 1] = cells[negative, 1], cells[negative, 0]
    return cells


def face_neighbours(cells, n_vertices):
    """(c,4) int64: the cell across the face opposite corner k of each cell, -1 on the boundary.
    Raises ValueError when a triangle is a face of more than two cells (not a tet mesh)."""
    faces = np.sort(cells[:, FACE_CORNERS].reshape(-1, 3), axis=1)
    if n_vertices ** 3 < 2 ** 63:
        keys = (faces[:, 0] * n_vertices + faces[:, 1]) * n_vertices + faces[:, 2]
        order = np.argsort(keys, kind="stable")
        same = keys[order[1:]] == keys[order[:-1]]
    else:   # more than 2 million vertices: rows cannot share one int64 key
        order = np.lexsort(faces.T[::-1])
        same = np.all(faces[order[1:]] == faces[order[:-1]], axis=1)
    if np.any(same[1:] & same[:-1]):
        i = int(np.flatnonzero(same[1:] & same[:-1])[0])
        raise ValueError(f"triangle {faces[order[i]].tolist()} is a face of more than two "
                         "tetrahedra: not a valid tet mesh")
    first, second = order[:-1][same], order[1:][same]
    neighbours = np.full(len(faces), -1, dtype=np.int64)
    neighbours[first], neighbours[second] = second // 4, first // 4
    return neighbours.reshape(-1, 4)


def dihedral_bins(values):
    """Bin index (into DIHEDRAL_BIN_EDGES) of each min dihedral angle; out-of-range values go to
    the end bins."""
    return np.clip(np.searchsorted(DIHEDRAL_BIN_EDGES, values, side="right") - 1,
                   0, len(DIHEDRAL_BIN_EDGES) - 2)


def dihedral_bin_colors():
    """(bins, 4) RGBA: viridis (the surface checks' colormap) at the middle of each bin's share
    of the scale, so neighbouring bins differ even where they are 5° wide."""
    n = len(DIHEDRAL_BIN_EDGES) - 1
    return colormap.colors((np.arange(n) + 0.5) / n, 0.0, 1.0)


def region_colors(markers):
    """(len(markers), 4) RGBA of the sorted distinct region markers, from REGION_PALETTE."""
    out = np.ones((len(markers), 4), dtype=np.float32)
    out[:, :3] = REGION_PALETTE[np.arange(len(markers)) % len(REGION_PALETTE)]
    return out


class TetCutaway:
    """A tet mesh prepared for cutting. vertices (n,3) float, cells (c,4) int, cell_min_dihedral
    (c,) degrees, cell_markers (c,) int (region of each cell)."""

    def __init__(self, vertices, cells, cell_min_dihedral, cell_markers):
        self.vertices = np.asarray(vertices, dtype=np.float64)
        self.cells = oriented_cells(self.vertices, cells)
        self.neighbours = face_neighbours(self.cells, len(self.vertices))
        self.cell_min_dihedral = np.asarray(cell_min_dihedral, dtype=np.float64)
        self.cell_markers = np.asarray(cell_markers, dtype=np.int32)
        self.regions, self.region_counts = np.unique(self.cell_markers, return_counts=True)
        self.cell_bin = dihedral_bins(self.cell_min_dihedral)

    def kept_cells(self, origin, normal, rule="CENTROID"):
        """(c,) bool: the cells behind the plane through origin with the given normal. CENTROID:
        the centroid is behind or on it; ALL_VERTICES: every corner is (cells the plane crosses
        are cut away too)."""
        if rule not in KEEP_RULES:
            raise ValueError(f"keep rule must be one of {KEEP_RULES}, got {rule!r}")
        normal = np.asarray(normal, dtype=np.float64)
        length = np.linalg.norm(normal)
        if not length > 0:
            raise ValueError("the plane normal has zero length (an Empty scaled to 0 along Z?)")
        distance = (self.vertices - np.asarray(origin, dtype=np.float64)) @ (normal / length)
        corners = distance[self.cells]
        return corners.sum(axis=1) <= 0 if rule == "CENTROID" else np.all(corners <= 0, axis=1)

    def shown_faces(self, keep):
        """(faces (k,3) int64 wound outward, cell (k,) int64 each face belongs to): the faces of
        kept cells that no other kept cell shares, i.e. the closed surface of the kept cells."""
        kept = np.flatnonzero(keep)
        # -1 (no cell across) indexes the appended False: a boundary face always shows.
        neighbour_kept = np.append(keep, False)[self.neighbours[kept]]
        row, corner = np.nonzero(~neighbour_kept)
        cell = kept[row]
        return self.cells[cell[:, None], FACE_CORNERS[corner]], cell

    def face_colors(self, cell, color_by):
        """(k,4) RGBA per shown face, from its cell: MIN_DIHEDRAL by dihedral bin, REGION by
        region marker."""
        if color_by == "MIN_DIHEDRAL":
            return dihedral_bin_colors()[self.cell_bin[cell]]
        if color_by == "REGION":
            return region_colors(self.regions)[np.searchsorted(self.regions, self.cell_markers[cell])]
        raise ValueError(f"colour mode must be MIN_DIHEDRAL or REGION, got {color_by!r}")

    def legend(self, color_by, region_names=None):
        """[(label, RGBA, number of cells of the whole mesh)] in the order of the colour scale.
        region_names {marker: name} labels the regions ("region 2: Cytosol")."""
        if color_by == "MIN_DIHEDRAL":
            counts = np.bincount(self.cell_bin, minlength=len(DIHEDRAL_BIN_EDGES) - 1)
            edges = DIHEDRAL_BIN_EDGES
            labels = [f"{lo:g}–{hi:g}°" for lo, hi in zip(edges[:-2], edges[1:-1])]
            labels.append(f"≥ {edges[-2]:g}°")      # up to the regular tet's 70.53°
            return [(label, color, int(n)) for label, color, n in
                    zip(labels, dihedral_bin_colors(), counts)]
        names = region_names or {}
        return [(region_label(int(m), names.get(int(m))), color, int(n)) for m, color, n in
                zip(self.regions, region_colors(self.regions), self.region_counts)]


def region_label(marker, name=None):
    return f"region {marker}: {name}" if name else f"region {marker}"


def compact(vertices, faces):
    """(vertices used by faces, faces renumbered into them): the cut object's own arrays."""
    used = np.zeros(len(vertices), dtype=bool)
    used[faces] = True
    renumber = np.cumsum(used) - 1
    return vertices[used], renumber[faces]
