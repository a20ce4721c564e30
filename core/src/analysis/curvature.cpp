// MDSB and osculating-jet curvature (curvature.h).
#include "gamer/analysis/curvature.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "gamer/error.h"
#include "gamer/mesh/geometry.h"
#include "mesh/parallel_schedule.h"

namespace gamer {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Vertex -> incident faces, in face order.
struct VertexFaces {
  std::vector<Index> offset, face;
  VertexFaces(std::size_t nv, const std::vector<Triangle>& F) : offset(nv + 1, 0), face(3 * F.size()) {
    for (const auto& t : F)
      for (Index v : t) ++offset[v + 1];
    for (std::size_t v = 0; v < nv; ++v) offset[v + 1] += offset[v];
    std::vector<Index> pos(offset.begin(), offset.end() - 1);
    for (std::size_t f = 0; f < F.size(); ++f)
      for (Index v : F[f]) face[pos[v]++] = static_cast<Index>(f);
  }
  Index begin(Index v) const { return offset[v]; }
  Index end(Index v) const { return offset[v + 1]; }
};

int corner_of(const Triangle& t, Index v) { return t[0] == v ? 0 : (t[1] == v ? 1 : 2); }

// Distinct neighbours of v (sorted) and whether v is on the boundary (an edge in exactly one face).
void one_ring(const std::vector<Triangle>& F, const VertexFaces& vf, Index v, std::vector<Index>& scratch,
              std::vector<Index>& out, bool& boundary) {
  scratch.clear();
  for (Index k = vf.begin(v); k < vf.end(v); ++k) {
    const Triangle& t = F[vf.face[k]];
    const int c = corner_of(t, v);
    scratch.push_back(t[(c + 1) % 3]);
    scratch.push_back(t[(c + 2) % 3]);
  }
  std::sort(scratch.begin(), scratch.end());
  out.clear();
  boundary = false;
  for (std::size_t i = 0; i < scratch.size();) {
    std::size_t j = i;
    while (j < scratch.size() && scratch[j] == scratch[i]) ++j;
    if (j - i == 1) boundary = true;
    out.push_back(scratch[i]);
    i = j;
  }
}

void check(const SurfaceArrays& a, const CurvatureOptions& o) {
  for (std::size_t f = 0; f < a.faces.size(); ++f)
    for (Index v : a.faces[f])
      if (v >= a.vertices.size())
        throw MeshError("curvature: face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                        " but there are only " + std::to_string(a.vertices.size()) + " vertices");
  if (o.jet_degree < 2 || o.jet_degree > 4)
    throw InvalidArgument("curvature: jet_degree must be 2, 3 or 4 (got " + std::to_string(o.jet_degree) + ")");
  if (o.jet_rings < 1 || o.jet_rings > 8)
    throw InvalidArgument("curvature: jet_rings must be between 1 and 8 (got " + std::to_string(o.jet_rings) + ")");
  if (o.smoothing_passes < 0)
    throw InvalidArgument("curvature: smoothing_passes must be >= 0 (got " + std::to_string(o.smoothing_passes) + ")");
}

// What corner k of a face contributes at its vertex: angle, unit-normal weight, and for MDSB the
// cot-weighted edge vectors and the mixed-area share. Computed on the fly per incidence (no per-face
// buffers: on big meshes memory traffic costs more than recomputing).
struct CornerTerms {
  double angle = 0, area = 0;
  Vec3 normal = Vec3::Zero(), laplace = Vec3::Zero();
};

inline CornerTerms corner_terms(const Vec3* p, int k, bool mdsb) {
  CornerTerms t;
  const int j = (k + 1) % 3, l = (k + 2) % 3;
  const Vec3 ekj = p[j] - p[k], ekl = p[l] - p[k], ejl = p[l] - p[j];
  const Vec3 n = ekj.cross(ekl);
  const double twice_area = n.norm();
  t.angle = std::atan2(twice_area, ekj.dot(ekl));
  if (!(twice_area > 0)) return t;
  t.normal = n / twice_area;
  if (!mdsb) return t;
  // Cotangents at the other two corners: cot = dot / |cross| and |cross| = twice the area.
  const double dk = ekj.dot(ekl), dj = -ekj.dot(ejl), dl = ekl.dot(ejl);
  const double cot_j = dj / twice_area, cot_l = dl / twice_area;
  // Edge k-j is opposite corner l, edge k-l opposite corner j.
  t.laplace = -(cot_l * ekj + cot_j * ekl);
  const double A = 0.5 * twice_area;
  if (dk >= 0 && dj >= 0 && dl >= 0)
    t.area = (ekj.squaredNorm() * cot_l + ekl.squaredNorm() * cot_j) / 8.0;
  else
    t.area = dk < 0 ? A / 2 : A / 4;
  return t;
}

// Coefficients b of z = sum b_ij (x/h)^i (y/h)^j (monomials by total degree, x powers first).
template <int D>
Eigen::Matrix<double, (D + 1) * (D + 2) / 2, 1> fit_jet(const std::vector<Vec3>& local, double h) {
  constexpr int N = (D + 1) * (D + 2) / 2;
  Eigen::Matrix<double, N, N> AtA = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, 1> Atz = Eigen::Matrix<double, N, 1>::Zero(), mono;
  for (const Vec3& q : local) {
    const double x = q.x() / h, y = q.y() / h;
    double xp[D + 1], yp[D + 1];
    xp[0] = yp[0] = 1;
    for (int k = 1; k <= D; ++k) {
      xp[k] = xp[k - 1] * x;
      yp[k] = yp[k - 1] * y;
    }
    int col = 0;
    for (int t = 0; t <= D; ++t)
      for (int i = t; i >= 0; --i) mono[col++] = xp[i] * yp[t - i];
    AtA.noalias() += mono * mono.transpose();
    Atz.noalias() += q.z() * mono;
  }
  return AtA.ldlt().solve(Atz);
}

void finish_principal(CurvatureField& r, std::size_t v, double H, double K) {
  const double disc = std::sqrt(std::max(H * H - K, 0.0));
  r.k1[v] = H + disc;
  r.k2[v] = H - disc;
}

}  // namespace

CurvatureMethod curvature_method_from_string(const std::string& name) {
  if (name == "mdsb") return CurvatureMethod::mdsb;
  if (name == "jet" || name == "jets") return CurvatureMethod::jet;
  throw MeshError("curvature: unknown method '" + name + "' (use 'mdsb' or 'jet')");
}
const char* to_string(CurvatureMethod m) { return m == CurvatureMethod::mdsb ? "mdsb" : "jet"; }

CurvatureField curvature(const SurfaceArrays& arrays, const CurvatureOptions& o) {
  check(arrays, o);
  const auto& V = arrays.vertices;
  const auto& F = arrays.faces;
  const std::size_t nv = V.size();
  const std::ptrdiff_t snv = static_cast<std::ptrdiff_t>(nv);
  const bool mdsb = o.method == CurvatureMethod::mdsb;
  const VertexFaces vf(nv, F);

  CurvatureField r;
  r.mean.assign(nv, 0);
  r.gaussian.assign(nv, 0);
  r.k1.assign(nv, 0);
  r.k2.assign(nv, 0);
  r.deviatoric.assign(nv, 0);
  r.normals.assign(nv, Vec3::Zero());
  r.boundary.assign(nv, 0);
  if (!mdsb) {
    r.direction1.assign(nv, Vec3::Zero());
    r.direction2.assign(nv, Vec3::Zero());
  }
  // 1-rings, kept only where needed: boundary filling (MDSB) and smoothing.
  std::vector<std::vector<Index>> rings(nv);
  const bool keep_all_rings = o.smoothing_passes > 0;
  std::size_t underdetermined = 0;

#pragma omp parallel reduction(+ : underdetermined)
  {
    std::vector<Index> scratch, nbrs;
    // Jets scratch.
    std::vector<Index> stamp(mdsb ? 0 : nv, kInvalidIndex), pts, frontier, next;
    std::vector<Vec3> local;
    const int d = o.jet_degree;
    const int unknowns = (d + 1) * (d + 2) / 2;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t vi = 0; vi < snv; ++vi) {
      const Index v = static_cast<Index>(vi);
      bool on_boundary = false;
      one_ring(F, vf, v, scratch, nbrs, on_boundary);
      if (keep_all_rings || on_boundary) rings[v] = nbrs;
      r.boundary[v] = on_boundary;
      Vec3 n = Vec3::Zero();
      double area = 0, angle_sum = 0;
      Vec3 lap = Vec3::Zero();
      for (Index k = vf.begin(v); k < vf.end(v); ++k) {
        const Triangle& t = F[vf.face[k]];
        const Vec3 p[3] = {V[t[0]], V[t[1]], V[t[2]]};
        const CornerTerms ct = corner_terms(p, corner_of(t, v), mdsb);
        n += ct.angle * ct.normal;
        angle_sum += ct.angle;
        area += ct.area;
        lap += ct.laplace;
      }
      if (n.norm() > 0) n.normalize();
      r.normals[v] = n;
      if (vf.begin(v) == vf.end(v)) continue;  // isolated
      if (mdsb) {
        if (!(area > 0)) continue;
        const double H = 0.5 * (lap / (2 * area)).dot(n);
        const double K = (2 * kPi - angle_sum) / area;
        r.mean[v] = H;
        r.gaussian[v] = K;
        finish_principal(r, v, H, K);
        continue;
      }
      // ---- jet fit: gather the neighbourhood ring by ring.
      pts.clear();
      pts.push_back(v);
      stamp[v] = v;
      frontier.assign(1, v);
      int ring_count = 0;
      while (!frontier.empty() &&
             (ring_count < o.jet_rings || pts.size() * 2 < static_cast<std::size_t>(3 * unknowns)) &&
             ring_count < o.jet_rings + 6) {
        next.clear();
        for (Index u : frontier)
          for (Index k = vf.begin(u); k < vf.end(u); ++k)
            for (Index w : F[vf.face[k]])
              if (stamp[w] != v) {
                stamp[w] = v;
                next.push_back(w);
                pts.push_back(w);
              }
        frontier.swap(next);
        ++ring_count;
      }
      if (pts.size() <= static_cast<std::size_t>(unknowns)) {
        ++underdetermined;
        continue;
      }
      // PCA frame.
      Vec3 centroid = Vec3::Zero();
      for (Index w : pts) centroid += V[w];
      centroid /= double(pts.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (Index w : pts) {
        const Vec3 q = V[w] - centroid;
        cov += q * q.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(cov);
      Vec3 ez = es.eigenvectors().col(0);  // smallest eigenvalue: the normal
      if (n.squaredNorm() > 0 && ez.dot(n) < 0) ez = -ez;
      Vec3 ex = es.eigenvectors().col(2);
      ex = (ex - ex.dot(ez) * ez).normalized();
      const Vec3 ey = ez.cross(ex);
      // Fit z = sum b_ij (x/h)^i (y/h)^j.
      local.resize(pts.size());
      double h2 = 0;
      for (std::size_t k = 0; k < pts.size(); ++k) {
        const Vec3 q = V[pts[k]] - V[v];
        local[k] = Vec3(q.dot(ex), q.dot(ey), q.dot(ez));
        h2 = std::max(h2, local[k].x() * local[k].x() + local[k].y() * local[k].y());
      }
      const double h = std::sqrt(h2);
      if (!(h > 0)) {
        ++underdetermined;
        continue;
      }
      // Least squares by the normal equations of the scaled monomials (well conditioned: |x|, |y| <= 1),
      // solved by a pivoted Cholesky (LDLT) on fixed-size matrices.
      Eigen::Matrix<double, 15, 1> b;
      switch (d) {
        case 2: b.head<6>() = fit_jet<2>(local, h); break;
        case 3: b.head<10>() = fit_jet<3>(local, h); break;
        default: b = fit_jet<4>(local, h); break;
      }
      const double fx = b[1] / h, fy = b[2] / h, fxx = 2 * b[3] / (h * h), fxy = b[4] / (h * h),
                   fyy = 2 * b[5] / (h * h);
      const double W = std::sqrt(1 + fx * fx + fy * fy);
      Eigen::Matrix2d I, II;
      I << 1 + fx * fx, fx * fy, fx * fy, 1 + fy * fy;
      // Second fundamental form w.r.t. the inward normal, so that convex (outward) is positive.
      II << -fxx / W, -fxy / W, -fxy / W, -fyy / W;
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> ges(II, I);
      const Eigen::Vector2d kv = ges.eigenvalues();  // ascending
      const Eigen::Matrix2d ev = ges.eigenvectors();
      r.k1[v] = kv[1];
      r.k2[v] = kv[0];
      auto direction = [&](const Eigen::Vector2d& a) {
        const Vec3 t = a[0] * (ex + fx * ez) + a[1] * (ey + fy * ez);
        return Vec3(t.normalized());
      };
      r.direction1[v] = direction(ev.col(1));
      r.direction2[v] = direction(ev.col(0));
      r.mean[v] = 0.5 * (kv[0] + kv[1]);
      r.gaussian[v] = kv[0] * kv[1];
    }
  }
  r.underdetermined_fits = underdetermined;
  for (std::size_t v = 0; v < nv; ++v) r.isolated_vertices += vf.begin(static_cast<Index>(v)) == vf.end(static_cast<Index>(v));

  // MDSB boundary vertices: take the average of interior (then already filled) neighbours.
  if (mdsb) {
    std::vector<std::uint8_t> filled(nv);
    for (std::size_t v = 0; v < nv; ++v) filled[v] = !r.boundary[v];
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<std::uint8_t> now = filled;
      std::vector<double> H = r.mean, K = r.gaussian;
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk)
      for (std::ptrdiff_t v = 0; v < snv; ++v) {
        if (filled[v]) continue;
        double h = 0, k = 0;
        int count = 0;
        for (Index w : rings[v])
          if (filled[w]) {
            h += r.mean[w];
            k += r.gaussian[w];
            ++count;
          }
        if (count == 0) continue;
        H[v] = h / count;
        K[v] = k / count;
        now[v] = 1;
      }
      r.mean.swap(H);
      r.gaussian.swap(K);
      filled.swap(now);
    }
    for (std::size_t v = 0; v < nv; ++v)
      if (r.boundary[v]) finish_principal(r, v, r.mean[v], r.gaussian[v]);
  }

