#include "gamer/conditioning/coarsen.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "conditioning/coarsen_guard.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/error.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/polygon_triangulation.h"

namespace gamer {

const char* to_string(KeepReason r) {
  switch (r) {
    case KeepReason::boundary: return "boundary";
    case KeepReason::nonmanifold: return "nonmanifold";
    case KeepReason::marker_interface: return "marker_interface";
    case KeepReason::masked: return "masked";
    case KeepReason::no_valid_triangulation: return "no_valid_triangulation";
    case KeepReason::inconsistent_orientation: return "inconsistent_orientation";
    case KeepReason::would_lower_min_angle: return "would_lower_min_angle";
    case KeepReason::would_intersect: return "would_intersect";
  }
  return "unknown";
}

namespace {

// Cosine of the smallest angle of a face (1 when degenerate). The smallest angle is opposite the
// shortest side (law of sines), so one square root suffices.
double max_corner_cosine(const SurfaceMesh& m, FaceId f) {
  const auto p = corners(m, f);
  const double a2 = (p[1] - p[2]).squaredNorm(), b2 = (p[2] - p[0]).squaredNorm(), c2 = (p[0] - p[1]).squaredNorm();
  double s, u, w;
  if (a2 <= b2 && a2 <= c2) s = a2, u = b2, w = c2;
  else if (b2 <= c2) s = b2, u = a2, w = c2;
  else s = c2, u = a2, w = b2;
  const double d = std::sqrt(u * w);
  return d > 0 && s > 0 ? std::min(1.0, (u + w - s) / (2 * d)) : 1.0;
}

}  // namespace

double min_face_angle_deg(const SurfaceMesh& mesh) {
  // The smallest angle of the mesh has the largest corner cosine, so one acos at the end suffices
  // (and the maximum does not depend on the order of the faces).
  double best_cos = -1.0;
  const std::int64_t slots = static_cast<std::int64_t>(mesh.capacity<2>());
#pragma omp parallel for schedule(static) reduction(max : best_cos) if (slots > 16384)
  for (std::int64_t i = 0; i < slots; ++i) {
    const FaceId f(static_cast<Index>(i));
    if (mesh.alive(f)) best_cos = std::max(best_cos, max_corner_cosine(mesh, f));
  }
  if (mesh.size<2>() == 0) return 180.0;
  return std::acos(std::clamp(best_cos, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

namespace {

using coarsen_detail::FaceGrid;
using coarsen_detail::GuardScratch;

constexpr std::uint8_t kNoReason = 255;

// The star of a vertex, checked to be a closed, consistently oriented disc with one marker.
struct StarInfo {
  std::vector<Index> link;   // link polygon in the faces' traversal order: faces (v, link[i], link[i+1])
  std::vector<FaceId> faces; // faces[i] = (v, link[i], link[i+1])
  int marker = kUnmarked;
  std::vector<Index> from, to;
  std::vector<FaceId> raw;
};

// Returns kNoReason when v may be removed (and fills s), else the reason.
std::uint8_t analyse_star(const SurfaceMesh& m, VertexId v, StarInfo& s) {
  s.from.clear();
  s.to.clear();
  s.raw.clear();
  bool boundary = false, nonmanifold = false;
  std::size_t degree = 0;
  m.for_each_up(v, [&](EdgeId e) {
    ++degree;
    const std::size_t c = m.up_count(e);
    if (c == 1) boundary = true;
    if (c > 2) nonmanifold = true;
  });
  if (nonmanifold) return static_cast<std::uint8_t>(KeepReason::nonmanifold);
  if (boundary || degree == 0) return static_cast<std::uint8_t>(KeepReason::boundary);
  for_each_face_at(m, v.index, [&](FaceId f, Index a, Index b) {
    s.from.push_back(a);
    s.to.push_back(b);
    s.raw.push_back(f);
  });
  if (s.from.size() != degree) return static_cast<std::uint8_t>(KeepReason::inconsistent_orientation);
  for (std::size_t i = 0; i < degree; ++i)
    for (std::size_t j = i + 1; j < degree; ++j)
      if (s.from[i] == s.from[j]) return static_cast<std::uint8_t>(KeepReason::inconsistent_orientation);
  const int marker = m.data(s.raw[0]).marker;
  for (FaceId f : s.raw)
    if (m.data(f).marker != marker) return static_cast<std::uint8_t>(KeepReason::marker_interface);
  // Walk the cycle.
  s.link.clear();
  s.faces.clear();
  Index cur = s.from[0];
  for (std::size_t step = 0; step < degree; ++step) {
    std::size_t k = 0;
    while (k < degree && s.from[k] != cur) ++k;
    if (k == degree) return static_cast<std::uint8_t>(KeepReason::nonmanifold);
    s.link.push_back(cur);
    s.faces.push_back(s.raw[k]);
    cur = s.to[k];
    if (cur == s.from[0] && step + 1 < degree) return static_cast<std::uint8_t>(KeepReason::nonmanifold);  // pinched
  }
  if (cur != s.from[0]) return static_cast<std::uint8_t>(KeepReason::nonmanifold);
  s.marker = marker;
  return kNoReason;
}

constexpr double kRidgeCos = 0.90630778703665;  // cos 25 degrees
// An edge whose two faces' normals are more than 120 degrees apart is a pleat: the surface folds
// back on itself there (the angle of small_angle_faces and of repair_self_intersections).
constexpr double kPleatCos = -0.5;  // cos 120 degrees

// A hole's fill leaves no pleat on the hole's rim. Each fill triangle on a polygon edge is held to a
// normal there (it may not fold against it, polygon_triangulation.h): the removed face's, except
// across a pleat, where the removed face is the one folded back onto the face outside the hole and
// holding the fill to it would keep the fold; there it is held to the outside face, and the fold
// goes with the vertex. And no fill triangle may make a pleat with the outside face, which holding it
// to the removed face alone allows (that face within 90 degrees of the fill, the outside face up to
// 120 beyond it). d001's last faces below 20 degrees after the cell pipeline sat on such folds, one
// face wide, and the 1 A GAMer recipe on 2JHO made 18 pleat edges where smoothing had left none.
// outside[i]: unit normal of the face across polygon edge (link[i], link[i + 1]) (zero if degenerate).
void hold_fill_off_pleats(const SurfaceMesh& m, const StarInfo& s, std::vector<Vec3>& edge_normals,
                          std::vector<Vec3>& outside) {
  const std::size_t n = s.link.size();
  outside.assign(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    m.for_each_up(m.find<1>({s.link[i], s.link[(i + 1) % n]}), [&](FaceId f) {
      if (f != s.faces[i]) outside[i] = face_normal(m, f);
    });
    if (outside[i].dot(edge_normals[i]) < kPleatCos) edge_normals[i] = outside[i];
  }
}

// Whether fill triangle (i, j, k) of the polygon (i < j < k) makes a pleat with a face outside it.
bool makes_pleat(const std::vector<Vec3>& points, const std::vector<Vec3>& outside, int i, int j, int k) {
  const Vec3 a = (points[j] - points[i]).cross(points[k] - points[i]);
  const double len = a.norm();
  if (!(len > 0)) return false;  // degenerate: the triangulation refuses it anyway
  const Vec3 t = a / len;
  const int n = static_cast<int>(points.size());
  return (j == i + 1 && t.dot(outside[i]) < kPleatCos) || (k == j + 1 && t.dot(outside[j]) < kPleatCos) ||
         (i == 0 && k == n - 1 && t.dot(outside[n - 1]) < kPleatCos);
}

// Coarsening never lowers the smallest angle below min(18 degrees, what it was): removals and the
// local smoothing after them are refused where they would. At 15 degrees, GAMer's recipe on 2JHO
// (0.5 A) ended at 15.28: fills made faces of 15.3-16.6 degrees, and the rims' volume moves narrowed
// an SES face from 17.4 to 15.5, at ridge ends and corners that smoothing with preserve_ridges then
// holds, so nothing mended them (docs/conditioning.md, "GAMer's protein recipe on 2JHO"). The
// sliver rounds' default is the same angle (kCoarsenAngleFloorDeg, coarsen.h).
constexpr double kPi = 3.14159265358979323846;
constexpr double kAngleFloor = kCoarsenAngleFloorDeg * kPi / 180.0;
// Sliver rounds per pass (each removes an independent set; they stop early when one removes nothing)
// and the smallest gain (radians) of the smallest angle that justifies removing a sliver corner.
constexpr int kSliverRounds = 8;
// Vertex (or face) counts above which the per-vertex (per-face) loops of a pass run in parallel.
constexpr std::int64_t kParallelVertices = 4096;
constexpr double kSliverGain = 1e-3;

// The intersection guard (coarsen_guard.h): the pass's face grid, kept up to date with every change.
struct Guard {
  FaceGrid grid;
  GuardScratch scratch;
  void index(const SurfaceMesh& m, const std::vector<FaceId>& faces) {
    for (FaceId f : faces) grid.update(m, f);
  }
};

// Volume restoring (keep_volume): removing a vertex from a curved region cuts off a cap (its volume
// `amount` is the signed volume of the new faces' cones from the removed vertex); it is given back by
// moving the hole's rim (link) vertices along their normals, all by the distance that restores it to
// first order (moving u by d changes the volume by d . C_u / 6, C_u the sum of its faces' area
// vectors (b - a) x (c - a)). Masked vertices and vertices on a marker interface or a boundary stay.
// The moves are only recorded here; settle_rims makes them at the end of the pass together with the
// smoothing, as one move that is checked once.
struct Lifts {
  std::vector<std::pair<Index, Vec3>> moves;  // (vertex, displacement), several per vertex possible
  double volume = 0;                          // what they are to give back, summed over the holes
};

struct LiftScratch {
  std::vector<Index> moving;
  std::vector<Vec3> normal;
};

void record_lift(const SurfaceMesh& m, const std::vector<Index>& link, int marker, double amount,
                 const std::vector<bool>* mask, Lifts& lifts, LiftScratch& r) {
  if (amount == 0) return;
  r.moving.clear();
  r.normal.clear();
  double rate = 0;  // volume change per unit of distance
  for (Index u : link) {
    if (mask && !(*mask)[u]) continue;
    Vec3 c = Vec3::Zero();
    bool fixed = false;
    m.for_each_up(VertexId(u), [&](EdgeId e) {
      const Index w = m.other_vertex(e, VertexId(u)).index;
      int count = 0;
      m.for_each_up(e, [&](FaceId f) {
        ++count;
        fixed = fixed || m.data(f).marker != marker;
        const auto& n = m.vertices(f);
        const int i = n[0] == u ? 0 : (n[1] == u ? 1 : 2);
        if (n[(i + 1) % 3] == w) c += face_area_vector(m, f);  // each face of u once: via the edge to its next corner
      });
      fixed = fixed || count != 2;
    });
    const double len = c.norm();
    if (fixed || !(len > 0)) continue;
    r.moving.push_back(u);
    r.normal.push_back(c / len);
    rate += len / 6.0;
  }
  if (r.moving.empty() || !(rate > 0)) return;
  const double distance = amount / rate;
  for (std::size_t i = 0; i < r.moving.size(); ++i) lifts.moves.emplace_back(r.moving[i], distance * r.normal[i]);
  lifts.volume += amount;
}

// True when a vertex must not be smoothed: on a ridge or corner (a face normal more than 25 degrees
// from the mean normal) or on a marker interface, so sharp edges and interface curves are kept
// exactly. Otherwise n is its area-weighted mean normal.
bool feature_vertex(const SurfaceMesh& m, VertexId v, Vec3& n) {
  Vec3 sum = Vec3::Zero();
  bool feature = false;
  int marker = 0, count = 0;
  m.for_each_up(v, [&](EdgeId e) {
    m.for_each_up(e, [&](FaceId f) {
      sum += face_area_vector(m, f);
      if (count++ == 0) marker = m.data(f).marker;
      else if (m.data(f).marker != marker) feature = true;
    });
  });
  if (feature || !(sum.squaredNorm() > 0)) return true;
  n = sum.normalized();
  m.for_each_up(v, [&](EdgeId e) {
    m.for_each_up(e, [&](FaceId f) { feature = feature || face_normal(m, f).dot(n) < kRidgeCos; });
  });
  return feature;
}

// End of a pass: the rims of the holes get their recorded volume-restoring moves (lifts, summed per
// vertex) and `iterations` local smoothing steps, as one Jacobi move. GAMer smooths the old 1-ring of
// each removed vertex with its LST-damped angle-weighted move; smooth_vertices (smooth.h) is that move
// without flips, of which only the part tangent to the surface (the vertex's area-weighted normal
// before the move) is kept, so flat regions stay exactly flat and the volume is kept. Feature
// vertices (see feature_vertex) are lifted but not smoothed; masked vertices do neither.
// Repair, in rounds: a face that folds (its normal turning by more than 90 degrees) or whose smallest
// angle drops below min(18 degrees, what it had) gets its corners put back, and so do (guard) the
// corners of two faces that intersect now and did not before the move; after 3 rounds with repairs
// the whole move is undone. So the guarantees of the re-triangulation survive.
// holes: the link vertices of each hole one after the other, hole k from hole_starts[k] on.
void settle_rims(SurfaceMesh& m, const std::vector<Index>& holes, const std::vector<Index>& hole_starts,
                 Lifts& lifts, int iterations, int rings, const std::vector<bool>* mask,
                 SmoothWorkspace& ws, Guard* guard) {
  std::vector<VertexId> list;  // the rim vertices that may move, sorted
  for (Index v : holes)
    if (m.alive(VertexId(v)) && !(mask && !(*mask)[v])) list.push_back(VertexId(v));
  std::sort(list.begin(), list.end());
  list.erase(std::unique(list.begin(), list.end()), list.end());
  // Row of each listed vertex by handle (list.size() for the others).
  std::vector<Index> rows(m.capacity<0>(), static_cast<Index>(list.size()));
  for (std::size_t i = 0; i < list.size(); ++i) rows[list[i].index] = static_cast<Index>(i);
  auto row_of = [&](Index v) { return std::size_t(rows[v]); };
  std::vector<Vec3> lift(list.size(), Vec3::Zero());
  // Summed in the order they were recorded (stable), so the sums do not depend on the sort.
  std::stable_sort(lifts.moves.begin(), lifts.moves.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [v, d] : lifts.moves) {
    const std::size_t i = row_of(v);
    if (i < list.size()) lift[i] += d;
  }
  const double lift_volume = lifts.volume;
  lifts = Lifts();
  std::vector<VertexId> smooth_list;
  std::vector<Vec3> normal_of;  // per smoothed vertex
  if (iterations > 0) {
    std::vector<Vec3> normal(list.size());
    std::vector<char> feature(list.size());
    const std::int64_t n_list = static_cast<std::int64_t>(list.size());
#pragma omp parallel for schedule(static) if (n_list > kParallelVertices)
    for (std::int64_t i = 0; i < n_list; ++i) feature[i] = feature_vertex(m, list[i], normal[i]);
    for (std::size_t i = 0; i < list.size(); ++i)
      if (!feature[i]) {
        smooth_list.push_back(list[i]);
        normal_of.push_back(normal[i]);
      }
  }
  if (list.empty()) return;
  std::vector<Vec3> old_pos(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) old_pos[i] = position(m, list[i]);
  std::vector<FaceId> faces;  // every face of a listed vertex once, in the order first met
  std::vector<char> listed(m.capacity<2>(), 0);
  for (VertexId v : list)
    m.for_each_up(v, [&](EdgeId e) {
      m.for_each_up(e, [&](FaceId f) {
        if (!listed[f.index]) faces.push_back(f);
        listed[f.index] = 1;
      });
    });
  // Each face's normal before, and the cosine of the smallest angle it may end with: what it had, or
  // 18 degrees if it had more (the smallest angle's cosine is the largest).
  const double cos_floor = std::cos(kAngleFloor);
  std::vector<Vec3> old_normal(faces.size());
  std::vector<double> floor_cos(faces.size());
  const std::int64_t n_faces = static_cast<std::int64_t>(faces.size());
#pragma omp parallel for schedule(static) if (n_faces > kParallelVertices)
  for (std::int64_t i = 0; i < n_faces; ++i) {
    old_normal[i] = face_area_vector(m, faces[i]);
    floor_cos[i] = std::max(cos_floor, max_corner_cosine(m, faces[i]));
  }
  // The lifts, scaled so that they give back what they were recorded for: each was sized on its own,
  // from its hole's rim as it was then, and a vertex shared by two rims gets both (the exact change
  // of the enclosed volume is that of the cones of the faces around the moved vertices).
  auto cones = [&] {
    double v = 0;
    for (FaceId f : faces) {
      const auto p = corners(m, f);
      v += p[0].dot(p[1].cross(p[2])) / 6.0;
    }
    return v;
  };
  if (lift_volume != 0) {
    const double before = cones();
    for (std::size_t i = 0; i < list.size(); ++i) m.data(list[i]).position += lift[i];
    const double made = cones() - before;
    const double scale = made != 0 ? std::clamp(lift_volume / made, 0.5, 2.0) : 1.0;
    for (std::size_t i = 0; i < list.size(); ++i) m.data(list[i]).position = old_pos[i] + scale * lift[i];
  }
  if (!smooth_list.empty()) {
    std::vector<Vec3> lifted(smooth_list.size());
    for (std::size_t i = 0; i < smooth_list.size(); ++i) lifted[i] = position(m, smooth_list[i]);
    VertexSmoothOptions so;
    so.iterations = iterations;
    so.rings = rings;
    smooth_vertices(m, smooth_list, so, &ws);
    for (std::size_t i = 0; i < smooth_list.size(); ++i) {
      const Vec3 d = position(m, smooth_list[i]) - lifted[i];
      m.data(smooth_list[i]).position = lifted[i] + (d - d.dot(normal_of[i]) * normal_of[i]);
    }
  }
  auto revert = [&](Index v) {
    const std::size_t i = row_of(v);
    if (i < list.size()) m.data(list[i]).position = old_pos[i];
  };
  // The guard checks the moved vertices hole by hole (one grid query each), each vertex once.
  std::vector<Index> moved, group_starts;
  std::vector<Vec3> moved_from;
  std::vector<char> taken;
  for (int round = 0; round < 3; ++round) {
    bool any = false;
    for (std::size_t i = 0; i < faces.size(); ++i)
      if (!(face_area_vector(m, faces[i]).dot(old_normal[i]) > 0) || max_corner_cosine(m, faces[i]) > floor_cos[i] + 1e-12) {
        for (Index v : m.vertices(faces[i])) revert(v);
        any = true;
      }
    if (guard) {
      guard->index(m, faces);
      moved.clear();
      moved_from.clear();
      group_starts.clear();
      taken.assign(list.size(), 0);
      for (std::size_t k = 0; k < hole_starts.size(); ++k) {
        const std::size_t end = k + 1 < hole_starts.size() ? hole_starts[k + 1] : holes.size();
        const std::size_t start = moved.size();
        for (std::size_t h = hole_starts[k]; h < end; ++h) {
          const std::size_t i = row_of(holes[h]);
          if (i == list.size() || taken[i] || position(m, list[i]) == old_pos[i]) continue;
          taken[i] = 1;
          moved.push_back(list[i].index);
          moved_from.push_back(old_pos[i]);
        }
        if (moved.size() > start) group_starts.push_back(static_cast<Index>(start));
      }
      if (coarsen_detail::moves_make_intersections(m, guard->grid, moved, moved_from, group_starts, guard->scratch)) {
        for (const auto& [f, g] : guard->scratch.pairs)
          for (FaceId face : {f, g})
            for (Index v : m.vertices(face)) revert(v);
        any = true;
      }
    }
    if (!any) return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) m.data(list[i]).position = old_pos[i];  // give up: undo all
  if (guard) guard->index(m, faces);
}

// The removal criterion of vertex v: the product of the dense factor (longest incident edge / mean
// edge length)^dense_weight and the flat factor (lambda2 / lambda1 of the LST)^flat_weight, each
// used when its weight is > 0. Returns o.rate (never a candidate) for a vertex without edges, faces
// or LST.
double criterion(const SurfaceMesh& mesh, VertexId v, double mean, const CoarsenOptions& o, SurfaceMesh::VisitMarks& marks) {
  double c = 1.0;
  if (o.dense_weight > 0) {
    double longest = 0;
    mesh.for_each_up(v, [&](EdgeId e) { longest = std::max(longest, edge_length(mesh, e)); });
    if (longest == 0) return o.rate;  // isolated vertex
    c *= std::pow(longest / mean, o.dense_weight);
  }
  if (o.flat_weight > 0) {
    if (mesh.up_count(v) == 0) return o.rate;
    const SymmetricEigen eig = eigen_decreasing(local_structure_tensor(mesh, v, o.rings, &marks));
    if (!(eig.values[0] > 0)) return o.rate;
    c *= std::pow(std::max(eig.values[1], 0.0) / eig.values[0], o.flat_weight);
  }
  return c;
}

void check_options(double rate, double dense_w, double flat_w, int rings, int iterations, int smooth_iterations,
                   double sliver_angle) {
  if (!(rate > 0) || !std::isfinite(rate)) throw InvalidArgument("coarsen: rate must be a positive number, got " + std::to_string(rate));
  if (!(dense_w >= 0) || !std::isfinite(dense_w))
    throw InvalidArgument("coarsen: the dense weight must be >= 0, got " + std::to_string(dense_w));
  if (!(flat_w >= 0) || !std::isfinite(flat_w))
    throw InvalidArgument("coarsen: the flat weight must be >= 0, got " + std::to_string(flat_w));
  if (dense_w == 0 && flat_w == 0) throw InvalidArgument("coarsen: at least one of the dense and flat weights must be > 0");
  if (rings < 1 || rings > 5) throw InvalidArgument("coarsen: rings must be in 1..5, got " + std::to_string(rings));
  if (iterations < 0) throw InvalidArgument("coarsen: iterations must be >= 0, got " + std::to_string(iterations));
  if (smooth_iterations < 0)
    throw InvalidArgument("coarsen: smooth_iterations must be >= 0, got " + std::to_string(smooth_iterations));
  if (!(sliver_angle >= 0 && sliver_angle < 60))
    throw InvalidArgument("coarsen: sliver_angle must be in [0, 60) degrees, got " + std::to_string(sliver_angle));
}

}  // namespace

CoarsenStats coarsen(SurfaceMesh& mesh, const CoarsenOptions& o, const std::vector<bool>* mask) {
  check_options(o.rate, o.dense_weight, o.flat_weight, o.rings, o.iterations, o.smooth_iterations, o.sliver_angle);
  if (mask && mask->size() != mesh.capacity<0>())
    throw InvalidArgument("coarsen: the mask has " + std::to_string(mask->size()) + " entries for " +
                    std::to_string(mesh.capacity<0>()) + " vertex slots");
  CoarsenStats stats;
  stats.vertices_before = mesh.size<0>();
  stats.faces_before = mesh.size<2>();
  stats.min_angle_before_deg = min_face_angle_deg(mesh);

  SurfaceMesh backup;
  if (o.progress) backup = mesh;
  const std::size_t cap = mesh.capacity<0>();  // coarsening never adds vertices
  std::vector<std::uint8_t> reason(cap, kNoReason);
  std::vector<double> crit(cap, 0.0);
  std::vector<double> worst(cap, 0.0);  // sliver rounds: cosine of the smallest angle at a vertex
  std::vector<Index> candidates, affected, hole_starts, touched;
  std::vector<Index> blocked(cap, 0);
  Index stamp = 0;
  StarInfo star;
  PolygonTriangulationScratch scratch;
  PolygonInput poly;
  std::vector<Vec3> outside;  // normals of the faces outside the hole (hold_fill_off_pleats)
  SmoothWorkspace smooth_ws;
  LiftScratch lift_scratch;
  Lifts lifts;  // volume-restoring moves of the pass (record_lift)
  PolygonTriangulationOptions popt;  // max-min angle, no fold against removed faces or v's normal
  Guard guard_storage;
  Guard* const guard = o.guard_intersections ? &guard_storage : nullptr;

  const double sliver_cos = o.sliver_angle > 0 ? std::cos(o.sliver_angle * kPi / 180.0) : 1.0;
  // Removes vertex vi if it may go and its hole has a valid re-triangulation that is good enough:
  // for a criterion candidate no angle below min(18 degrees, the star's smallest), for a sliver
  // candidate a smallest angle larger than the star's. Returns whether it was removed.
  auto try_remove = [&](Index vi, bool sliver) -> bool {
    const VertexId v(vi);
    if (!mesh.alive(v)) return false;
    if (mask && !(*mask)[vi]) {
      if (!sliver) reason[vi] = static_cast<std::uint8_t>(KeepReason::masked);
      return false;
    }
    const std::uint8_t why = analyse_star(mesh, v, star);
    if (why != kNoReason) {
      if (!sliver) reason[vi] = why;
      return false;
    }
    if (blocked[vi] == stamp) return false;  // a neighbour was removed in this pass: try next pass
    const std::size_t n = star.link.size();
    poly.points.resize(n);
    poly.edge_normals.resize(n);
    Vec3 ref = Vec3::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      poly.points[i] = position(mesh, star.link[i]);
      const Vec3 a = face_area_vector(mesh, star.faces[i]);
      ref += a;
      const double len = a.norm();
      poly.edge_normals[i] = len > 0 ? Vec3(a / len) : Vec3::Zero();
    }
    poly.reference_normal = ref.squaredNorm() > 0 ? Vec3(ref.normalized()) : Vec3::Zero();
    hold_fill_off_pleats(mesh, star, poly.edge_normals, outside);
    poly.chord_allowed = [&](int i, int j) { return !mesh.find<1>({star.link[i], star.link[j]}).valid(); };
    poly.triangle_allowed = [&](int i, int j, int k) {
      if (n == 3 && mesh.find<2>({star.link[i], star.link[j], star.link[k]}).valid()) return false;
      return !makes_pleat(poly.points, outside, i, j, k);
    };
    const PolygonTriangulation tri = triangulate_polygon(poly, popt, &scratch);
    if (!tri.ok) {
      if (!sliver) reason[vi] = static_cast<std::uint8_t>(KeepReason::no_valid_triangulation);
      return false;
    }
    double star_min = sliver ? kPi : kAngleFloor;
    for (FaceId f : star.faces) {
      const auto a = face_angles(mesh, f);
      star_min = std::min({star_min, a[0], a[1], a[2]});
    }
    if (sliver ? !(tri.min_angle > star_min + kSliverGain) : tri.min_angle < star_min) {
      if (!sliver) reason[vi] = static_cast<std::uint8_t>(KeepReason::would_lower_min_angle);
      return false;
    }
    if (guard && coarsen_detail::hole_meets_faces(mesh, guard->grid, vi, star.link, poly.points, tri.triangles,
                                                  guard->scratch)) {
      if (!sliver) reason[vi] = static_cast<std::uint8_t>(KeepReason::would_intersect);
      return false;
    }
    // Remove v and its star, then fill the link polygon with the common marker. With v as the
    // origin the old star adds nothing to the signed volume, so the new faces' cones give its change.
    const Vec3 x = position(mesh, v);
    double change = 0;
    for (const auto& t : tri.triangles)
      change += (poly.points[t[0]] - x).dot((poly.points[t[1]] - x).cross(poly.points[t[2]] - x)) / 6.0;
    mesh.for_each_up(v, [&](EdgeId e) { blocked[mesh.other_vertex(e, v).index] = stamp; });
    if (guard)
      for (FaceId f : star.faces) guard->grid.forget(f);
    mesh.remove(v);
    for (const auto& t : tri.triangles) {
      const FaceId f = mesh.insert<2>({star.link[t[0]], star.link[t[1]], star.link[t[2]]}, SurfaceFace{star.marker});
      if (guard) guard->grid.update(mesh, f);
    }
    if (o.keep_volume) record_lift(mesh, star.link, star.marker, -change, mask, lifts, lift_scratch);
    reason[vi] = kNoReason;
    hole_starts.push_back(static_cast<Index>(affected.size()));
    affected.insert(affected.end(), star.link.begin(), star.link.end());
    return true;
  };

  for (int pass = 0; pass < o.iterations; ++pass) {
    if (o.progress && !o.progress(double(pass) / o.iterations, "coarsen pass " + std::to_string(pass + 1))) {
      mesh = std::move(backup);
      throw Cancelled();
    }
    const double mean = mean_edge_length(mesh);
    if (!(mean > 0)) break;
    // The criterion of every vertex (in parallel: it reads only), then the candidates in slot order.
    const std::int64_t slots = static_cast<std::int64_t>(cap);
#pragma omp parallel if (slots > kParallelVertices)
    {
      SurfaceMesh::VisitMarks thread_marks;
#pragma omp for schedule(static)
      for (std::int64_t i = 0; i < slots; ++i) {
        const VertexId v(static_cast<Index>(i));
        crit[i] = mesh.alive(v) ? criterion(mesh, v, mean, o, thread_marks) : o.rate;
      }
    }
    candidates.clear();
    for (Index i = 0; i < cap; ++i)
      if (crit[i] < o.rate) candidates.push_back(i);
    std::sort(candidates.begin(), candidates.end(), [&](Index a, Index b) {
      return crit[a] != crit[b] ? crit[a] < crit[b] : a < b;
    });
    ++stamp;
    if (guard) guard->grid.build(mesh, 2 * mean);
    affected.clear();
    hole_starts.clear();
    std::size_t removed = 0;
    for (Index vi : candidates) removed += try_remove(vi, false);
    // Sliver rounds: the corners of faces with an angle below sliver_angle, worst face first, are
    // removed where re-triangulating their hole raises the smallest angle there. Each round is an
    // independent set like the pass; rounds repeat while they remove something. The first round
    // looks at every face, later ones only at the faces around the previous round's candidates and
    // holes (elsewhere nothing changed).
    auto consider = [&](FaceId f) {
      const double c = max_corner_cosine(mesh, f);
      if (!(c > sliver_cos)) return;
      for (Index vi : mesh.vertices(f)) {
        if (blocked[vi] == stamp) continue;
        if (worst[vi] == 0) candidates.push_back(vi);  // first time in this round
        worst[vi] = std::max(worst[vi], c);          // sort key: worst face first
      }
    };
    touched.clear();
    for (int round = 0; sliver_cos < 1 && round < kSliverRounds; ++round) {
      candidates.clear();
      if (round == 0) {
        mesh.for_each<2>(consider);
      } else {
        for (Index vi : touched)
          if (mesh.alive(VertexId(vi)))
            mesh.for_each_up(VertexId(vi), [&](EdgeId e) { mesh.for_each_up(e, consider); });
      }
      if (candidates.empty()) break;
      std::sort(candidates.begin(), candidates.end(), [&](Index a, Index b) {
        return worst[a] != worst[b] ? worst[a] > worst[b] : a < b;
      });
      const std::size_t holes_from = affected.size();
      std::size_t round_removed = 0;
      for (Index vi : candidates) round_removed += try_remove(vi, true);
      for (Index vi : candidates) worst[vi] = 0;
      removed += round_removed;
      stats.sliver_vertices_removed += round_removed;
      ++stamp;
      if (round_removed == 0) break;
      touched.assign(candidates.begin(), candidates.end());
      touched.insert(touched.end(), affected.begin() + static_cast<std::ptrdiff_t>(holes_from), affected.end());
    }
    stats.removed_per_pass.push_back(removed);
    if ((o.smooth_iterations > 0 || !lifts.moves.empty()) && !affected.empty())
      settle_rims(mesh, affected, hole_starts, lifts, o.smooth_iterations, o.rings, mask, smooth_ws, guard);
    if (removed == 0) break;
  }
  if (o.progress) o.progress(1.0, "coarsen done");

  for (Index i = 0; i < cap; ++i)
    if (reason[i] != kNoReason && mesh.alive(VertexId(i))) {
      stats.kept.push_back(i);
      stats.kept_reasons.push_back(static_cast<KeepReason>(reason[i]));
    }
  stats.vertices_after = mesh.size<0>();
  stats.faces_after = mesh.size<2>();
  stats.min_angle_after_deg = min_face_angle_deg(mesh);
  return stats;
}

CoarsenStats coarsen_dense(SurfaceMesh& mesh, const CoarsenDenseOptions& d, const std::vector<bool>* mask) {
  CoarsenOptions o;
  static_cast<CoarsenCommonOptions&>(o) = d;
  o.rate = d.rate;
  o.dense_weight = d.weight;
  o.flat_weight = 0;
  if (!(d.weight > 0)) throw InvalidArgument("coarsen_dense: weight must be > 0, got " + std::to_string(d.weight));
  return coarsen(mesh, o, mask);
}

CoarsenStats coarsen_flat(SurfaceMesh& mesh, const CoarsenFlatOptions& f, const std::vector<bool>* mask) {
  CoarsenOptions o;
  static_cast<CoarsenCommonOptions&>(o) = f;
  o.rate = f.rate;
  o.dense_weight = 0;
  o.flat_weight = f.weight;
  o.rings = f.rings;
  if (!(f.weight > 0)) throw InvalidArgument("coarsen_flat: weight must be > 0, got " + std::to_string(f.weight));
  return coarsen(mesh, o, mask);
}

}  // namespace gamer
