#pragma once
// Intersection guard of coarsening (coarsen.h, guard_intersections): a spatial index of the faces
// that follows every change a pass makes, and the checks of its two kinds of change against it: a
// hole's new faces (before they are made), and the end-of-pass move of the holes' rims (volume
// restoring and local smoothing together, after it is made, so its repairs can put corners back).
//
// Why its own index and not a BVH: a pass removes thousands of vertices one after the other and
// each removal is checked against what the pass has made so far, so the index must take new and
// moved faces at once; and building a tree over every face was most of the guard's cost (one pass
// on the 100k-face benchmark sphere: a 25-40 ms build for a 90 ms pass).
//
// FaceGrid is a loose hierarchical hash grid: a face whose box has its longest side <= cell * 2^L
// (smallest such L) is stored once, in the level-L cell (side cell * 2^L) that holds its box centre,
// so its box lies within half a cell of that centre. A box query looks, at each level in use, at the
// cells whose centre could belong to a face overlapping the box. Cells are hashed into buckets, each
// a linked list of entries that hold their face's box, so a query reads the entries and nothing else.
// A face made or moved is unlinked from its old bucket and linked into its new one in its own entry,
// so a bucket holds each of its faces exactly once and a query meets each face once.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "conditioning/patch_embedded.h"
#include "gamer/analysis/bvh.h"
#include "gamer/mesh/surface_mesh.h"

namespace gamer::coarsen_detail {

class FaceGrid {
 public:
  // Indexes every live face of m; cell: side of the finest cells (> 0, e.g. the mean edge length).
  void build(const SurfaceMesh& m, double cell);
  // Face f was made or its corners moved: index it where it is now.
  void update(const SurfaceMesh& m, FaceId f);
  // Face f is about to be removed from the mesh: it is no longer found.
  void forget(FaceId f);
  // Calls visit(FaceId g, const Aabb& box_of_g) once for every live face whose box overlaps `box`.
  // buckets: scratch. Reads only, so threads may query at once (each with its own scratch).
  template <class Visit>
  void for_each_overlap(const Aabb& box, std::vector<Index>& buckets, Visit&& visit) const;

 private:
  struct Entry {
    Aabb box;
    Index face, next;
  };
  static constexpr int kLevels = 48;
  static constexpr double kMaxCoordinate = 1e15;  // cell coordinates beyond this (or NaN) are clamped
  // Where a face handle is registered (kInvalidIndex: nowhere) and its entry, kept when the face is
  // forgotten so that the handle's next face reuses it.
  struct FaceRecord {
    Index bucket = kInvalidIndex;
    Index entry = kInvalidIndex;
  };
  // Bucket of a face with this box, and its level.
  Index bucket_of(const Aabb& box, int& level) const;
  Index bucket(int level, std::int64_t x, std::int64_t y, std::int64_t z) const;
  void unlink(Index bucket, Index entry);

