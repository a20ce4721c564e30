// Whether a tetrahedralization reached the asked quality bounds, and if not where and why (see
// gamer/tetrahedralization/tet_bounds.h).
#include "gamer/tetrahedralization/tet_bounds.h"

#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "gamer/error.h"
#include "mesh/parallel_schedule.h"
#include "tetrahedralization/tet_cell_shape.h"

namespace gamer {
namespace {

std::string fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

std::string point_text(const Vec3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

// What one thread found in its share of the cells.
struct BoundsShare {
  double min_dihedral = 180.0, max_radius_edge = 0.0;
  std::size_t below = 0, above = 0, bad = 0, on_surface = 0, all_on_surface = 0;
  double worst_score = -1;
  std::size_t worst_cell = 0;
  Vec3 worst_centroid = Vec3::Zero();
};

std::string tets(std::size_t n) { return std::to_string(n) + (n == 1 ? " tet" : " tets"); }

// The sentence of TetBoundsReport::message; only called when a bound is missed.
std::string explain(const TetBoundsReport& r, std::size_t bad_cells, bool surface_kept) {
  std::string what;
  if (r.cells_below_dihedral)
    what = "min dihedral angle " + fixed(r.min_dihedral, 2) + " deg < the asked " + fixed(r.asked_min_dihedral, 2) +
           " deg in " + tets(r.cells_below_dihedral);
  if (r.cells_above_radius_edge)
    what += std::string(what.empty() ? "" : "; ") + "radius-edge ratio up to " + fixed(r.max_radius_edge, 3) +
            " > the asked " + fixed(r.asked_max_radius_edge, 3) + " in " + tets(r.cells_above_radius_edge);
  std::string msg = "the mesh misses the asked quality bounds: " + what + " (worst: cell " +
                    std::to_string(r.worst_cell) + " at " + point_text(r.worst_centroid) + "). ";
  const std::size_t inside = bad_cells - r.bad_cells_on_surface;
  if (r.bad_cells_on_surface) {
    msg += std::to_string(r.bad_cells_on_surface) + " of the " + tets(bad_cells) +
           " have a vertex on a boundary or interface surface (" + std::to_string(r.bad_cells_all_on_surface) +
           " all four)";
    msg += surface_kept ? ", where Keep Input Surface (TetGen Y) lets TetGen add no points: improve the surface "
                          "triangles there (small angles between neighbouring faces leave no room) or lower "
                          "optimization_max_dihedral. Turning Y off lets TetGen split the surface, but gave more "
                          "such tets on our test surfaces, not fewer (docs/tetrahedralization.md)"
                        : ", where TetGen's optimisation could not raise them: improve the surface triangles "
                          "there or lower optimization_max_dihedral";
    msg += inside ? "; " : ".";
  }
  if (inside)
    msg += std::to_string(inside) + (r.bad_cells_on_surface ? "" : " of the " + tets(bad_cells)) +
           " lie inside, where TetGen treats the bounds as targets of its optimisation pass, not guarantees: "
           "lower optimization_max_dihedral (TetGen o/) or raise optimization_level.";
  return msg;
}

}  // namespace

TetBoundsReport check_tet_bounds(const TetArrays& mesh, double min_dihedral, double max_radius_edge,
                                 bool surface_kept) {
  TetBoundsReport r;
  r.asked_min_dihedral = std::max(0.0, min_dihedral);
  r.asked_max_radius_edge = std::max(0.0, max_radius_edge);
  const std::size_t nv = mesh.vertices.size();
  std::vector<char> on_surface(nv, 0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (const Index v : mesh.faces[f]) {
      if (v >= nv)
        throw MeshError("check_tet_bounds: face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                        " of " + std::to_string(nv));
      on_surface[v] = 1;
    }
  const std::size_t nc = mesh.cells.size();
  // In cell order first, so that the message names the first bad cell: the parallel loop may not throw.
  for (std::size_t c = 0; c < nc; ++c)
    for (const Index v : mesh.cells[c])
      if (v >= nv)
        throw MeshError("check_tet_bounds: cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) +
                        " of " + std::to_string(nv));
  // Each thread sums its own share of the cells (dynamic chunks, taken in increasing order); the shares
  // merged below give what one thread gives.
  std::vector<BoundsShare> shares(static_cast<std::size_t>(omp_get_max_threads()));
  const auto cells = static_cast<std::int64_t>(nc);
#pragma omp parallel
  {
    BoundsShare& my = shares[std::size_t(omp_get_thread_num())];
#pragma omp for schedule(dynamic, kBusyCoreChunk)
    for (std::int64_t c = 0; c < cells; ++c) {
      Vec3 p[4];
      int on = 0;  // corners on the surface
      for (int k = 0; k < 4; ++k) {
        p[k] = mesh.vertices[mesh.cells[c][k]];
        on += on_surface[mesh.cells[c][k]] != 0;
      }
      const detail::CellShape s = detail::cell_shape(p);
      my.min_dihedral = std::min(my.min_dihedral, s.min_dihedral);
      my.max_radius_edge = std::max(my.max_radius_edge, s.radius_edge);
      const bool low = r.asked_min_dihedral > 0 && s.min_dihedral < r.asked_min_dihedral;
      const bool long_ = r.asked_max_radius_edge > 0 && s.radius_edge > r.asked_max_radius_edge;
      my.below += low;
      my.above += long_;
      if (!low && !long_) continue;
      ++my.bad;
      my.on_surface += on > 0;
      my.all_on_surface += on == 4;
      // Any dihedral miss (score >= 1) ranks above every radius-edge-only miss (score < 1).
      const double score = low ? 1.0 + (r.asked_min_dihedral - s.min_dihedral)
                               : 1.0 - r.asked_max_radius_edge / s.radius_edge;
      if (score > my.worst_score) {
        my.worst_score = score;
        my.worst_cell = std::size_t(c);
        my.worst_centroid = 0.25 * (p[0] + p[1] + p[2] + p[3]);
      }
    }
  }
  r.min_dihedral = nc ? 180.0 : 0.0;
  double worst_score = -1;  // how far the worst cell misses: dihedral deficit first, then radius-edge excess
  std::size_t bad = 0;
  for (const BoundsShare& my : shares) {
    if (nc) r.min_dihedral = std::min(r.min_dihedral, my.min_dihedral);
    r.max_radius_edge = std::max(r.max_radius_edge, my.max_radius_edge);
    r.cells_below_dihedral += my.below;
    r.cells_above_radius_edge += my.above;
    bad += my.bad;
    r.bad_cells_on_surface += my.on_surface;
    r.bad_cells_all_on_surface += my.all_on_surface;
    // The worst cell of one thread is the first of its worst; of equally bad ones the first cell wins.
    if (my.worst_score > worst_score || (my.worst_score == worst_score && my.bad && my.worst_cell < r.worst_cell)) {
      worst_score = my.worst_score;
      r.worst_cell = my.worst_cell;
      r.worst_centroid = my.worst_centroid;
    }
  }
  r.met = bad == 0;
  if (!r.met) r.message = explain(r, bad, surface_kept);
  return r;
}

}  // namespace gamer
