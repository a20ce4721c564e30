// triangulate_polygon: optimality against brute force, validity constraints, orientation.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "gamer/mesh/polygon_triangulation.h"

namespace gamer {
namespace {

double tri_min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto ang = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    return std::acos(std::clamp((q - p).normalized().dot((r - p).normalized()), -1.0, 1.0));
  };
  return std::min({ang(a, b, c), ang(b, c, a), ang(c, a, b)});
}

// Best max-min angle over all triangulations of p[i..j] (Catalan enumeration, independent of the DP).
double brute_force(const std::vector<Vec3>& p, int i, int j) {
  if (j - i < 2) return M_PI;
  double best = -1;
  for (int m = i + 1; m < j; ++m)
    best = std::max(best, std::min({brute_force(p, i, m), brute_force(p, m, j), tri_min_angle(p[i], p[m], p[j])}));
  return best;
}

void expect_is_triangulation(const PolygonTriangulation& t, int n) {
  ASSERT_TRUE(t.ok);
  ASSERT_EQ(t.triangles.size(), std::size_t(n - 2));
  // Each polygon edge once, each chord twice, every triangle increasing.
  std::map<std::pair<int, int>, int> uses;
  for (const auto& tr : t.triangles) {
    EXPECT_LT(tr[0], tr[1]);
    EXPECT_LT(tr[1], tr[2]);
    for (int e = 0; e < 3; ++e) {
      int a = tr[e], b = tr[(e + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (const auto& [e, k] : uses) {
    const bool polygon_edge = e.second == e.first + 1 || (e.first == 0 && e.second == n - 1);
    EXPECT_EQ(k, polygon_edge ? 1 : 2) << e.first << "-" << e.second;
  }
}

TEST(PolygonTriangulation, MatchesBruteForceOnRandomConvexPolygons) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 3 + trial % 7;
    std::vector<double> angles(n);
    for (double& a : angles) a = u(rng) * 2 * M_PI;
    std::sort(angles.begin(), angles.end());
    PolygonInput in;
    for (double a : angles) in.points.emplace_back(std::cos(a) * (1 + 0.3 * u(rng)), std::sin(a), 0.1 * u(rng));
    const PolygonTriangulation t = triangulate_polygon(in);
    expect_is_triangulation(t, n);
    EXPECT_NEAR(t.min_angle, brute_force(in.points, 0, n - 1), 1e-9) << "trial " << trial;
  }
}

TEST(PolygonTriangulation, SquareGivesFortyFiveDegreesAndKeepsOrientation) {
  PolygonInput in;
  in.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};  // counter-clockwise about +z
  const PolygonTriangulation t = triangulate_polygon(in);
  expect_is_triangulation(t, 4);
  EXPECT_NEAR(t.min_angle, M_PI / 4, 1e-12);
  for (const auto& tr : t.triangles) {
    const Vec3 nrm = (in.points[tr[1]] - in.points[tr[0]]).cross(in.points[tr[2]] - in.points[tr[0]]);
    EXPECT_GT(nrm.z(), 0);
  }
}

TEST(PolygonTriangulation, NonConvexPolygonDoesNotFoldAgainstReference) {
  // An arrow-head: vertex 2 is reflex. Fanning from vertex 0 would be fine, from 2 it folds.
  PolygonInput in;
  in.points = {{0, 0, 0}, {2, 0, 0}, {1, 0.3, 0}, {2, 2, 0}, {0, 2, 0}};
  in.reference_normal = Vec3(0, 0, 1);
  const PolygonTriangulation t = triangulate_polygon(in);
  expect_is_triangulation(t, 5);
  for (const auto& tr : t.triangles) {
    const Vec3 nrm = (in.points[tr[1]] - in.points[tr[0]]).cross(in.points[tr[2]] - in.points[tr[0]]);
    EXPECT_GT(nrm.z(), 0) << tr[0] << tr[1] << tr[2];
  }
}

TEST(PolygonTriangulation, RefusedChordsAreNeverUsed) {
  PolygonInput in;
  for (int i = 0; i < 7; ++i) in.points.emplace_back(std::cos(2 * M_PI * i / 7), std::sin(2 * M_PI * i / 7), 0);
  in.chord_allowed = [](int i, int j) { return i != 0 && j != 0; };  // vertex 0 gets no chord: it must be an ear
  const PolygonTriangulation t = triangulate_polygon(in);
  expect_is_triangulation(t, 7);
  for (const auto& tr : t.triangles)
    if (tr[0] == 0) {
      EXPECT_EQ((std::array<int, 3>{0, 1, 6}), tr);
    }
}

TEST(PolygonTriangulation, ChordsAreAskedAboutOnlyWhenTheBestTriangulationUsesThem) {
  // A stretched hexagon: the best triangulation is the same whether chord 1-4 (not in it) is
  // refused or not, and the test is asked only of the n - 3 chords of that triangulation.
  PolygonInput in;
  for (int i = 0; i < 6; ++i) in.points.emplace_back(3 * std::cos(2 * M_PI * i / 6), std::sin(2 * M_PI * i / 6), 0);
  const PolygonTriangulation free = triangulate_polygon(in);
  expect_is_triangulation(free, 6);
  std::set<std::pair<int, int>> chords;
  for (const auto& tr : free.triangles)
    for (auto [a, b] : {std::pair{tr[0], tr[1]}, std::pair{tr[1], tr[2]}, std::pair{tr[0], tr[2]}})
      if (b - a > 1 && !(a == 0 && b == 5)) chords.insert({a, b});
  ASSERT_EQ(chords.size(), 3u);
  std::pair<int, int> unused{-1, -1};
  for (int i = 0; i < 6 && unused.first < 0; ++i)
    for (int j = i + 2; j < 6; ++j)
      if (!(i == 0 && j == 5) && !chords.count({i, j})) {
        unused = {i, j};
        break;
      }
  int asked = 0;
  in.chord_allowed = [&](int i, int j) {
    ++asked;
    return std::pair{i, j} != unused;
  };
  const PolygonTriangulation refused = triangulate_polygon(in);
  EXPECT_EQ(refused.triangles, free.triangles);
  EXPECT_EQ(asked, 3);
}

TEST(PolygonTriangulation, ImpossibleCasesReturnNotOk) {
  PolygonInput in;
  in.points = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(triangulate_polygon(in).ok);
  in.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  in.reference_normal = Vec3(0, 0, -1);  // every triangle would face away
  EXPECT_FALSE(triangulate_polygon(in).ok);
  in.reference_normal = Vec3::Zero();
  in.chord_allowed = [](int, int) { return false; };  // a quad needs a chord
  EXPECT_FALSE(triangulate_polygon(in).ok);
  PolygonInput line;
  line.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};  // degenerate
  EXPECT_FALSE(triangulate_polygon(line).ok);
}

TEST(PolygonTriangulation, DihedralObjectiveFollowsABentLoop) {
  // A saddle-like skew quad: the two diagonals give different creases; Liepa's weight picks the
  // flatter one. Corners (0,0,0),(1,0,h),(1,1,0),(0,1,h): diagonal 0-2 joins the low corners.
  PolygonInput in;
  in.points = {{0, 0, 0}, {1, 0, 0.5}, {1, 1, 0}, {0, 1, 0.5}};
  PolygonTriangulationOptions o;
  o.objective = TriangulationObjective::min_dihedral;
  const PolygonTriangulation t = triangulate_polygon(in, o);
  expect_is_triangulation(t, 4);
  // Both diagonals of this symmetric quad give the same crease angle; check it is the true one.
  auto normal = [&](const std::array<int, 3>& tr) {
    return (in.points[tr[1]] - in.points[tr[0]]).cross(in.points[tr[2]] - in.points[tr[0]]).normalized();
  };
  const double crease = std::acos(normal(t.triangles[0]).dot(normal(t.triangles[1])));
  EXPECT_NEAR(t.max_dihedral, crease, 1e-12);
  EXPECT_GT(crease, 0.1);
}

}  // namespace
}  // namespace gamer
