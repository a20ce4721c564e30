// Quality edge flips (see gamer/conditioning/edge_flip.h for the rules and sources).
#include "gamer/conditioning/edge_flip.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "conditioning/cap_flip.h"
#include "conditioning/edge_flip_detail.h"
#include "conditioning/pass_frame.h"
#include "gamer/error.h"
#include "mesh/parallel_schedule.h"

namespace gamer {
namespace {

using namespace smooth_detail;

// The quad of an edge with exactly two consistently oriented faces: faces c1 = (a, b, p) and
// c2 = (b, a, n) in oriented order. False otherwise (boundary, non-manifold, inconsistent).
struct Quad {
  Index a, b, p, n;
  FaceId c1, c2;
};

bool quad_of(const SurfaceMesh& m, EdgeId e, Quad& q) {
  FaceId f[3];
  int count = 0;
  m.for_each_up(e, [&](FaceId c) {
    if (count < 3) f[count] = c;
    ++count;
  });
  if (count != 2) return false;
  const auto& en = m.vertices(e);
  Index x, y;
  others(m.vertices(f[0]), en[0], x, y);
  // f[0] seen from en[0] is (en[0], x, y); the edge runs en[0] -> en[1] in it when x == en[1].
  if (x == en[1]) {
    q.a = en[0], q.b = en[1], q.p = y;
  } else {
    q.a = en[1], q.b = en[0], q.p = x;
  }
  Index u, w;
  others(m.vertices(f[1]), q.b, u, w);
  if (u != q.a) return false;  // both faces run the edge the same way: inconsistent orientation
  q.n = w;
  q.c1 = f[0];
  q.c2 = f[1];
  return q.p != q.n;
}

struct Candidate {
  double score;
  Index edge;
  Index quad[4];
  Index apex = kInvalidIndex;  // a cap flip (cap_flip.h): the vertex that moves, to target
  Vec3 target = Vec3::Zero();
};

// A quad as the flip pass measures it before deciding.
struct QuadView {
  Quad q;
  Vec3 A, B, P, N;     // the positions of a, b, p, n
  Vec3 n1, n2;         // area vectors of (a, b, p) and (b, a, n)
  double l1, l2;       // their lengths
  int va, vb, vp, vn;  // valences now
};

enum class Plain { taken, rejected, try_cap };

// The plain flip of (a, b) to (p, n): taken (score set) when it is a candidate; otherwise whether a
// cap flip is worth trying (the quad has an obtuse corner at p or n, and the flip gains nothing or
// changes the shape: most edges of a good mesh have neither).
Plain plain_flip(const SurfaceMesh& m, const QuadView& g, const EdgeFlipOptions& o, const std::vector<std::uint8_t>& cls,
                 double& score) {
  const Quad& q = g.q;
  const Vec3 &A = g.A, &B = g.B, &P = g.P, &N = g.N;
  const double ab2 = (A - B).squaredNorm(), ap2 = (A - P).squaredNorm(), bp2 = (B - P).squaredNorm();
  const double an2 = (A - N).squaredNorm(), bn2 = (B - N).squaredNorm(), pn2 = (P - N).squaredNorm();
  auto target = [&](Index v) { return cls[v] == kBoundary ? 4 : 6; };
  const int excess_change =
      2 * ((g.vp - target(q.p)) + (g.vn - target(q.n)) - (g.va - target(q.a)) - (g.vb - target(q.b))) + 4;
  // Most edges of a good mesh gain nothing: no larger smallest angle and no better valence give
  // a score <= 0 below, so they are dropped before the fold and area tests and arc cosines (and
  // told by the cosines' keys, without square roots).
  const Plain refused = ab2 > ap2 + bp2 || ab2 > an2 + bn2 ? Plain::try_cap : Plain::rejected;
  if (excess_change >= 0 && std::max(max_corner_cos_key(pn2, ap2, an2), max_corner_cos_key(bp2, pn2, bn2)) >=
                                std::max(max_corner_cos_key(bp2, ap2, ab2), max_corner_cos_key(an2, bn2, ab2)))
    return refused;
  const double cos_before = std::max(max_corner_cos(bp2, ap2, ab2), max_corner_cos(an2, bn2, ab2));
  const double cos_after = std::max(max_corner_cos(pn2, ap2, an2), max_corner_cos(bp2, pn2, bn2));
  // Never fold: each new face must face the way of the old pair.
  const Vec3 m1 = (N - A).cross(P - A), m2 = (B - N).cross(P - N);
  const Vec3 up = (g.l1 > 0 && g.l2 > 0) ? Vec3(g.n1 / g.l1 + g.n2 / g.l2) : Vec3(g.n1 + g.n2);
  if (!(m1.dot(up) > 0) || !(m2.dot(up) > 0)) return refused;
  const double scale2 = std::max({ab2, ap2, bp2, an2, bn2, pn2});
  const double k1 = m1.norm(), k2 = m2.norm();
  if (!(k1 > 1e-12 * scale2) || !(k2 > 1e-12 * scale2)) return refused;  // degenerate new face
  if (k1 + k2 > (g.l1 + g.l2) * (1.0 + o.max_area_growth)) return refused;
  const double min_before = std::acos(cos_before) * kDeg, min_after = std::acos(cos_after) * kDeg;
  // A flip that rescues a poor quad (its smallest angle below keep_min_angle, raised by the flip)
  // is scored by the angle gain alone: valence balance must not keep slivers. Its reverse would
  // lower the angle below keep_min_angle again and is refused below, so flips cannot cycle.
  const bool rescue = min_before < o.keep_min_angle && min_after > min_before;
  score = (min_after - min_before) - (rescue ? 0.0 : o.valence_weight * excess_change);
  if (!(score > 1e-6)) return refused;
  if (min_after < min_before && min_after < o.keep_min_angle) return refused;
  if (m.find<1>({q.p, q.n}).valid()) return refused;  // would duplicate an edge
  return Plain::taken;
}

}  // namespace

namespace flip_detail {

void check_options(const EdgeFlipOptions& o, const std::string& where) {
  auto fail = [&](const std::string& what) { throw InvalidArgument(where + ": " + what); };
  if (!(o.ridge_angle > 0 && o.ridge_angle < 180))
    fail("ridge_angle must be in (0, 180) degrees, got " + std::to_string(o.ridge_angle));
  if (!(o.valence_weight >= 0) || !std::isfinite(o.valence_weight))
    fail("valence_weight must be finite and >= 0, got " + std::to_string(o.valence_weight));
  if (!(o.keep_min_angle >= 0 && o.keep_min_angle <= 60))
    fail("keep_min_angle must be in [0, 60] degrees, got " + std::to_string(o.keep_min_angle));
  if (!(o.max_area_growth >= 0) || !std::isfinite(o.max_area_growth))
    fail("max_area_growth must be finite and >= 0, got " + std::to_string(o.max_area_growth));
}

namespace {

// Class of v from its distinct faces (other corners a[i], b[i], i < n), as classify() of
// smooth_detail.h but without building tables: every neighbour must be a corner of at most two
// faces, exactly none or two of one (the ends of an open fan), and walking from face to face across
// the shared neighbours (from an end, if any) must reach all faces. Orientation is not looked at.
// A closed fan oriented alike (consistent_closed_fan: most vertices) is interior without the walk.
// Returns false when n is too large for the fixed scratch (the caller then uses classify()).
constexpr int kFanMax = 32;

// The common case, found with far fewer comparisons than the counts and the walk below (a tenth of
// normal_smooth's instructions on a 100k-face sphere went to them): the faces are oriented alike and
// close one fan, so following a -> b from face to face, from face 0, visits every face once and
// comes back, the a's distinct. Then each neighbour is an a once and a b once, and the walk below
// reaches every face: what its rules call interior. n <= kFanMax.
bool consistent_closed_fan(const Index* a, const Index* b, int n) {
  bool used[kFanMax] = {};
  int face = 0;
  for (int step = 0; step < n; ++step) {
    if (used[face]) return false;
    used[face] = true;
    int next = -1;
    for (int i = 0; i < n && next < 0; ++i)
      if (a[i] == b[face]) next = i;
    if (next < 0) return false;
    face = next;
  }
  if (face != 0) return false;
  for (int i = 0; i < n; ++i)  // a repeated a would have hidden a face from the search above
    for (int j = i + 1; j < n; ++j)
      if (a[i] == a[j]) return false;
  return true;
}

bool classify_fan(const Index* a, const Index* b, int n, std::uint8_t& out) {
  if (n > kFanMax) return false;
  if (consistent_closed_fan(a, b, n)) {
    out = kInterior;
    return true;
  }
  auto count = [&](Index u) {
    int c = 0;
    for (int i = 0; i < n; ++i) c += (a[i] == u) + (b[i] == u);
    return c;
  };
  int ones = 0, start = 0;
  Index from = a[0];  // the walk enters face `start` through `from`
  for (int i = 0; i < n; ++i)
    for (Index u : {a[i], b[i]}) {
      const int c = count(u);
      if (c > 2) {
        out = kNonManifold;
        return true;
      }
      if (c == 1 && ones++ == 0) start = i, from = u;  // a boundary fan is walked from one end
    }
  if (ones != 0 && ones != 2) {  // a fan has no end (closed) or two (open)
    out = kNonManifold;
    return true;
  }
  bool used[kFanMax] = {};
  int face = start, steps = 0;
  while (face >= 0 && !used[face]) {
    used[face] = true;
    ++steps;
    const Index to = a[face] == from ? b[face] : a[face];
    int next = -1;
    for (int i = 0; i < n && next < 0; ++i)
      if (!used[i] && (a[i] == to || b[i] == to)) next = i;
    from = to;
    face = next;
  }
  out = steps != n ? kNonManifold : (ones ? kBoundary : kInterior);
  return true;
}

}  // namespace

std::vector<std::uint8_t> classify_vertices(const SurfaceMesh& m, const VertexFaces& vf) {
  const std::int64_t nv = static_cast<std::int64_t>(m.capacity<0>());
  std::vector<std::uint8_t> cls(static_cast<std::size_t>(nv), kIsolated);
#pragma omp parallel if (nv > kParallelMin)
  {
    std::vector<NeighbourEntry> table;
    std::vector<Index> seen, queue;
    std::vector<char> reached;
    Index a[kFanMax], b[kFanMax];
#pragma omp for schedule(dynamic, kBusyCoreChunk)
    for (std::int64_t i = 0; i < nv; ++i) {
      const Index v = static_cast<Index>(i);
      if (!m.alive(VertexId(v)) || vf.count(v) == 0) continue;
      const int n = static_cast<int>(vf.count(v));
      if (n <= kFanMax) {
        for (int k = 0; k < n; ++k) others(m.vertices(FaceId(vf.begin(v)[k])), v, a[k], b[k]);
        if (classify_fan(a, b, n, cls[i])) continue;
      }
      struct Range {
        const Index *b, *e;
        const Index* begin() const { return b; }
        const Index* end() const { return e; }
      } range{vf.begin(v), vf.end(v)};
      neighbour_table(m, v, range, table, seen);
      cls[i] = classify(m, v, seen, table, queue, reached);
    }
  }
  return cls;
}

std::vector<Index> valences(const SurfaceMesh& m) {
  const std::int64_t nv = static_cast<std::int64_t>(m.capacity<0>());
  std::vector<Index> val(static_cast<std::size_t>(nv), 0);
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) if (nv > kParallelMin)
  for (std::int64_t i = 0; i < nv; ++i) {
    const VertexId v(static_cast<Index>(i));
    if (m.alive(v)) val[i] = static_cast<Index>(m.up_count(v));
  }
  return val;
}

EdgeFlipStats flip_pass(SurfaceMesh& m, const EdgeFlipOptions& o, const std::vector<bool>* mask,
                        const std::vector<std::uint8_t>& cls, std::vector<Index>& valence, const FlipHooks* hooks,
                        bool cap_flips) {
  EdgeFlipStats stats;
  const double cos_ridge = std::cos(o.ridge_angle / kDeg);
  const std::int64_t ne = static_cast<std::int64_t>(m.capacity<1>());
  const int threads = omp_get_max_threads();
  std::vector<std::vector<Candidate>> found(static_cast<std::size_t>(threads));
  std::size_t considered = 0, ridge = 0;
  const SurfaceMesh& cm = m;
#pragma omp parallel reduction(+ : considered, ridge) if (ne > kParallelMin)
  {
    std::vector<Candidate>& out = found[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, kBusyCoreChunk)
    for (std::int64_t i = 0; i < ne; ++i) {
      const EdgeId e(static_cast<Index>(i));
      if (!cm.alive(e)) continue;
      Quad q;
      if (!quad_of(cm, e, q)) continue;
      if (cm.data(q.c1).marker != cm.data(q.c2).marker) continue;
      const Index qv[4] = {q.a, q.b, q.p, q.n};
      bool ok = true;
      for (Index v : qv) {
        if (cls[v] == kNonManifold || cls[v] == kIsolated) ok = false;
        if (mask && !(*mask)[v]) ok = false;
      }
      if (!ok) continue;
      QuadView g;
      g.q = q;
      // Valence after the flip: a and b lose the edge, p and n gain one.
      g.va = int(valence[q.a]), g.vb = int(valence[q.b]), g.vp = int(valence[q.p]), g.vn = int(valence[q.n]);
      auto min_valence = [&](Index v) { return cls[v] == kBoundary ? 2 : 4; };
      if (g.va - 1 < min_valence(q.a) || g.vb - 1 < min_valence(q.b)) continue;
      ++considered;
      g.A = position(cm, q.a), g.B = position(cm, q.b), g.P = position(cm, q.p), g.N = position(cm, q.n);
      g.n1 = (g.B - g.A).cross(g.P - g.A), g.n2 = (g.A - g.B).cross(g.N - g.B);
      g.l1 = g.n1.norm(), g.l2 = g.n2.norm();
      if (o.preserve_ridges && g.l1 > 0 && g.l2 > 0 && g.n1.dot(g.n2) < cos_ridge * g.l1 * g.l2) {
        ++ridge;
        continue;
      }
      double score;
      const Plain plain = plain_flip(cm, g, o, cls, score);
      if (plain == Plain::taken) out.push_back({score, e.index, {q.a, q.b, q.p, q.n}});
      if (plain != Plain::try_cap) continue;
      CapFlip cap;
      if (cap_flips && !o.preserve_ridges && cap_flip(cm, q.a, q.b, q.p, q.n, cap) && cls[cap.apex] == kInterior &&
          !cm.find<1>({q.p, q.n}).valid()) {
        Candidate c{cap.gain, e.index, {q.a, q.b, q.p, q.n}};
        c.apex = cap.apex;
        c.target = cap.target;
        out.push_back(c);
      }
    }
  }

  stats.edges_considered = considered;
  stats.rejected_ridge = ridge;
  std::vector<Candidate> all;
  for (auto& f : found) all.insert(all.end(), f.begin(), f.end());
  stats.candidates = all.size();
  std::sort(all.begin(), all.end(), [](const Candidate& x, const Candidate& y) {
    return x.score != y.score ? x.score > y.score : x.edge < y.edge;
  });
  // Independent subset: quads that share no vertex (a cap flip also changes every face at its apex,
  // so it takes the apex's neighbours too).
  std::vector<char> locked(m.capacity<0>(), 0);
  std::vector<Index> takes;
  for (const Candidate& c : all) {
    takes.assign(c.quad, c.quad + 4);
    if (c.apex != kInvalidIndex)
      m.for_each_up(VertexId(c.apex), [&](EdgeId e) { takes.push_back(m.other_vertex(e, VertexId(c.apex)).index); });
    bool free = true;
    for (Index v : takes) free = free && !locked[v];
    if (!free) continue;
    if (hooks && hooks->allowed && !hooks->allowed(c.quad[0], c.quad[1], c.quad[2], c.quad[3], c.apex, c.target)) {
      ++stats.rejected_intersection;
      continue;
    }
    for (Index v : takes) locked[v] = 1;
    const EdgeId e(c.edge);
    Quad q;
    quad_of(m, e, q);
    const int marker = m.data(q.c1).marker;
    m.remove(e);
    const FaceId f1 = m.insert<2>({q.a, q.n, q.p}, SurfaceFace{marker});
    const FaceId f2 = m.insert<2>({q.n, q.b, q.p}, SurfaceFace{marker});
    Vec3 from = Vec3::Zero();
    if (c.apex != kInvalidIndex) {
      from = position(m, c.apex);
      m.data(VertexId(c.apex)).position = c.target;
      ++stats.cap_flips;
    }
    if (hooks && hooks->flipped) hooks->flipped(q.c1, q.c2, f1, f2, c.apex, from);
    --valence[q.a];
    --valence[q.b];
    ++valence[q.p];
    ++valence[q.n];
    ++stats.flipped;
  }
  return stats;
}

}  // namespace flip_detail