  std::array<double, kLevels> side_{};  // cell side per level: cell * 2^level
  Index mask_ = 0;
  std::uint64_t levels_used_ = 0;
  std::vector<Index> head_;  // bucket -> first entry
  std::vector<Entry> pool_;
  std::vector<FaceRecord> faces_;  // per face handle
};

// Scratch of the checks, reused across calls (per-vertex slots reset after each use).
// One face around a vertex w, by its other two corners in winding order (w, p, q).
struct Spoke {
  Index p, q;
  Vec3 at_p, at_q;
};

// True when the faces around w (spokes) form one closed fan that, projected onto the plane of its
// mean normal, turns exactly once around w with every triangle positively oriented (by a margin far
// above rounding). Then their projections are angular sectors that tile the turn once, so two of them
// meet only in w and in a shared edge, with their other points on opposite sides: no pair of faces
// sharing w intersects under the adjacency rules of intersections.h. This certificate replaces the
// exact test of each such pair (most pairs around a smooth patch). margin (when given, on success):
// how far w and, together, any of its neighbours may still move (the sum of the two displacements)
// with every projected triangle keeping at least half its orientation in the same plane; the
// winding number cannot change while none degenerates, so the fan stays embedded under such moves.
bool fan_embedded(const Vec3& w, const std::vector<Spoke>& spokes, double* margin = nullptr);

// Scratch of one thread of the checks.
struct CheckScratch {
  std::vector<std::pair<FaceId, Aabb>> near;
  std::vector<Index> buckets;
  std::vector<char> fan;         // vertex handle -> 0 unknown, 1 fan embedded, 2 not
  std::vector<Index> fan_known;  // the handles whose `fan` entry is set
  std::vector<Spoke> spokes;
  std::vector<FaceId> owned;
  std::vector<std::pair<FaceId, FaceId>> pairs;
  // The patch of a group (every face at a corner of an owned face): those corners, and per vertex
  // handle whether it is one of them (1; reset from `corners`), the patch's triangles.
  std::vector<Index> corners;
  std::vector<char> is_corner;
  std::vector<Triangle> patch;
  PatchScratch patch_scratch;
};

struct GuardScratch {
  std::vector<Index> slot;  // vertex handle -> row of `moved` (kInvalidIndex)
  std::vector<CheckScratch> threads{1};
  std::vector<std::pair<FaceId, FaceId>> pairs;  // moves_make_intersections' result
};

// True when a new face of a re-triangulated hole meets a face outside the star of v (the removed
// vertex) under the adjacency rules of intersections.h. link: the hole's vertex names, points their
// positions (as m has them), triangles rows of link. The grid must hold every face as it is now.
// When the patch of the filled hole (the new faces and every other face at a link vertex) is
// certified embedded (patch_embedded.h), only the faces found outside it are tested; otherwise each
// pair, those sharing a link vertex certified by the fan around it where they can be.
bool hole_meets_faces(const SurfaceMesh& m, FaceGrid& grid, Index v, const std::vector<Index>& link,
                      const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                      GuardScratch& s);

// The vertices `moved` were at `old` (same order) and are now where m has them; the grid holds every
// face as it is now. Fills s.pairs with the pairs of faces, one of them incident to a moved vertex,
// that intersect now but did not at the old positions (each pair once, in a deterministic order).
// Returns whether there is any. group_starts: rows of `moved` where a group of nearby vertices (one
// hole's rim) starts, the first 0; each group makes one grid query around its faces. When the patch of
// a group (every face at a corner of a face it moved) is certified embedded (patch_embedded.h), only
// the faces found outside it are tested; otherwise every pair, those sharing a vertex certified by
// fan_embedded where they can be. The groups are checked in parallel (OpenMP) when there are many;
// the result does not depend on the thread count.
bool moves_make_intersections(const SurfaceMesh& m, FaceGrid& grid, const std::vector<Index>& moved,
                              const std::vector<Vec3>& old, const std::vector<Index>& group_starts, GuardScratch& s);

template <class Visit>
void FaceGrid::for_each_overlap(const Aabb& box, std::vector<Index>& buckets, Visit&& visit) const {
  auto walk = [&](Index b) {
    for (Index e = head_[b]; e != kInvalidIndex; e = pool_[e].next)
      if (pool_[e].box.overlaps(box)) visit(FaceId(pool_[e].face), pool_[e].box);
  };
  buckets.clear();
  for (int level = 0; level < kLevels; ++level) {
    if (!(levels_used_ >> level & 1u)) continue;
    const double side = side_[level];
    // Cell range per axis, counted in doubles first so that a huge (or non-finite) box cannot
    // overflow the integer coordinates: such a box walks every bucket once instead.
    double lo_d[3], hi_d[3], cells = 1;
    for (int k = 0; k < 3; ++k) {
      lo_d[k] = std::floor((box.lo[k] - 0.5 * side) / side);
      hi_d[k] = std::floor((box.hi[k] + 0.5 * side) / side);
      cells *= hi_d[k] - lo_d[k] + 1;
      if (!(std::abs(lo_d[k]) < kMaxCoordinate && std::abs(hi_d[k]) < kMaxCoordinate)) cells = HUGE_VAL;
    }
    if (!(cells <= double(head_.size()))) {
      for (Index b = 0; b < head_.size(); ++b) walk(b);
      return;
    }
    const auto x0 = static_cast<std::int64_t>(lo_d[0]), x1 = static_cast<std::int64_t>(hi_d[0]);
    const auto y0 = static_cast<std::int64_t>(lo_d[1]), y1 = static_cast<std::int64_t>(hi_d[1]);
    const auto z0 = static_cast<std::int64_t>(lo_d[2]), z1 = static_cast<std::int64_t>(hi_d[2]);
    for (std::int64_t x = x0; x <= x1; ++x)
      for (std::int64_t y = y0; y <= y1; ++y)
        for (std::int64_t z = z0; z <= z1; ++z) {
          const Index b = bucket(level, x, y, z);
          if (head_[b] != kInvalidIndex) buckets.push_back(b);  // most cells near a surface are empty
        }
  }
  // Cells of different levels (or far apart) may share a bucket: each bucket is walked once.
  std::sort(buckets.begin(), buckets.end());
  buckets.erase(std::unique(buckets.begin(), buckets.end()), buckets.end());
  for (Index b : buckets) walk(b);
}

}  // namespace gamer::coarsen_detail

