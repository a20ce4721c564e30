// Curvature accuracy on analytic shapes (sphere, torus, cylinder), sign convention, boundary
// handling, smoothing, thread independence and errors.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "gamer/analysis/curvature.h"
#include "gamer/error.h"
#include "gamer/mesh/primitives.h"

using namespace gamer;

namespace {
const double kPi = std::acos(-1.0);

// Open cylinder about the z axis, radius r, height h: n around, m rows of quads split in two.
SurfaceArrays cylinder(double r, double h, int n, int m) {
  SurfaceArrays a;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i) {
      const double t = 2 * kPi * i / n;
      a.vertices.push_back(Vec3(r * std::cos(t), r * std::sin(t), h * j / m));
    }
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const Index p = j * n + i, q = j * n + (i + 1) % n, s = (j + 1) * n + i, t = (j + 1) * n + (i + 1) % n;
      a.faces.push_back({p, q, t});  // outward: counter-clockwise seen from outside
      a.faces.push_back({p, t, s});
    }
  return a;
}

CurvatureOptions jets() {
  CurvatureOptions o;
  o.method = CurvatureMethod::jet;
  return o;
}

double rel(double got, double want) { return std::abs(got - want) / std::abs(want); }
}  // namespace

TEST(Curvature, SphereMeanAndGaussianBothMethods) {
  const double r = 2.5;
  const SurfaceArrays s = icosphere(4, r);
  for (const CurvatureOptions& o : {CurvatureOptions{}, jets()}) {
    const CurvatureField c = curvature(s, o);
    double worst_h = 0, worst_k = 0;
    for (std::size_t v = 0; v < s.vertices.size(); ++v) {
      worst_h = std::max(worst_h, rel(c.mean[v], 1 / r));
      worst_k = std::max(worst_k, rel(c.gaussian[v], 1 / (r * r)));
      EXPECT_GE(c.k1[v], c.k2[v]);
      EXPECT_NEAR(c.deviatoric[v], 0.5 * (c.k1[v] - c.k2[v]), 1e-12);
      EXPECT_FALSE(c.boundary[v]);
    }
    EXPECT_LT(worst_h, 0.02) << to_string(o.method);
    EXPECT_LT(worst_k, 0.03) << to_string(o.method);
  }
}

TEST(Curvature, InwardOrientationFlipsTheSign) {
  SurfaceArrays s = icosphere(3, 1.0);
  for (auto& f : s.faces) std::swap(f[1], f[2]);
  for (const CurvatureOptions& o : {CurvatureOptions{}, jets()}) {
    const CurvatureField c = curvature(s, o);
    for (std::size_t v = 0; v < s.vertices.size(); ++v) {
      EXPECT_LT(c.mean[v], -0.95);
      EXPECT_GT(c.gaussian[v], 0.9);  // K does not depend on orientation
    }
  }
}

TEST(Curvature, TorusInnerAndOuterEquator) {
  const double R = 1.0, r = 0.5;
  const SurfaceArrays t = torus(R, r, 120, 60);
  for (const CurvatureOptions& o : {CurvatureOptions{}, jets()}) {
    const CurvatureField c = curvature(t, o);
    int outer = 0, inner = 0;
    for (std::size_t v = 0; v < t.vertices.size(); ++v) {
      const Vec3& p = t.vertices[v];
      const double rho = std::hypot(p.x(), p.y());
      if (std::abs(p.z()) > 1e-9) continue;
      // Analytic (shared/data/README.md): K = cos v / (r (R + r cos v)), k_tube = 1/r,
      // k_around = cos v / (R + r cos v); v = 0 outer, v = pi inner.
      const double cv = rho > R ? 1.0 : -1.0;
      const double k_tube = 1 / r, k_around = cv / (R + r * cv);
      const double K = cv / (r * (R + r * cv)), H = 0.5 * (k_tube + k_around);
      EXPECT_LT(rel(c.k1[v], k_tube), 0.05) << to_string(o.method) << " rho " << rho;
      EXPECT_LT(rel(c.k2[v], k_around), 0.05) << to_string(o.method) << " rho " << rho;
      EXPECT_LT(rel(c.gaussian[v], K), 0.05) << to_string(o.method) << " rho " << rho;
      if (cv > 0) {
        EXPECT_LT(rel(c.mean[v], H), 0.05) << to_string(o.method);
        ++outer;
      } else {
        EXPECT_LT(std::abs(c.mean[v]), 0.05 * k_tube) << to_string(o.method);  // H = 0 there for R = 2r
        ++inner;
      }
    }
    EXPECT_EQ(outer, 120);
    EXPECT_EQ(inner, 120);
  }
}

TEST(Curvature, CylinderInteriorPrincipalCurvaturesAndDirections) {
  const double r = 0.7;
  const SurfaceArrays cyl = cylinder(r, 2.0, 96, 40);
  for (const CurvatureOptions& o : {CurvatureOptions{}, jets()}) {
    const CurvatureField c = curvature(cyl, o);
    int interior = 0, boundary = 0;
    for (std::size_t v = 0; v < cyl.vertices.size(); ++v) {
      const double z = cyl.vertices[v].z();
      if (c.boundary[v]) {
        ++boundary;
        EXPECT_TRUE(z < 1e-12 || z > 2.0 - 1e-12);
        continue;
      }
      ++interior;
      // Two rings away from the rim, so jets see a full neighbourhood.
      if (z < 0.11 || z > 1.89) continue;
      EXPECT_LT(rel(c.k1[v], 1 / r), 0.02) << to_string(o.method);
      EXPECT_LT(std::abs(c.k2[v]), 0.02 / r) << to_string(o.method);
      if (o.method == CurvatureMethod::jet) {
        EXPECT_GT(std::abs(c.direction2[v].z()), 0.99);  // k2 = 0 along the axis
        EXPECT_LT(std::abs(c.direction1[v].z()), 0.05);
      }
    }
    EXPECT_EQ(boundary, 2 * 96);
    EXPECT_EQ(interior, 39 * 96);
  }
}