void check_options(const EdgeFlipOptions& options) { flip_detail::check_options(options, "flip_edges"); }

EdgeFlipStats flip_edges(SurfaceMesh& mesh, const EdgeFlipOptions& options, const std::vector<bool>* mask) {
  flip_detail::check_options(options, "flip_edges");
  pass_frame::check_mask(mesh, mask, "flip_edges");
  VertexFaces vf;
  vf.build(mesh);
  const std::vector<std::uint8_t> cls = flip_detail::classify_vertices(mesh, vf);
  std::vector<Index> valence = flip_detail::valences(mesh);
  return flip_detail::flip_pass(mesh, options, mask, cls, valence);
}

EdgeId flip_edge(SurfaceMesh& mesh, EdgeId edge) {
  if (!mesh.alive(edge)) throw MeshError("flip_edge: edge " + std::to_string(edge.index) + " does not exist");
  Quad q;
  if (!quad_of(mesh, edge, q)) return EdgeId();
  if (mesh.data(q.c1).marker != mesh.data(q.c2).marker) return EdgeId();
  if (mesh.find<1>({q.p, q.n}).valid()) return EdgeId();
  // An interior vertex must keep valence 4 or more (a boundary vertex 2 or more).
  auto on_boundary = [&](Index v) {
    bool b = false;
    mesh.for_each_up(VertexId(v), [&](EdgeId e) { b = b || mesh.up_count(e) == 1; });
    return b;
  };
  for (Index v : {q.a, q.b})
    if (mesh.up_count(VertexId(v)) - 1 < (on_boundary(v) ? 2u : 4u)) return EdgeId();
  const int marker = mesh.data(q.c1).marker;
  mesh.remove(edge);
  mesh.insert<2>({q.a, q.n, q.p}, SurfaceFace{marker});
  mesh.insert<2>({q.n, q.b, q.p}, SurfaceFace{marker});
  return mesh.find<1>({q.p, q.n});
}

double dihedral_angle_degrees(const SurfaceMesh& mesh, EdgeId edge) {
  if (!mesh.alive(edge)) throw MeshError("dihedral_angle_degrees: edge " + std::to_string(edge.index) + " does not exist");
  std::vector<FaceId> f = mesh.up(edge);
  if (f.size() != 2)
    throw MeshError("dihedral_angle_degrees: edge " + std::to_string(edge.index) + " has " +
                    std::to_string(f.size()) + " faces, not 2");
  const Vec3 a = face_area_vector(mesh, f[0]), b = face_area_vector(mesh, f[1]);
  return std::atan2(a.cross(b).norm(), a.dot(b)) * smooth_detail::kDeg;
}

}  // namespace gamer
