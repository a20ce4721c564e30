#include "gamer/repair/fill_holes.h"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>

#include "gamer/error.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/polygon_triangulation.h"

namespace gamer {

const char* to_string(HoleStatus s) {
  switch (s) {
    case HoleStatus::filled: return "filled";
    case HoleStatus::too_large: return "too_large";
    case HoleStatus::nonmanifold: return "nonmanifold";
    case HoleStatus::no_valid_triangulation: return "no_valid_triangulation";
  }
  return "unknown";
}

namespace {

// The patch being built for one hole: its faces and its new vertices.
struct Patch {
  SurfaceMesh& m;
  int marker;
  std::vector<std::uint8_t> is_patch;  // by face slot
  std::vector<FaceId> faces;           // may contain dead/reused handles; filter with is_patch
  std::vector<Index> new_vertices;
  std::unordered_map<Index, double> sigma;

  FaceId add(Index a, Index b, Index c) {
    FaceId f = m.insert<2>({a, b, c}, SurfaceFace{marker});
    if (is_patch.size() < m.capacity<2>()) is_patch.resize(m.capacity<2>(), 0);
    is_patch[f.index] = 1;
    faces.push_back(f);
    return f;
  }
  bool contains(FaceId f) const { return f.index < is_patch.size() && is_patch[f.index] && m.alive(f); }
  void drop(FaceId f) { is_patch[f.index] = 0; }
  std::vector<FaceId> live_faces() {
    std::vector<FaceId> out;
    for (FaceId f : faces)
      if (contains(f)) out.push_back(f);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    faces = out;
    return out;
  }
};

// Third vertex of face f that is not a or b, and whether f traverses a -> b.
Index apex(const SurfaceMesh& m, FaceId f, Index a, Index b) {
  for (Index v : m.vertices(f))
    if (v != a && v != b) return v;
  return kInvalidIndex;
}
bool traverses(const SurfaceMesh& m, FaceId f, Index a, Index b) {
  const auto& n = m.vertices(f);
  for (int i = 0; i < 3; ++i)
    if (n[i] == a) return n[(i + 1) % 3] == b;
  return false;
}

// Swaps the interior patch edge (a, b) if its opposite angles sum to more than pi and the swap is
// valid (new edge absent, no fold). Returns true if swapped.
bool maybe_swap(Patch& p, EdgeId e) {
  SurfaceMesh& m = p.m;
  if (!m.alive(e) || m.up_count(e) != 2) return false;
  const auto fs = m.up(e);
  if (!p.contains(fs[0]) || !p.contains(fs[1])) return false;
  Index a = m.vertices(e)[0], b = m.vertices(e)[1];
  FaceId f1 = fs[0], f2 = fs[1];
  if (!traverses(m, f1, a, b)) std::swap(f1, f2);
  if (!traverses(m, f1, a, b) || !traverses(m, f2, b, a)) return false;  // inconsistent: leave it
  const Index k = apex(m, f1, a, b), l = apex(m, f2, a, b);
  const Vec3 &pa = position(m, a), &pb = position(m, b), &pk = position(m, k), &pl = position(m, l);
  const double sum = corner_angle(pk, pa, pb) + corner_angle(pl, pa, pb);
  if (!(sum > M_PI + 1e-9)) return false;
  if (m.find<1>({k, l}).valid()) return false;
  const Vec3 n_old = (face_area_vector(m, f1) + face_area_vector(m, f2));
  const Vec3 n1 = area_vector(pa, pl, pk), n2 = area_vector(pb, pk, pl);
  if (!(n1.dot(n_old) > 0 && n2.dot(n_old) > 0)) return false;
  if (!(n1.dot(n2) > 0)) return false;
  p.drop(f1);
  p.drop(f2);
  m.remove(e);
  p.add(a, l, k);
  p.add(b, k, l);
  return true;
}

void relax_patch(Patch& p, int max_rounds) {
  SurfaceMesh& m = p.m;
  for (int round = 0; round < max_rounds; ++round) {
    bool any = false;
    std::vector<EdgeId> edges;
    for (FaceId f : p.live_faces())
      for (int i = 0; i < 3; ++i) edges.push_back(m.down(f, i));
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (EdgeId e : edges)
      if (maybe_swap(p, e)) any = true;
    if (!any) break;
  }
}

bool refine_patch(Patch& p, double alpha, std::size_t max_new_vertices) {
  SurfaceMesh& m = p.m;
  bool any = false;
  for (FaceId f : p.live_faces()) {
    if (!p.contains(f)) continue;
    if (p.new_vertices.size() >= max_new_vertices) break;
    const auto n = m.vertices(f);
    const Vec3 c = (position(m, n[0]) + position(m, n[1]) + position(m, n[2])) / 3.0;
    const double sc = (p.sigma[n[0]] + p.sigma[n[1]] + p.sigma[n[2]]) / 3.0;
    // Liepa's test, plus: the triangle is more than twice the area of an equilateral triangle of
    // edge sigma(c), so no child falls below 2/3 of that target (keeps small holes vertex-free).
    const double area = 0.5 * face_area_vector(m, f).norm();
    bool split = area > 2.0 * (std::sqrt(3.0) / 4.0) * sc * sc;
    for (Index v : n) {
      const double d = alpha * (c - position(m, v)).norm();
      if (!(d > sc && d > p.sigma[v])) split = false;
    }
    if (!split) continue;
    p.drop(f);
    m.remove(f);
    const Index nv = m.add_vertex(SurfaceVertex{c}).index;
    p.sigma[nv] = sc;
    p.new_vertices.push_back(nv);
    p.add(n[0], n[1], nv);
    p.add(n[1], n[2], nv);
    p.add(n[2], n[0], nv);
    for (int i = 0; i < 3; ++i) {
      EdgeId e = m.find<1>({n[i], n[(i + 1) % 3]});
      if (e.valid()) maybe_swap(p, e);
    }
    any = true;
  }
  return any;
}

// Thin-plate fairing: L^2 x = 0 at the new vertices, uniform umbrella weights.
void fair_patch(Patch& p) {
  SurfaceMesh& m = p.m;
  const std::size_t nu = p.new_vertices.size();
  if (nu == 0) return;
  std::unordered_map<Index, int> unknown;
  for (std::size_t i = 0; i < nu; ++i) unknown[p.new_vertices[i]] = static_cast<int>(i);
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(nu), 3);
  std::unordered_map<Index, double> coeff;
  auto add_laplacian = [&](Index pv, double w) {  // coeff += w * (L x)_p
    const auto nb = m.neighbours(VertexId(pv));
    if (nb.empty()) return;
    const double inv = 1.0 / double(nb.size());
    for (VertexId q : nb) coeff[q.index] += w * inv;
    coeff[pv] -= w;
  };
  for (std::size_t i = 0; i < nu; ++i) {
    const Index u = p.new_vertices[i];
    coeff.clear();
    const auto nb = m.neighbours(VertexId(u));
    const double inv = 1.0 / double(nb.size());
    for (VertexId q : nb) add_laplacian(q.index, inv);
    add_laplacian(u, -1.0);
    for (const auto& [q, c] : coeff) {
      auto it = unknown.find(q);
      if (it != unknown.end()) trip.emplace_back(static_cast<int>(i), it->second, c);
      else rhs.row(static_cast<Eigen::Index>(i)) -= c * position(m, q).transpose();
    }
  }
  Eigen::SparseMatrix<double> a(static_cast<Eigen::Index>(nu), static_cast<Eigen::Index>(nu));
  a.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(a);
  if (solver.info() != Eigen::Success) return;
  Eigen::MatrixXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite()) return;
  // Keep the faired positions only if no patch face folds against its pre-fairing normal.
  std::vector<Vec3> old(nu);
  std::vector<FaceId> faces = p.live_faces();
  std::vector<Vec3> normals;
  for (FaceId f : faces) normals.push_back(face_area_vector(m, f));
  for (std::size_t i = 0; i < nu; ++i) {
    old[i] = position(m, p.new_vertices[i]);
    m.data(VertexId(p.new_vertices[i])).position = x.row(static_cast<Eigen::Index>(i)).transpose();
  }
  for (std::size_t k = 0; k < faces.size(); ++k)
    if (!(face_area_vector(m, faces[k]).dot(normals[k]) > 0)) {
      for (std::size_t i = 0; i < nu; ++i) m.data(VertexId(p.new_vertices[i])).position = old[i];
      return;
    }
}

