#pragma once
// Did a tetrahedralization reach the quality bounds it was asked for? TetGen's q switch takes a radius-edge
// bound and a minimum dihedral angle, but neither is a guarantee: with Keep Input Surface (Y) TetGen may not
// split the input faces, so tets that lean on the surface keep what the surface gives them, and the dihedral
// bound is only a target of TetGen's optimisation pass (flips and vertex smoothing, O<level>) wherever it is
// (H. Si, "TetGen, a Delaunay-based quality tetrahedral mesh generator", ACM TOMS 41(2), 2015, sections 3-4).
// check_tet_bounds measures the result and says, in words, whether the bounds hold, where they do not and why.
#include <cstddef>
#include <string>

#include "gamer/mesh/mesh_arrays.h"

namespace gamer {

struct TetBoundsReport {
  double asked_min_dihedral = 0;        // degrees; 0 = no bound asked
  double asked_max_radius_edge = 0;     // 0 = no bound asked
  double min_dihedral = 0;              // degrees, over all cells
  double max_radius_edge = 0;
  std::size_t cells_below_dihedral = 0;     // cells whose smallest dihedral angle is below the asked one
  std::size_t cells_above_radius_edge = 0;  // cells whose radius-edge ratio is above the asked one
  std::size_t bad_cells_on_surface = 0;     // of the cells that miss a bound: those with a vertex on a
                                            // boundary or interface face (mesh.faces)
  std::size_t bad_cells_all_on_surface = 0; // of those, the ones whose four vertices all are (no interior
                                            // vertex that TetGen's smoothing could move)
  std::size_t worst_cell = 0;               // the cell with the smallest dihedral angle (the largest
                                            // radius-edge ratio when only that bound is missed)
  Vec3 worst_centroid = Vec3::Zero();
  bool met = true;                          // both asked bounds hold on every cell
  std::string message;                      // empty when met; otherwise what, where and why, in words
};

// Measures the cells of `mesh` against the bounds (a bound <= 0 is not checked). mesh.faces must list the
// boundary and interface faces (as tetrahedralize returns them) so that cells leaning on the surface can be
// told apart; `surface_kept` says whether TetGen ran with Keep Input Surface (Y), which is then named as the
// cause for them. One pass over the cells, O(cells + faces). Throws MeshError for an index out of range.
TetBoundsReport check_tet_bounds(const TetArrays& mesh, double min_dihedral, double max_radius_edge,
                                 bool surface_kept);

}  // namespace gamer