  // Smoothing of k1, k2 (Jacobi over the 1-ring, the vertex included).
  for (int pass = 0; pass < o.smoothing_passes; ++pass) {
    std::vector<double> k1 = r.k1, k2 = r.k2;
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk)
    for (std::ptrdiff_t v = 0; v < snv; ++v) {
      if (rings[v].empty()) continue;
      double a = r.k1[v], b = r.k2[v];
      for (Index w : rings[v]) {
        a += r.k1[w];
        b += r.k2[w];
      }
      k1[v] = a / double(rings[v].size() + 1);
      k2[v] = b / double(rings[v].size() + 1);
    }
    r.k1.swap(k1);
    r.k2.swap(k2);
  }
  if (o.smoothing_passes > 0)
    for (std::size_t v = 0; v < nv; ++v) {
      r.mean[v] = 0.5 * (r.k1[v] + r.k2[v]);
      r.gaussian[v] = r.k1[v] * r.k2[v];
    }
  for (std::size_t v = 0; v < nv; ++v) r.deviatoric[v] = 0.5 * (r.k1[v] - r.k2[v]);
  return r;
}

CurvatureField curvature(const SurfaceMesh& mesh, const CurvatureOptions& options) {
  std::vector<Index> rows;
  CurvatureField r = curvature(to_arrays(mesh, &rows), options);
  r.vertex_ids = std::move(rows);
  return r;
}

}  // namespace gamer