// Tangential relaxation of the inserted vertices (uniform umbrella, half steps, the move's normal
// component removed), undone where a patch face would turn by more than 60 degrees: evens out
// the triangles that fairing leaves thin without moving the patch off its faired surface.
void smooth_new_vertices(Patch& p, int iterations) {
  SurfaceMesh& m = p.m;
  for (int it = 0; it < iterations; ++it)
    for (Index u : p.new_vertices) {
      const VertexId v(u);
      const auto nb = m.neighbours(v);
      if (nb.size() < 3) continue;
      Vec3 c = Vec3::Zero();
      for (VertexId q : nb) c += position(m, q);
      c /= double(nb.size());
      const std::vector<FaceId> faces = incident_faces(m, v);
      std::vector<Vec3> before;
      Vec3 nsum = Vec3::Zero();
      for (FaceId f : faces) {
        before.push_back(face_area_vector(m, f));
        nsum += before.back();
      }
      if (nsum.squaredNorm() == 0) continue;
      const Vec3 n = nsum.normalized(), x = position(m, v);
      Vec3 d = c - x;
      d -= d.dot(n) * n;
      m.data(v).position = x + 0.5 * d;
      for (std::size_t i = 0; i < faces.size(); ++i) {
        const Vec3 a = face_area_vector(m, faces[i]);
        if (!(a.dot(before[i]) > 0.5 * a.norm() * before[i].norm())) {
          m.data(v).position = x;
          break;
        }
      }
    }
}

}  // namespace

