#pragma once
// Quality of a tetrahedral mesh: dihedral angles, radius-edge ratio, radius ratio, volumes, slivers.
//
// Definitions (per cell with corners a, b, c, d):
// * dihedral angle at an edge: the interior angle between the two faces that share it (6 per cell);
// * radius-edge ratio: circumradius / shortest edge (TetGen's q bound; sqrt(6)/4 = 0.612 for the regular
//   tetrahedron, unbounded for needles, caps and slivers alike);
// * radius ratio: 3 * inradius / circumradius (1 for the regular tetrahedron, 0 for a flat one);
// * sliver: a cell whose minimum dihedral angle is below `sliver_min_dihedral` (degrees; defaults below) although
//   its radius-edge ratio is at most `sliver_max_radius_edge`: four well-spread vertices near a
//   common circle, the kind a radius-edge bound does not remove (S.-W. Cheng, T. K. Dey, H. Edelsbrunner,
//   M. A. Facello, S.-H. Teng, "Sliver exudation", J. ACM 47(5), 2000).
// Formulas: circumcentre and inradius as in J. R. Shewchuk, "What is a good linear finite element?" (2002).
#include <cstddef>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"

namespace gamer {

struct TetQualityOptions {
  int volume_bins = 20;                 // bins of the volume histogram (equal width, min..max volume)
  double sliver_min_dihedral = 5.0;     // degrees
  double sliver_max_radius_edge = 2.0;  // see the sliver definition above
  bool per_cell = false;                // also return the per-cell values
};

struct TetQualityReport {
  std::size_t num_cells = 0;
  std::size_t num_inverted = 0;         // cells with volume <= 0
  std::size_t num_slivers = 0;
  double min_dihedral = 0, max_dihedral = 0;          // degrees, over all cells
  double min_radius_edge = 0, max_radius_edge = 0, mean_radius_edge = 0;
  double min_radius_ratio = 0, mean_radius_ratio = 0;
  double min_volume = 0, max_volume = 0, total_volume = 0;
  std::vector<double> volume_bin_edges;   // volume_bins + 1 edges
  std::vector<std::size_t> volume_histogram;
  std::vector<std::size_t> dihedral_histogram;  // 18 bins of 10 degrees, all 6 angles of every cell
  // Per cell (only with per_cell):
  std::vector<double> cell_min_dihedral, cell_max_dihedral, cell_radius_edge, cell_radius_ratio, cell_volume;
};

// Returns the quality report of the cells of the mesh. Throws MeshError for an index out of range.
TetQualityReport tet_quality(const TetArrays& mesh, const TetQualityOptions& options = {});

}  // namespace gamer
