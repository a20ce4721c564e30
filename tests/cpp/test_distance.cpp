// Point-to-triangle distance, BVH nearest queries and Hausdorff / RMS distances.
#include <gtest/gtest.h>

#include <random>

#include "gamer/analysis/distance.h"
#include "gamer/error.h"
#include "gamer/mesh/primitives.h"

using namespace gamer;

namespace {
SurfaceArrays moved(SurfaceArrays s, const Vec3& d, double scale = 1.0) {
  for (auto& v : s.vertices) v = v * scale + d;
  return s;
}
}  // namespace

TEST(Distance, ClosestPointMatchesDenseSampling) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 50; ++t) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p = 2 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 q = closest_point_on_triangle(p, a, b, c);
    // q lies in the triangle: barycentric coordinates in [0, 1].
    const Vec3 n = (b - a).cross(c - a);
    EXPECT_NEAR((q - a).dot(n), 0.0, 1e-12);
    const double exact = (q - p).norm();
    double sampled = 1e300;
    const int m = 300;
    for (int i = 0; i <= m; ++i)
      for (int j = 0; i + j <= m; ++j)
        sampled = std::min(sampled, (a + (b - a) * (double(i) / m) + (c - a) * (double(j) / m) - p).norm());
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_GE(exact, sampled - 0.02);  // sample spacing ~ edge / 300
  }
}

TEST(Distance, BvhNearestEqualsBruteForce) {
  const SurfaceArrays s = torus(1.0, 0.3, 30, 14);
  const SurfaceDistanceIndex index(s);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int t = 0; t < 300; ++t) {
    const Vec3 p(u(rng), u(rng), u(rng) * 0.5);
    double brute = 1e300;
    for (const auto& f : s.faces)
      brute = std::min(brute, (closest_point_on_triangle(p, s.vertices[f[0]], s.vertices[f[1]], s.vertices[f[2]]) - p).norm());
    EXPECT_DOUBLE_EQ(index.distance(p), brute);
  }
}

TEST(Distance, ParallelPlanesAreAtTheirOffset) {
  const SurfaceArrays a = grid(8, 8), b = moved(grid(5, 7), Vec3(0, 0, 0.25));
  const SurfaceDistance d = surface_distance(a, b);
  EXPECT_NEAR(d.hausdorff, 0.25, 1e-12);
  EXPECT_NEAR(d.rms, 0.25, 1e-12);
  EXPECT_NEAR(d.a_to_b.mean, 0.25, 1e-12);
  EXPECT_NEAR(d.diagonal, std::sqrt(2.0 + 0.0625), 1e-12);
  EXPECT_NEAR(d.relative_hausdorff, 0.25 / d.diagonal, 1e-15);
  // Vertices (81) plus 4 points in each of 128 faces.
  EXPECT_EQ(d.a_to_b.samples, 81u + 4u * 128u);
}

TEST(Distance, OneSidedIsAsymmetric) {
  // A is the quarter [0, 0.5]^2 of B = [0, 1]^2 in the same plane: A lies on B, B's far corner is
  // sqrt(0.5) from A.
  const SurfaceArrays b = grid(4, 4), a = moved(grid(2, 2), Vec3::Zero(), 0.5);
  const SurfaceDistance d = surface_distance(a, b);
  EXPECT_NEAR(d.a_to_b.max, 0.0, 1e-15);
  EXPECT_NEAR(d.b_to_a.max, std::sqrt(0.5), 1e-12);
  EXPECT_TRUE(d.b_to_a.worst_point.isApprox(Vec3(1, 1, 0)));
  EXPECT_NEAR(d.hausdorff, std::sqrt(0.5), 1e-12);
}

TEST(Distance, ConcentricSpheresBoundedByRadii) {
  const SurfaceArrays a = icosphere(3, 1.0), b = icosphere(3, 1.1);
  const SurfaceDistance d = surface_distance(a, b);
  // Every point of A is within [inscribed(B) - 1, 0.1] of B; the inscribed radius of B's faces is
  // > 1.1 * 0.99 at this level (edge angle ~ 0.15 rad).
  EXPECT_LE(d.a_to_b.max, 0.1 + 1e-12);
  EXPECT_GT(d.a_to_b.max, 0.08);
  EXPECT_NEAR(surface_distance(a, a).hausdorff, 0.0, 1e-12);
}

TEST(Distance, Errors) {
  SurfaceArrays empty;
  EXPECT_THROW(surface_distance(empty, grid(1, 1)), MeshError);
  try {
    surface_distance(grid(1, 1), empty);
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos);
  }
  DistanceOptions o;
  o.face_sample_order = -1;
  EXPECT_THROW(surface_distance(grid(1, 1), grid(1, 1), o), InvalidArgument);
  SurfaceArrays bad = grid(1, 1);
  bad.faces[0][2] = 50;
  EXPECT_THROW(surface_distance(bad, grid(1, 1)), MeshError);
}