FillHolesStats fill_holes(SurfaceMesh& mesh, const FillHolesOptions& o) {
  if (!(o.density > 0) || !std::isfinite(o.density))
    throw InvalidArgument("fill_holes: density must be a positive number, got " + std::to_string(o.density));
  FillHolesStats stats;
  SurfaceMesh backup;
  if (o.progress) backup = mesh;

  // Hole half-edges: boundary edge a -> b in its face gives b -> a.
  const std::size_t cap = mesh.capacity<0>();
  std::vector<Index> out_next(cap, kInvalidIndex);
  std::vector<std::uint32_t> out_count(cap, 0), in_count(cap, 0);
  std::vector<Index> parent(cap);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](Index a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  std::vector<std::uint8_t> on_boundary(cap, 0);
  for (EdgeId e : mesh.boundary_facets()) {
    const FaceId f = mesh.up(e)[0];
    Index a = mesh.vertices(e)[0], b = mesh.vertices(e)[1];
    if (!traverses(mesh, f, a, b)) std::swap(a, b);
    out_next[b] = a;
    ++out_count[b];
    ++in_count[a];
    on_boundary[a] = on_boundary[b] = 1;
    const Index ra = root(a), rb = root(b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  // One boundary component per root, in order of the smallest vertex.
  std::vector<Index> comp_of_root(cap, kInvalidIndex);
  std::vector<std::vector<Index>> comps;
  for (Index v = 0; v < cap; ++v) {
    if (!on_boundary[v]) continue;
    const Index r = root(v);
    if (comp_of_root[r] == kInvalidIndex) {
      comp_of_root[r] = static_cast<Index>(comps.size());
      comps.emplace_back();
    }
    comps[comp_of_root[r]].push_back(v);
  }
  stats.holes_found = comps.size();

  // Sigma (Liepa): mean length of the edges at each boundary vertex, before filling.
  auto sigma_of = [&](Index v) {
    double s = 0;
    int k = 0;
    mesh.for_each_up(VertexId(v), [&](EdgeId e) {
      s += edge_length(mesh, e);
      ++k;
    });
    return k ? s / k : 0.0;
  };

  PolygonTriangulationScratch scratch;
  for (std::size_t h = 0; h < comps.size(); ++h) {
    if (o.progress && !o.progress(double(h) / double(comps.size()), "filling hole " + std::to_string(h + 1))) {
      mesh = std::move(backup);
      throw Cancelled();
    }
    HoleReport rep;
    const auto& comp = comps[h];
    bool simple = true;
    for (Index v : comp)
      if (out_count[v] != 1 || in_count[v] != 1) simple = false;
    std::vector<Index> loop;
    if (simple) {
      Index cur = comp[0];
      do {
        loop.push_back(cur);
        cur = out_next[cur];
      } while (cur != comp[0] && loop.size() <= comp.size());
      if (cur != comp[0] || loop.size() != comp.size()) simple = false;
    }
    if (!simple) {
      rep.status = HoleStatus::nonmanifold;
      rep.loop = comp;
      stats.holes.push_back(std::move(rep));
      continue;
    }
    rep.loop = loop;
    const std::size_t n = loop.size();
    if (n > o.max_hole_edges) {
      rep.status = HoleStatus::too_large;
      stats.holes.push_back(std::move(rep));
      continue;
    }
    PolygonInput poly;
    poly.points.resize(n);
    poly.edge_normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      poly.points[i] = position(mesh, loop[i]);
      const EdgeId e = mesh.find<1>({loop[i], loop[(i + 1) % n]});
      poly.edge_normals[i] = face_normal(mesh, mesh.up(e)[0]);
    }
    poly.chord_allowed = [&](int i, int j) { return !mesh.find<1>({loop[i], loop[j]}).valid(); };
    if (n == 3)
      poly.triangle_allowed = [&](int i, int j, int k) { return !mesh.find<2>({loop[i], loop[j], loop[k]}).valid(); };
    PolygonTriangulationOptions popt;
    popt.objective = TriangulationObjective::min_dihedral;
    popt.min_edge_dot = -0.5;
    PolygonTriangulation tri = triangulate_polygon(poly, popt, &scratch);
    if (!tri.ok) {
      popt.min_edge_dot = -1.0;
      tri = triangulate_polygon(poly, popt, &scratch);
    }
    if (!tri.ok) {
      rep.status = HoleStatus::no_valid_triangulation;
      stats.holes.push_back(std::move(rep));
      continue;
    }
    Patch patch{mesh, o.marker, {}, {}, {}, {}};
    for (Index v : loop) patch.sigma[v] = sigma_of(v);
    for (const auto& t : tri.triangles) patch.add(loop[t[0]], loop[t[1]], loop[t[2]]);
    if (o.refine) {
      relax_patch(patch, 8);
      // Bound the work: a patch never needs more vertices than its area over the smallest
      // target triangle; 100 n^2 is far above that for any sane hole.
      const std::size_t max_new = 100 * n * n + 1000;
      for (int round = 0; round < 200; ++round) {
        if (!refine_patch(patch, o.density, max_new)) break;
        relax_patch(patch, 8);
      }
      if (o.fair && !patch.new_vertices.empty()) {
        fair_patch(patch);
        relax_patch(patch, 8);
        for (int k = 0; k < 3; ++k) {
          smooth_new_vertices(patch, 2);
          relax_patch(patch, 8);
        }
      }
    }
    const auto faces = patch.live_faces();
    for (FaceId f : faces) {
      const auto a = face_angles(mesh, f);
      stats.min_angle_new_deg = std::min(stats.min_angle_new_deg, *std::min_element(a.begin(), a.end()) * 180.0 / M_PI);
    }
    rep.status = HoleStatus::filled;
    rep.faces_added = faces.size();
    rep.vertices_added = patch.new_vertices.size();
    stats.faces_added += rep.faces_added;
    stats.vertices_added += rep.vertices_added;
    ++stats.holes_filled;
    stats.holes.push_back(std::move(rep));
  }
  for (const auto& r : stats.holes)
    if (r.status != HoleStatus::filled) stats.unfilled_vertices.insert(stats.unfilled_vertices.end(), r.loop.begin(), r.loop.end());
  std::sort(stats.unfilled_vertices.begin(), stats.unfilled_vertices.end());
  stats.unfilled_vertices.erase(std::unique(stats.unfilled_vertices.begin(), stats.unfilled_vertices.end()),
                                stats.unfilled_vertices.end());
  if (o.progress) o.progress(1.0, "fill holes done");
  return stats;
}

}  // namespace gamer
