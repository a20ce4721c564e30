#pragma once
// Anisotropic normal smoothing (GAMer 2, Lee et al., Biophys. J. 2020, and its algorithm notes;
// after Yu, Holst, Cheng, McCammon, J. Mol. Graph. Model. 26, 2008): face normals are averaged over
// the edge-adjacent faces with weights e^{k n_i . n_j} (normals that already agree count more, so
// creases are kept), then every free vertex is rotated about the opposite edge of each of its faces
// so that the face's normal turns to the averaged one, and moves to the area-weighted mean of those
// rotated positions.
// Differences from the original: Jacobi updates (all moves from the same old positions; the result
// does not depend on the number of threads or on vertex order); the rotation angle is that of the
// averaged normal projected onto the plane the face normal can turn in; the mask is honoured;
// neighbours across an inconsistently oriented edge count with their normal reversed.
// Implementation: one 64-byte record per face (normal, averaged normal, area, smallest-angle
// cosine, so the guard's "before" values are not recomputed per vertex); the rotation by
// Rodrigues' formula from the cosine and sine of the angle (no trigonometric calls); the guard
// takes one square root per face and stops at the first face that fails.
// With guard, a move that would make the smallest angle of the vertex's faces smaller, their area
// more than 1 % larger, or turn one of them by more than 30 degrees, is halved (twice) or dropped,
// so slivers are not made worse, sliver normals (which can point anywhere) cannot throw a vertex
// off the surface, and a star cannot fold onto itself (one pass turns faces by a few degrees).
// With guard_intersections, the moves of a pass that make two faces intersect that did not are
// shortened to a half, a quarter, then put back, as in smooth_surface (move_guard.h).
// Fixed vertices: boundary, non-manifold, isolated and unselected ones.
#include <cstddef>
#include <vector>

#include "gamer/mesh/surface_mesh.h"
#include "gamer/types.h"

namespace gamer {

struct NormalSmoothOptions {
  double anisotropy = 1.0;  // k in e^{k n_i.n_j}; 0 = plain average; >= 0
  int iterations = 1;       // passes, >= 0
  bool guard = true;        // a move may not shrink the smallest angle around its vertex, grow its
                            // faces' area by over 1 % or turn one by over 30 degrees (else half,
                            // a quarter, or no move);
                            // false = as the original
  bool guard_intersections = true;  // no new self-intersections: smooth_surface's guard (smooth.h) after each pass
};

struct NormalSmoothStats {
  int iterations = 0;
  std::size_t free_vertices = 0;
  std::size_t vertices_moved = 0;
  std::size_t moves_put_back = 0;  // moves shortened or undone by the intersection guard, over all passes
  double max_displacement = 0;
  double min_angle_before = 0, max_angle_before = 0;  // degrees, over every face
  double min_angle_after = 0, max_angle_after = 0;
};

// Throws MeshError naming the first invalid field (what normal_smooth checks first).
void check_options(const NormalSmoothOptions& options);

// mask (optional): indexed by vertex handle (size >= capacity<0>()); true = selected, may move.
// progress: called after every pass; returning false restores the input and throws Cancelled.
// Throws MeshError for invalid options or a mask of the wrong size, before changing anything.
NormalSmoothStats normal_smooth(SurfaceMesh& mesh, const NormalSmoothOptions& options = {},
                                const std::vector<bool>* mask = nullptr, const ProgressCallback& progress = {});

}  // namespace gamer
