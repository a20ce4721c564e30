// Intersection guard of coarsening (see coarsen_guard.h).
#include "conditioning/coarsen_guard.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "gamer/analysis/intersections.h"
#include "gamer/mesh/geometry.h"

namespace gamer::coarsen_detail {

namespace {

// Groups of the end-of-pass check worth sharing between threads.
constexpr std::int64_t kParallelGroups = 256;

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

Aabb face_box(const SurfaceMesh& m, FaceId f) { return box_of(corners(m, f)); }

// The spokes of the faces around w as the mesh has them now, skipping faces that contain `skip`.
void mesh_spokes(const SurfaceMesh& m, Index w, Index skip, std::vector<Spoke>& out) {
  for_each_face_at(m, w, [&](FaceId f, Index p, Index q) {
    if (!has_vertex(m.vertices(f), skip)) out.push_back({p, q, position(m, p), position(m, q)});
  });
}

// Whether faces sharing a vertex are certified apart by the fan around one of their shared vertices
// (fan_embedded, cached per vertex in s.fan for the current positions).
bool shared_fan_embedded(const SurfaceMesh& m, const Triangle& a, const Triangle& b, CheckScratch& s) {
  for (Index w : a) {
    if (!has_vertex(b, w)) continue;
    if (s.fan[w] == 0) {
      s.spokes.clear();
      mesh_spokes(m, w, kInvalidIndex, s.spokes);
      s.fan[w] = fan_embedded(position(m, w), s.spokes) ? 1 : 2;
      s.fan_known.push_back(w);
    }
    if (s.fan[w] == 1) return true;
  }
  return false;
}

// Appends every face at one of the vertices `corners` once (from the first of its corners, in its own
// order, that is one of them, through its edge to the next corner), except faces at `skip`.
// is_corner(u): whether u is one of `corners`.
template <class IsCorner>
void faces_at(const SurfaceMesh& m, const std::vector<Index>& corners, IsCorner&& is_corner, Index skip,
              std::vector<Triangle>& out) {
  for (Index w : corners)
    for_each_face_at(m, w, [&](FaceId g, Index, Index) {
      const Triangle& t = m.vertices(g);
      if (has_vertex(t, skip)) return;
      for (Index u : t) {
        if (u == w) break;
        if (is_corner(u)) return;  // added from u
      }
      out.push_back(t);
    });
}

// Forgets the corners of the last patch_certified call.
void clear_corners(CheckScratch& s) {
  for (Index w : s.corners) s.is_corner[w] = 0;
  s.corners.clear();
}

// The patch of a group's owned faces: every face at one of their corners. True when it is certified
// embedded (patch_embedded.h). The corners stay marked (see in_patch) until the next call.
bool patch_certified(const SurfaceMesh& m, CheckScratch& s) {
  clear_corners(s);
  for (FaceId f : s.owned)
    for (Index w : m.vertices(f))
      if (!s.is_corner[w]) {
        s.is_corner[w] = 1;
        s.corners.push_back(w);
      }
  s.patch.clear();
  faces_at(m, s.corners, [&](Index u) { return s.is_corner[u] != 0; }, kInvalidIndex, s.patch);
  return patch_embedded(m, s.patch, s.patch_scratch);
}

// Whether face g is in the patch of the last patch_certified call.
bool in_patch(const SurfaceMesh& m, FaceId g, const CheckScratch& s) {
  const Triangle& t = m.vertices(g);
  return s.is_corner[t[0]] || s.is_corner[t[1]] || s.is_corner[t[2]];
}

bool on_link(const std::vector<Index>& link, Index u) { return std::find(link.begin(), link.end(), u) != link.end(); }

// The patch of a hole after its fill: its new faces (rows of link) and every other face at a link
// vertex, those of the removed vertex v excepted. True when it is certified embedded.
bool hole_patch_certified(const SurfaceMesh& m, Index v, const std::vector<Index>& link,
                          const std::vector<std::array<int, 3>>& triangles, CheckScratch& s) {
  s.patch.clear();
  for (const auto& t : triangles) s.patch.push_back({link[t[0]], link[t[1]], link[t[2]]});
  faces_at(m, link, [&](Index u) { return on_link(link, u); }, v, s.patch);
  return patch_embedded(m, s.patch, s.patch_scratch);
}

}  // namespace

bool fan_embedded(const Vec3& w, const std::vector<Spoke>& spokes, double* margin) {
  const std::size_t n = spokes.size();
  if (n < 3) return false;
  // One closed chain: every spoke's p is exactly one spoke's q, and no p repeats.
  for (std::size_t i = 0; i < n; ++i) {
    int as_p = 0, as_q = 0;
    for (const Spoke& t : spokes) {
      as_p += t.p == spokes[i].p;
      as_q += t.q == spokes[i].p;
    }
    if (as_p != 1 || as_q != 1) return false;
  }
  Vec3 normal = Vec3::Zero();
  for (const Spoke& t : spokes) normal += (t.at_p - w).cross(t.at_q - w);
  const double len = normal.norm();
  if (!(len > 0)) return false;
  normal /= len;
  const auto [e1, e2] = plane_axes(normal);
  // Winding number of the projected chain about w: signed crossings of the ray x > 0, y = 0 (the
  // half-open rule on y counts a point on the ray once for the two spokes that share it).
  int winding = 0;
  double drift = std::numeric_limits<double>::infinity();
  for (const Spoke& t : spokes) {
    const Vec3 dp = t.at_p - w, dq = t.at_q - w;
    const double px = dp.dot(e1), py = dp.dot(e2), qx = dq.dot(e1), qy = dq.dot(e2);
    const double cross = px * qy - py * qx;
    if (!(cross > 0 && cross * cross > 1e-18 * (px * px + py * py) * (qx * qx + qy * qy))) return false;
    winding += ray_crossing(px, py, qx, qy);
    if (margin) {
      // Moves of w, p and q that change dp and dq by at most D change cross by at most
      // D (|dp| + |dq|) + D^2; it stays above cross / 2 up to the positive root of that bound.
      const double sum = dp.norm() + dq.norm();
      drift = std::min(drift, cross / (sum + std::sqrt(sum * sum + 2 * cross)));
    }
  }
  if (winding != 1) return false;
  if (margin) *margin = 0.999 * drift;  // the factor: rounding in cross and the norms
  return true;
}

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

Index FaceGrid::bucket_of(const Aabb& box, int& level) const {
  const double extent = (box.hi - box.lo).maxCoeff();
  level = 0;
  while (level + 1 < kLevels && !(extent <= side_[level])) ++level;
  const double side = side_[level];
  const Vec3 c = box.center();
  return bucket(level, cell_coordinate(c.x(), side, kMaxCoordinate), cell_coordinate(c.y(), side, kMaxCoordinate),
                cell_coordinate(c.z(), side, kMaxCoordinate));
}

void FaceGrid::build(const SurfaceMesh& m, double cell) {
  for (int level = 0; level < kLevels; ++level) side_[level] = std::ldexp(cell, level);
  levels_used_ = 0;
  std::size_t buckets = 1024;
  while (buckets < m.size<2>()) buckets *= 2;
  mask_ = static_cast<Index>(buckets - 1);
  head_.assign(buckets, kInvalidIndex);
  pool_.clear();
  pool_.reserve(m.size<2>());
  faces_.assign(m.capacity<2>(), FaceRecord());
  m.for_each<2>([&](FaceId f) { update(m, f); });
}

void FaceGrid::unlink(Index b, Index e) {
  if (head_[b] == e) {
    head_[b] = pool_[e].next;
    return;
  }
  Index p = head_[b];
  while (pool_[p].next != e) p = pool_[p].next;
  pool_[p].next = pool_[e].next;
}

void FaceGrid::forget(FaceId f) {
  FaceRecord& r = faces_[f.index];
  if (r.bucket == kInvalidIndex) return;
  unlink(r.bucket, r.entry);
  r.bucket = kInvalidIndex;
}

void FaceGrid::update(const SurfaceMesh& m, FaceId f) {
  if (faces_.size() <= f.index) faces_.resize(std::max<std::size_t>(m.capacity<2>(), f.index + std::size_t(1)));
  FaceRecord& r = faces_[f.index];
  const Aabb box = face_box(m, f);
  int level = 0;
  const Index b = bucket_of(box, level);
  levels_used_ |= std::uint64_t(1) << level;
  if (r.bucket == b) {
    pool_[r.entry].box = box;
    return;
  }
  if (r.bucket != kInvalidIndex) unlink(r.bucket, r.entry);
  const Entry entry{box, f.index, head_[b]};
  if (r.entry == kInvalidIndex) {
    r.entry = static_cast<Index>(pool_.size());
    pool_.push_back(entry);
  } else {
    pool_[r.entry] = entry;
  }
  head_[b] = r.entry;
  r.bucket = b;
}

bool hole_meets_faces(const SurfaceMesh& m, FaceGrid& grid, Index v, const std::vector<Index>& link,
                      const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                      GuardScratch& guard_scratch) {
  CheckScratch& s = guard_scratch.threads[0];
  Aabb hole;
  for (const Vec3& x : points) hole.expand(x);
  s.near.clear();
  grid.for_each_overlap(hole, s.buckets, [&](FaceId g, const Aabb& box) {
    if (!has_vertex(m.vertices(g), v)) s.near.emplace_back(g, box);  // not the star the hole replaces
  });
  if (hole_patch_certified(m, v, link, triangles, s)) {
    // No two faces of the filled patch meet, and a face outside it has no link vertex.
    for (const auto& [g, g_box] : s.near) {
      const Triangle& tg = m.vertices(g);
      if (on_link(link, tg[0]) || on_link(link, tg[1]) || on_link(link, tg[2])) continue;
      for (const auto& t : triangles) {
        const std::array<Vec3, 3> p{points[t[0]], points[t[1]], points[t[2]]};
        if (g_box.overlaps(box_of(p)) &&
            predicates::faces_intersect(p, {link[t[0]], link[t[1]], link[t[2]]}, corners(m, g), tg))
          return true;
      }
    }
    return false;
  }
  // Fan of link vertex i after the fill (its faces without v, and the new faces at it), certified
  // lazily: 0 unknown, 1 embedded, 2 not.
  std::array<char, 64> fan_state{};
  auto fan_after_fill = [&](std::size_t i) {
    if (i >= fan_state.size()) return false;
    if (fan_state[i] == 0) {
      s.spokes.clear();
      mesh_spokes(m, link[i], v, s.spokes);
      for (const auto& t : triangles)
        for (int k = 0; k < 3; ++k)
          if (std::size_t(t[k]) == i) {
            const int a = t[(k + 1) % 3], b = t[(k + 2) % 3];
            s.spokes.push_back({link[a], link[b], points[a], points[b]});
          }
      fan_state[i] = fan_embedded(points[i], s.spokes) ? 1 : 2;
    }
    return fan_state[i] == 1;
  };
  for (const auto& t : triangles) {
    const Triangle names{link[t[0]], link[t[1]], link[t[2]]};
    const std::array<Vec3, 3> p{points[t[0]], points[t[1]], points[t[2]]};
    const Aabb box = box_of(p);
    for (const auto& [g, g_box] : s.near) {
      if (!g_box.overlaps(box)) continue;
      const Triangle& tg = m.vertices(g);
      bool certified = false;
      for (int k = 0; k < 3 && !certified; ++k) certified = has_vertex(tg, names[k]) && fan_after_fill(t[k]);
      if (!certified && predicates::faces_intersect(p, names, corners(m, g), tg)) return true;
    }
  }
  return false;
}

bool moves_make_intersections(const SurfaceMesh& m, FaceGrid& grid, const std::vector<Index>& moved,
                              const std::vector<Vec3>& old, const std::vector<Index>& group_starts, GuardScratch& gs) {
  gs.pairs.clear();
  if (gs.slot.size() < m.capacity<0>()) gs.slot.resize(m.capacity<0>(), kInvalidIndex);
  for (std::size_t i = 0; i < moved.size(); ++i) gs.slot[moved[i]] = static_cast<Index>(i);
  const std::vector<Index>& slot = gs.slot;
  // A face with moved corners is owned by the first of them in `moved` (its smallest row); a pair of
  // two such faces is tested once, by the owner of the one with the smaller (row, handle).
  auto owner_row = [&](FaceId f) {
    Index row = kInvalidIndex;
    for (Index u : m.vertices(f)) row = std::min(row, slot[u]);
    return row;
  };
  auto before = [&](Index u) -> const Vec3& { return slot[u] != kInvalidIndex ? old[slot[u]] : position(m, u); };
  // A pair that intersects now (unless certified by a fan they share) and did not before.
  auto test_pair = [&](FaceId f, FaceId g, CheckScratch& s) {
    const Triangle &tf = m.vertices(f), &tg = m.vertices(g);
    if (shared_fan_embedded(m, tf, tg, s) || !predicates::faces_intersect(corners(m, f), tf, corners(m, g), tg)) return;
    const std::array<Vec3, 3> bf{before(tf[0]), before(tf[1]), before(tf[2])};
    const std::array<Vec3, 3> bg{before(tg[0]), before(tg[1]), before(tg[2])};
    if (!predicates::faces_intersect(bf, tf, bg, tg)) s.pairs.emplace_back(f, g);
  };
  // One group: its faces (those owned by its rows), one grid query around them, the pair tests.
  auto check_group = [&](std::size_t k, CheckScratch& s) {
    const Index first = group_starts[k];
    const Index end = k + 1 < group_starts.size() ? group_starts[k + 1] : static_cast<Index>(moved.size());
    s.owned.clear();
    Aabb region;
    for (Index i = first; i < end; ++i)
      m.for_each_up(VertexId(moved[i]), [&](EdgeId e) {
        m.for_each_up(e, [&](FaceId f) {
          if (owner_row(f) != i || std::find(s.owned.begin(), s.owned.end(), f) != s.owned.end()) return;
          s.owned.push_back(f);
          for (Index w : m.vertices(f)) region.expand(position(m, w));
        });
      });
    if (s.owned.empty()) return;
    s.near.clear();
    grid.for_each_overlap(region, s.buckets, [&](FaceId g, const Aabb& box) { s.near.emplace_back(g, box); });
    if (patch_certified(m, s)) {
      // No two faces of the patch meet, and a face outside it shares no vertex with an owned face.
      for (const auto& [g, g_box] : s.near) {
        if (in_patch(m, g, s)) continue;
        const Index gr = owner_row(g);
        for (FaceId f : s.owned)
          if (gr > owner_row(f) && g_box.overlaps(face_box(m, f))) test_pair(f, g, s);  // else tested from g's side
      }
      return;
    }
    // Sorted by the low x of their boxes, so each face looks only at those that start before it ends
    // and, none being wider in x than the widest, start late enough to reach it.
    std::sort(s.near.begin(), s.near.end(), [](const auto& a, const auto& b) {
      return a.second.lo.x() < b.second.lo.x() || (a.second.lo.x() == b.second.lo.x() && a.first < b.first);
    });
    double widest = 0;
    for (const auto& entry : s.near) widest = std::max(widest, entry.second.hi.x() - entry.second.lo.x());
    for (FaceId f : s.owned) {
      const Index fr = owner_row(f);
      const Aabb fb = face_box(m, f);
      const auto first = std::partition_point(s.near.begin(), s.near.end(), [&](const auto& entry) {
        return entry.second.lo.x() < fb.lo.x() - widest;
      });
      for (auto it = first; it != s.near.end(); ++it) {
        const auto& [g, g_box] = *it;
        if (g_box.lo.x() > fb.hi.x()) break;
        if (g == f || !g_box.overlaps(fb)) continue;
        const Index gr = owner_row(g);
        if (gr < fr || (gr == fr && g < f)) continue;  // tested from g's side
        test_pair(f, g, s);
      }
    }
  };
  const std::int64_t groups = static_cast<std::int64_t>(group_starts.size());
  const int threads = groups >= kParallelGroups ? std::max(1, omp_get_max_threads()) : 1;
  if (gs.threads.size() < std::size_t(threads)) gs.threads.resize(std::size_t(threads));
  for (int t = 0; t < threads; ++t) {
    CheckScratch& s = gs.threads[std::size_t(t)];
    s.pairs.clear();
    if (s.fan.size() < m.capacity<0>()) s.fan.resize(m.capacity<0>(), 0);
    if (s.is_corner.size() < m.capacity<0>()) s.is_corner.resize(m.capacity<0>(), 0);
  }
#pragma omp parallel for num_threads(threads) schedule(dynamic, 32) if (threads > 1)
  for (std::int64_t k = 0; k < groups; ++k) check_group(static_cast<std::size_t>(k), gs.threads[std::size_t(omp_get_thread_num())]);
  // Every pair once (each is tested by one group); sorted, so the order is the thread count's no more.
  for (int t = 0; t < threads; ++t) {
    CheckScratch& s = gs.threads[std::size_t(t)];
    gs.pairs.insert(gs.pairs.end(), s.pairs.begin(), s.pairs.end());
    for (Index w : s.fan_known) s.fan[w] = 0;
    s.fan_known.clear();
    clear_corners(s);
  }
  std::sort(gs.pairs.begin(), gs.pairs.end());
  for (Index u : moved) gs.slot[u] = kInvalidIndex;
  return !gs.pairs.empty();
}

}  // namespace gamer::coarsen_detail
