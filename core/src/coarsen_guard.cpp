// Intersection guard of coarsening (see coarsen_guard.h).
#include "coarsen_guard.h"

#include <algorithm>
#include <cmath>

#include "gamer/geometry.h"
#include "gamer/intersections.h"

namespace gamer::coarsen_detail {

namespace {

bool has_vertex(const Triangle& t, Index v) { return t[0] == v || t[1] == v || t[2] == v; }

// Integer cell coordinate of x / side, clamped (a non-finite position goes to cell 0).
std::int64_t cell_coordinate(double x, double side, double limit) {
  const double c = std::floor(x / side);
  return std::isfinite(c) ? static_cast<std::int64_t>(std::clamp(c, -limit, limit)) : 0;
}

Aabb box_of(const std::array<Vec3, 3>& p) {
  Aabb b;
  for (const Vec3& x : p) b.expand(x);
  return b;
}

}  // namespace

Index FaceGrid::bucket(int level, std::int64_t x, std::int64_t y, std::int64_t z) const {
  // A 64-bit mix of the cell's coordinates and level (splitmix64 finaliser): neighbouring cells
  // land in unrelated buckets.
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull ^ static_cast<std::uint64_t>(level);
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 31;
  return static_cast<Index>(h) & mask_;
}

Index FaceGrid::bucket_of(const SurfaceMesh& m, FaceId f, int& level) const {
  Aabb box;
  for (Index u : m.vertices(f)) box.expand(position(m, u));
  const double extent = (box.hi - box.lo).maxCoeff();
  level = 0;
  while (level + 1 < kLevels && !(extent <= std::ldexp(cell_, level))) ++level;
  const double side = std::ldexp(cell_, level);
  const Vec3 c = box.center();
  return bucket(level, cell_coordinate(c.x(), side, kMaxCoordinate), cell_coordinate(c.y(), side, kMaxCoordinate),
                cell_coordinate(c.z(), side, kMaxCoordinate));
}

void FaceGrid::link(Index f, Index b) {
  pool_.push_back({f, head_[b]});
  head_[b] = static_cast<Index>(pool_.size() - 1);
  registered_[f] = b;
}

void FaceGrid::build(const SurfaceMesh& m, double cell) {
  cell_ = cell;
  levels_used_ = 0;
  std::size_t buckets = 1024;
  while (buckets < m.size<2>()) buckets *= 2;
  mask_ = static_cast<Index>(buckets - 1);
  head_.assign(buckets, kInvalidIndex);
  pool_.clear();
  pool_.reserve(m.size<2>() + m.size<2>() / 2);
  registered_.assign(m.capacity<2>(), kInvalidIndex);
  seen_.assign(m.capacity<2>(), 0u);
  stamp_ = 0;
  m.for_each<2>([&](FaceId f) { update(m, f); });
}

void FaceGrid::update(const SurfaceMesh& m, FaceId f) {
  if (registered_.size() <= f.index) {
    const std::size_t n = std::max<std::size_t>(m.capacity<2>(), f.index + std::size_t(1));
    registered_.resize(n, kInvalidIndex);
    seen_.resize(n, 0u);
  }
  int level = 0;
  const Index b = bucket_of(m, f, level);
  levels_used_ |= std::uint64_t(1) << level;
  if (registered_[f.index] != b) link(f.index, b);
}

bool hole_meets_faces(const SurfaceMesh& m, FaceGrid& grid, Index v, const std::vector<Index>& link,
                      const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                      GuardScratch& s) {
  Aabb hole;
  for (const Vec3& x : points) hole.expand(x);
  s.near.clear();
  grid.for_each_overlap(m, hole, [&](FaceId g, const Aabb& box) {
    if (!has_vertex(m.vertices(g), v)) s.near.emplace_back(g, box);  // not the star the hole replaces
  });
  for (const auto& t : triangles) {
    const Triangle names{link[t[0]], link[t[1]], link[t[2]]};
    const std::array<Vec3, 3> p{points[t[0]], points[t[1]], points[t[2]]};
    const Aabb box = box_of(p);
    for (const auto& [g, g_box] : s.near)
      if (g_box.overlaps(box) && predicates::faces_intersect(p, names, corners(m, g), m.vertices(g))) return true;
  }
  return false;
}

bool moves_make_intersections(const SurfaceMesh& m, FaceGrid& grid, const std::vector<Index>& moved,
                              const std::vector<Vec3>& old, const std::vector<Index>& group_starts, GuardScratch& s) {
  s.pairs.clear();
  if (s.slot.size() < m.capacity<0>()) s.slot.resize(m.capacity<0>(), kInvalidIndex);
  for (std::size_t i = 0; i < moved.size(); ++i) s.slot[moved[i]] = static_cast<Index>(i);
  // A face with moved corners is owned by the first of them in `moved` (its smallest row); a pair of
  // two such faces is tested once, by the owner of the one with the smaller (row, handle).
  auto owner_row = [&](FaceId f) {
    Index row = kInvalidIndex;
    for (Index u : m.vertices(f)) row = std::min(row, s.slot[u]);
    return row;
  };
  auto before = [&](Index u) -> const Vec3& { return s.slot[u] != kInvalidIndex ? old[s.slot[u]] : position(m, u); };
  for (std::size_t k = 0; k < group_starts.size(); ++k) {
    const Index first = group_starts[k];
    const Index end = k + 1 < group_starts.size() ? group_starts[k + 1] : static_cast<Index>(moved.size());
    // The group's faces (those owned by its rows) and the box around them: one grid query per group.
    s.owned.clear();
    Aabb region;
    for (Index i = first; i < end; ++i)
      m.for_each_up(VertexId(moved[i]), [&](EdgeId e) {
        m.for_each_up(e, [&](FaceId f) {
          const Index row = owner_row(f);
          if (row != i || std::find(s.owned.begin(), s.owned.end(), f) != s.owned.end()) return;
          s.owned.push_back(f);
          for (Index w : m.vertices(f)) region.expand(position(m, w));
        });
      });
    if (s.owned.empty()) continue;
    s.near.clear();
    grid.for_each_overlap(m, region, [&](FaceId g, const Aabb& box) { s.near.emplace_back(g, box); });
    for (FaceId f : s.owned) {
      const Index fr = owner_row(f);
      const Triangle& tf = m.vertices(f);
      const std::array<Vec3, 3> pf = corners(m, f);
      const Aabb fb = box_of(pf);
      for (const auto& [g, g_box] : s.near) {
        if (g == f || !g_box.overlaps(fb)) continue;
        const Index gr = owner_row(g);
        if (gr < fr || (gr == fr && g < f)) continue;  // tested from g's side
        const Triangle& tg = m.vertices(g);
        if (!predicates::faces_intersect(pf, tf, corners(m, g), tg)) continue;
        const std::array<Vec3, 3> bf{before(tf[0]), before(tf[1]), before(tf[2])};
        const std::array<Vec3, 3> bg{before(tg[0]), before(tg[1]), before(tg[2])};
        if (!predicates::faces_intersect(bf, tf, bg, tg)) s.pairs.emplace_back(f, g);
      }
    }
  }
  for (Index u : moved) s.slot[u] = kInvalidIndex;
  return !s.pairs.empty();
}

}  // namespace gamer::coarsen_detail