TEST(Curvature, MdsbBoundaryVerticesTakeInteriorValues) {
  // Open cylinder: the rim values come from interior neighbours and so are close to 1/r too.
  const double r = 1.0;
  const SurfaceArrays cyl = cylinder(r, 1.0, 64, 16);
  const CurvatureField c = curvature(cyl);
  for (std::size_t v = 0; v < cyl.vertices.size(); ++v)
    if (c.boundary[v]) {
      EXPECT_LT(rel(c.mean[v], 0.5 / r), 0.03);
    }
  // A flat grid has zero curvature everywhere, its boundary included.
  const CurvatureField g = curvature(grid(6, 5));
  for (std::size_t v = 0; v < g.mean.size(); ++v) {
    EXPECT_NEAR(g.mean[v], 0, 1e-9);
    EXPECT_NEAR(g.gaussian[v], 0, 1e-9);
  }
}

TEST(Curvature, SmoothingReducesNoiseAndKeepsRelations) {
  SurfaceArrays s = icosphere(3, 1.0);
  // Deterministic radial noise.
  for (std::size_t v = 0; v < s.vertices.size(); ++v) s.vertices[v] *= 1.0 + 0.01 * std::sin(12.9898 * double(v));
  auto spread = [](const std::vector<double>& x) {
    double m = 0, q = 0;
    for (double a : x) m += a;
    m /= double(x.size());
    for (double a : x) q += (a - m) * (a - m);
    return std::sqrt(q / double(x.size()));
  };
  const CurvatureField raw = curvature(s);
  CurvatureOptions o;
  o.smoothing_passes = 3;
  const CurvatureField smooth = curvature(s, o);
  EXPECT_LT(spread(smooth.mean), 0.5 * spread(raw.mean));
  for (std::size_t v = 0; v < s.vertices.size(); ++v) {
    EXPECT_NEAR(smooth.mean[v], 0.5 * (smooth.k1[v] + smooth.k2[v]), 1e-12);
    EXPECT_NEAR(smooth.gaussian[v], smooth.k1[v] * smooth.k2[v], 1e-12);
  }
}

TEST(Curvature, IndependentOfThreadCount) {
  const SurfaceArrays t = torus(1.0, 0.4, 40, 20);
  for (const CurvatureOptions& o : {CurvatureOptions{}, jets()}) {
    omp_set_num_threads(1);
    const CurvatureField a = curvature(t, o);
    omp_set_num_threads(2);
    const CurvatureField b = curvature(t, o);
    EXPECT_EQ(a.mean, b.mean);
    EXPECT_EQ(a.gaussian, b.gaussian);
    EXPECT_EQ(a.k1, b.k1);
  }
}

TEST(Curvature, MeshOverloadAndIsolatedVertices) {
  SurfaceArrays s = icosphere(2);
  s.vertices.push_back(Vec3(5, 5, 5));  // isolated
  const CurvatureField c = curvature(s);
  EXPECT_EQ(c.isolated_vertices, 1u);
  EXPECT_EQ(c.mean.back(), 0.0);
  SurfaceMesh m = surface_from_arrays(s);
  const CurvatureField cm = curvature(m, jets());
  EXPECT_EQ(cm.vertex_ids.size(), s.vertices.size());
  EXPECT_EQ(cm.underdetermined_fits, 0u);
  EXPECT_EQ(cm.direction1.size(), s.vertices.size());
}

TEST(Curvature, ErrorsNameTheOption) {
  const SurfaceArrays s = icosphere(1);
  CurvatureOptions o = jets();
  o.jet_degree = 5;
  try {
    curvature(s, o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("jet_degree"), std::string::npos);
  }
  o = {};
  o.jet_rings = 0;
  EXPECT_THROW(curvature(s, o), InvalidArgument);
  o = {};
  o.smoothing_passes = -1;
  EXPECT_THROW(curvature(s, o), InvalidArgument);
  SurfaceArrays bad = s;
  bad.faces[3][1] = 999;
  EXPECT_THROW(curvature(bad), MeshError);
  EXPECT_EQ(curvature_method_from_string("jet"), CurvatureMethod::jet);
  EXPECT_THROW(curvature_method_from_string("bogus"), MeshError);
}

TEST(Curvature, HigherDegreeJetsOnSphere) {
  const SurfaceArrays s = icosphere(4, 1.0);
  for (int d : {3, 4}) {
    CurvatureOptions o = jets();
    o.jet_degree = d;
    o.jet_rings = 3;
    const CurvatureField c = curvature(s, o);
    double worst = 0;
    for (double h : c.mean) worst = std::max(worst, rel(h, 1.0));
    EXPECT_LT(worst, 0.02) << d;
    EXPECT_EQ(c.underdetermined_fits, 0u);
  }
}
