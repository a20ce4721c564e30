#pragma once
// Repair of self-intersecting closed surfaces by cutting out the tangled faces and re-filling the
// holes, the remove-and-fill scheme of Attene ("A lightweight approach to repairing digitized
// polygon meshes", The Visual Computer 26, 2010); the fill is Liepa's (fill_holes.h).
// Segmented EM surfaces fold back on themselves where the segmentation pleats; such folds cross
// other faces, keep angles below 15 degrees through smoothing and coarsening (neither may move the
// shape), and TetGen refuses them.
//
// Defects: the faces of intersecting pairs (exact predicates, intersections.h) and, with
// pleat_angle > 0, the two faces of every pleat edge (their normals differ by more than
// pleat_angle degrees: the surface folds back on itself there). Each iteration i:
//   1. marks the intersecting faces and every face within rings + i vertex rings of them (a region
//      that keeps intersecting is cut wider each time), and the pleat faces themselves;
//   2. grows the marked set at every vertex where removing it would not leave exactly one kept and
//      one removed fan (a pinch, or two holes touching), so every hole is one simple loop;
//   3. keeps a region (faces joined across edges) that holds no intersecting face when it would
//      separate the surface (its rim touches two pieces larger than a speck): a ring of pleats
//      around a neck is left rather than cutting the neck;
//   4. removes the marked faces and the edges and vertices left without faces, then every piece
//      cut off by this (a component with a boundary and at most max_speck_faces faces); a whole
//      component that is tangled throughout is dropped the same way when it is a speck, otherwise
//      the repair fails;
//   5. fills every hole with fill_holes (refined to the surrounding edge length and faired); if a
//      hole cannot be filled the round is redone with one more ring (up to max_growth times),
//      then the repair fails.
// It stops when no defect is left, when a round would cut nothing, or after max_iterations, and
// reports what is left (pairs_after, pleat_faces_after); it never loops forever.
// Markers: the faces filling a hole take the marker of the removed region when all its faces had
// one marker, otherwise kUnmarked. Topology: a removed region that held a handle is filled with a
// disc, so the genus can drop (euler_before / euler_after say so); a region of intersecting faces
// that separates the surface splits it.
//
// Work happens on a copy: the mesh is replaced only on success. A surface without defects is left
// exactly as it was. Otherwise the result is compacted (vertex and face handles 0..n-1 in handle
// order) and keeps the domain settings.
#include <cstddef>
#include <vector>

#include "gamer/mesh/surface_mesh.h"

namespace gamer {

struct RepairIntersectionsOptions {
  int rings = 1;                        // vertex rings cut around each intersecting face, 0..10
  double pleat_angle = 120;             // degrees, 0..180: also cut pleats (0 = intersections only)
  int max_iterations = 8;               // find-cut-fill rounds, >= 1
  int max_growth = 4;                   // extra rings tried when a hole cannot be filled, >= 0
  std::size_t max_speck_faces = 50;     // cut-off pieces with at most this many faces are dropped
                                        // (0 = none dropped)
  std::size_t max_hole_edges = 100000;  // passed to fill_holes; a larger hole makes the repair fail
  ProgressCallback progress;            // per iteration; returning false throws Cancelled (mesh unchanged)
};

struct RepairIntersectionsStats {
  std::size_t pairs_before = 0, pairs_after = 0;              // intersecting face pairs
  std::size_t pleat_faces_before = 0, pleat_faces_after = 0;  // faces at a pleat edge
  std::size_t faces_before = 0, faces_after = 0;
  std::size_t faces_removed = 0, faces_added = 0;             // summed over the iterations
  std::size_t vertices_removed = 0, vertices_added = 0;
  std::size_t holes_filled = 0;
  std::size_t specks_dropped = 0;      // cut-off pieces removed
  std::size_t pleat_regions_kept = 0;  // pleat regions of the last round left because they separate
  std::size_t iterations = 0;          // rounds that cut and filled
  double volume_before = 0, volume_after = 0;   // signed volume
  long long euler_before = 0, euler_after = 0;  // Euler characteristic
  std::vector<Index> faces_left;  // faces of the result still in an intersecting pair, sorted
};

// Throws MeshError with the mesh unchanged: for invalid options; for an input with defects that is
// not closed, not manifold or not consistently oriented; when a hole cannot be filled (the result
// would not be closed), the result would not be manifold, a component larger than a speck would be
// cut away whole, or no face would be left. Throws Cancelled when progress returns false.
RepairIntersectionsStats repair_self_intersections(SurfaceMesh& mesh, const RepairIntersectionsOptions& options = {});

}  // namespace gamer
