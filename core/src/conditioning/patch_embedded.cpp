// Certificate that a patch of triangles does not intersect itself (see patch_embedded.h).
#include "conditioning/patch_embedded.h"

#include <algorithm>
#include <cmath>

#include "gamer/mesh/geometry.h"

namespace gamer::coarsen_detail {

namespace {

using Point = std::array<double, 2>;

// Margins, relative to the patch's extent L (the largest distance from its first vertex): the
// projected coordinates are within a few 1e-16 L of the exact projection, so a 2D cross or dot product
// of edges (at most 4 L^2) is within about 1e-14 L^2 of its exact value, and a coordinate gap within
// about 1e-15 L.
constexpr double kAreaMargin = 1e-12;  // times L^2
constexpr double kGapMargin = 1e-12;   // times L

double cross(const Point& o, const Point& a, const Point& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Segments pq and rs (sharing no end) are certified apart: their boxes are apart, or one lies
// strictly on one side of the other's line.
bool segments_apart(const Point& p, const Point& q, const Point& r, const Point& s, double area, double gap) {
  for (int k = 0; k < 2; ++k)
    if (std::min(p[k], q[k]) > std::max(r[k], s[k]) + gap || std::min(r[k], s[k]) > std::max(p[k], q[k]) + gap)
      return true;
  const double r_side = cross(p, q, r), s_side = cross(p, q, s);
  if ((r_side > area && s_side > area) || (r_side < -area && s_side < -area)) return true;
  const double p_side = cross(r, s, p), q_side = cross(r, s, q);
  return (p_side > area && q_side > area) || (p_side < -area && q_side < -area);
}

// Consecutive boundary segments pq and qr meet only in q: they turn, or go on forwards.
bool corner_apart(const Point& p, const Point& q, const Point& r, double area) {
  if (std::abs(cross(p, q, r)) > area) return true;
  return (q[0] - p[0]) * (r[0] - q[0]) + (q[1] - p[1]) * (r[1] - q[1]) > area;
}

// The boundary loop turns once around the centroid of its corners, every segment seen from it
// strictly anticlockwise: then each ray from the centroid meets it once, so it is a simple polygon
// (star-shaped). Most patches around a hole are; the others go through the pairwise test.
bool star_shaped(const PatchScratch& s, double area) {
  Point c{0, 0};
  for (Index r : s.loop) {
    c[0] += s.uv[r][0];
    c[1] += s.uv[r][1];
  }
  c[0] /= double(s.loop.size());
  c[1] /= double(s.loop.size());
  int winding = 0;
  for (std::size_t i = 0; i < s.loop.size(); ++i) {
    const Point& p = s.uv[s.loop[i]];
    const Point& q = s.uv[s.loop[(i + 1) % s.loop.size()]];
    if (!(cross(c, p, q) > area)) return false;
    winding += ray_crossing(p[0] - c[0], p[1] - c[1], q[0] - c[0], q[1] - c[1]);
  }
  return winding == 1;
}

// The boundary of the patch, the directed edges whose reverse is not in it, as s.next (row -> the
// next row along the boundary, kInvalidIndex off it). Returns how many there are, 0 when an edge is
// used twice the same way or two boundary edges leave one row (a pinch). The edges are kept as bits
// of a 256 x 256 table (rows fit in a byte), set for the call and cleared after it.
std::size_t boundary_edges(PatchScratch& s) {
  s.edge_bits.resize(256 * 256 / 64, 0);
  auto bit = [&](Index from, Index to) -> std::pair<std::uint64_t&, std::uint64_t> {
    const Index key = from << 8 | to;
    return {s.edge_bits[key >> 6], std::uint64_t(1) << (key & 63)};
  };
  auto each_edge = [&](auto&& visit) {
    for (const auto& r : s.rows)
      for (int k = 0; k < 3; ++k)
        if (!visit(r[k], r[(k + 1) % 3])) return false;
    return true;
  };
  const bool once = each_edge([&](Index from, Index to) {
    auto [word, mask] = bit(from, to);
    if (word & mask) return false;  // an edge used twice the same way
    word |= mask;
    return true;
  });
  s.next.assign(s.names.size(), kInvalidIndex);
  std::size_t boundary = 0;
  const bool manifold = once && each_edge([&](Index from, Index to) {
    auto [word, mask] = bit(to, from);
    if (word & mask) return true;
    if (s.next[from] != kInvalidIndex) return false;  // two boundary edges leave one row: pinched
    s.next[from] = to;
    ++boundary;
    return true;
  });
  each_edge([&](Index from, Index to) {
    auto [word, mask] = bit(from, to);
    word &= ~mask;
    return true;
  });
  return manifold ? boundary : 0;
}

bool rows_embedded(const SurfaceMesh& m, const std::vector<Triangle>& patch, PatchScratch& s) {
  // Rows of the names; the projection plane: the mean normal (sum of area vectors).
  if (s.row.size() < m.capacity<0>()) s.row.resize(m.capacity<0>(), PatchScratch::kNoRow);
  Vec3 normal = Vec3::Zero();
  s.rows.clear();
  for (const Triangle& t : patch) {
    std::array<Index, 3> r;
    for (int k = 0; k < 3; ++k) {
      if (s.row[t[k]] == PatchScratch::kNoRow) {
        if (s.names.size() == PatchScratch::kNoRow) return false;  // more vertices than rows: not certified
        s.row[t[k]] = static_cast<std::uint8_t>(s.names.size());
        s.names.push_back(t[k]);
      }
      r[k] = s.row[t[k]];
    }
    s.rows.push_back(r);
    const Vec3 &a = position(m, t[0]), &b = position(m, t[1]), &c = position(m, t[2]);
    normal += (b - a).cross(c - a);
  }
  const double len = normal.norm();
  if (!(len > 0)) return false;
  normal /= len;
  const auto [e1, e2] = plane_axes(normal);
  // Coordinates from the first vertex.
  const Vec3 origin = position(m, s.names[0]);
  double extent2 = 0;
  s.uv.clear();
  for (Index v : s.names) {
    const Vec3 d = position(m, v) - origin;
    extent2 = std::max(extent2, d.squaredNorm());
    s.uv.push_back({d.dot(e1), d.dot(e2)});
  }
  const double area = kAreaMargin * extent2, gap = kGapMargin * std::sqrt(extent2);
  if (!std::isfinite(area)) return false;
  // Every triangle keeps its orientation.
  for (const auto& [a, b, c] : s.rows)
    if (!(cross(s.uv[a], s.uv[b], s.uv[c]) > area)) return false;
  const std::size_t boundary = boundary_edges(s);
  if (boundary < 3) return false;  // closed (a closed surface cannot project one to one), or degenerate
  // One loop through all of them.
  s.loop.clear();
  Index at = static_cast<Index>(std::find_if(s.next.begin(), s.next.end(), [](Index n) { return n != kInvalidIndex; }) -
                                s.next.begin());
  for (std::size_t step = 0; step < boundary; ++step) {
    s.loop.push_back(at);
    at = s.next[at];
    if (at == kInvalidIndex) return false;
  }
  if (at != s.loop[0]) return false;
  for (std::size_t i = 1; i < s.loop.size(); ++i)
    if (s.loop[i] == s.loop[0]) return false;  // back at the start early: more than one loop
  const std::size_t n = s.loop.size();
  auto point = [&](std::size_t i) -> const Point& { return s.uv[s.loop[i % n]]; };
  if (star_shaped(s, area)) return true;
  // A simple polygon: consecutive segments meet only in their shared corner, others not at all.
  for (std::size_t i = 0; i < n; ++i) {
    if (!corner_apart(point(i), point(i + 1), point(i + 2), area)) return false;
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // consecutive across the start
      if (!segments_apart(point(i), point(i + 1), point(j), point(j + 1), area, gap)) return false;
    }
  }
  return true;
}

}  // namespace

bool patch_embedded(const SurfaceMesh& m, const std::vector<Triangle>& patch, PatchScratch& s) {
  s.names.clear();
  const bool embedded = !patch.empty() && rows_embedded(m, patch, s);
  for (Index v : s.names) s.row[v] = PatchScratch::kNoRow;
  return embedded;
}

}  // namespace gamer::coarsen_detail
