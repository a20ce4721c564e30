// Exact triangle-triangle intersection and the grid search for intersecting faces.
#include <gtest/gtest.h>

#include <random>

#include "gamer/triangle_intersection.h"
#include "tet_test_meshes.h"

using namespace gamer;

TEST(TriangleIntersection, Orient3dSignAndExactness) {
  EXPECT_EQ(orient3d_sign({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), 1);
  EXPECT_EQ(orient3d_sign({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}), -1);
  EXPECT_EQ(orient3d_sign({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 0}), 0);
  // Nearly coplanar: the naive determinant rounds, the exact sign does not.
  // A tilted plane through three points with inexact coordinates; the fourth point one ulp off in z.
  const Vec3 a3(0.1, 0.2, 0.3), b3(1.1, 0.2, 0.7), c3(0.1, 1.3, 0.3);
  const Vec3 mid = (a3 + b3) * 0.5;  // on the plane up to rounding
  const int s0 = orient3d_sign(a3, b3, c3, mid);
  const Vec3 up(mid.x(), mid.y(), std::nextafter(mid.z(), 10.0)), down(mid.x(), mid.y(), std::nextafter(mid.z(), -10.0));
  EXPECT_GE(orient3d_sign(a3, b3, c3, up), s0);
  EXPECT_LE(orient3d_sign(a3, b3, c3, down), s0);
  EXPECT_NE(orient3d_sign(a3, b3, c3, up), orient3d_sign(a3, b3, c3, down));
  EXPECT_EQ(orient3d_sign({0.1, 0.1, 0.1}, {1.1, 0.1, 0.1}, {0.1, 1.1, 0.1}, {0.7, 0.3, std::nextafter(0.1, 1.0)}), 1);
  EXPECT_EQ(orient3d_sign({0.1, 0.1, 0.1}, {1.1, 0.1, 0.1}, {0.1, 1.1, 0.1}, {0.7, 0.3, std::nextafter(0.1, 0.0)}), -1);
  // Collinear points on a line with inexact coordinates: exactly zero only if truly collinear.
  const double a[2] = {0.1, 0.1}, b[2] = {0.3, 0.3}, c[2] = {0.7, 0.7};
  EXPECT_EQ(orient2d_sign(a, b, c), 0);
  const double d[2] = {0.7, std::nextafter(0.7, 1.0)};
  EXPECT_EQ(orient2d_sign(a, b, d), 1);
}

TEST(TriangleIntersection, GeneralPositions) {
  const Vec3 p0(0, 0, 0), p1(2, 0, 0), p2(0, 2, 0);
  // Crossing: a triangle piercing the first one.
  EXPECT_TRUE(triangles_intersect(p0, p1, p2, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {1.5, 1.5, 1}));
  // Disjoint: above the plane.
  EXPECT_FALSE(triangles_intersect(p0, p1, p2, {0, 0, 1}, {1, 0, 1}, {0, 1, 2}));
  // Disjoint: in the plane's "shadow" but beyond the hypotenuse.
  EXPECT_FALSE(triangles_intersect(p0, p1, p2, {1.2, 1.2, -1}, {1.2, 1.2, 1}, {3, 3, 0}));
  // Touching at a vertex only (closed sets): counts.
  EXPECT_TRUE(triangles_intersect(p0, p1, p2, {2, 0, 0}, {3, 0, 1}, {3, 1, 0}));
  // Coplanar overlapping, containment, and coplanar disjoint.
  EXPECT_TRUE(triangles_intersect(p0, p1, p2, {1, -1, 0}, {1, 1, 0}, {3, 0, 0}));
  EXPECT_TRUE(triangles_intersect(p0, p1, p2, {0.2, 0.2, 0}, {0.5, 0.2, 0}, {0.2, 0.5, 0}));
  EXPECT_FALSE(triangles_intersect(p0, p1, p2, {2, 2, 0}, {3, 2, 0}, {2, 3, 0}));
  // Segment tests.
  EXPECT_TRUE(segment_intersects_triangle({0.5, 0.5, -1}, {0.5, 0.5, 1}, p0, p1, p2));
  EXPECT_FALSE(segment_intersects_triangle({0.5, 0.5, 0.1}, {0.5, 0.5, 1}, p0, p1, p2));
  EXPECT_TRUE(segment_intersects_triangle({-1, 1, 0}, {1, 1, 0}, p0, p1, p2));  // coplanar, crossing an edge
}

TEST(TriangleIntersection, SharedVerticesAndEdges) {
  std::vector<Vec3> V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.2, 0.2, 0}, {1, 1, 0}, {0.3, 0.2, 0}, {-1, -1, 0.5}};
  // Neighbours across an edge, not coplanar: fine.
  EXPECT_FALSE(mesh_faces_intersect(V, {0, 1, 2}, {0, 1, 3}));
  // Coplanar neighbours on opposite sides of the shared edge (1,2): fine.
  EXPECT_FALSE(mesh_faces_intersect(V, {0, 1, 2}, {2, 1, 5}));
  // Folded onto each other (coplanar, same side of edge (0,1)): intersect.
  EXPECT_TRUE(mesh_faces_intersect(V, {0, 1, 2}, {0, 1, 4}));
  // Sharing vertex 0 only: apart, or one lying inside the other.
  EXPECT_FALSE(mesh_faces_intersect(V, {0, 1, 2}, {0, 3, 7}));  // the plane x = y on the far side: only 0
  EXPECT_TRUE(mesh_faces_intersect(V, {0, 1, 2}, {0, 3, 5}));   // the plane x = y cuts it beyond 0
  EXPECT_TRUE(mesh_faces_intersect(V, {0, 1, 2}, {0, 4, 6}));   // coplanar, inside
  // Duplicates.
  EXPECT_TRUE(mesh_faces_intersect(V, {0, 1, 2}, {2, 0, 1}));
  EXPECT_TRUE(triangle_degenerate(V[0], V[1], Vec3(2, 0, 0)));
  EXPECT_FALSE(triangle_degenerate(V[0], V[1], V[2]));
}

TEST(TriangleIntersection, PointTriangleDistance) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_DOUBLE_EQ(point_triangle_distance_squared({0.2, 0.2, 3}, a, b, c), 9.0);
  EXPECT_DOUBLE_EQ(point_triangle_distance_squared({-1, -1, 0}, a, b, c), 2.0);
  EXPECT_DOUBLE_EQ(point_triangle_distance_squared({1, 1, 0}, a, b, c), 0.5);
  EXPECT_DOUBLE_EQ(point_triangle_distance_squared({0.5, -2, 0}, a, b, c), 4.0);
}

TEST(TriangleIntersection, GridSearchMatchesBruteForce) {
  // A sphere plus a box crossing it, then random triangles: the grid finds the same pairs as all pairs.
  SurfaceArrays s = gamer::test::sphere_surface({0, 0, 0}, 1.0, 2);
  SurfaceArrays b = gamer::test::box_surface({0.5, -0.3, -0.3}, {1.5, 0.3, 0.3});
  const Index off = Index(s.vertices.size());
  for (const auto& v : b.vertices) s.vertices.push_back(v);
  for (auto f : b.faces) s.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 40; ++k) {
    const Index i = Index(s.vertices.size());
    const Vec3 c(u(rng), u(rng), u(rng));
    for (int j = 0; j < 3; ++j) s.vertices.push_back(c + 0.2 * Vec3(u(rng), u(rng), u(rng)));
    s.faces.push_back({i, i + 1, i + 2});
  }
  FacePairSearchOptions opt;
  opt.max_pairs = 0;
  const auto pairs = find_intersecting_faces(s.vertices, s.faces, opt);
  std::vector<std::pair<Index, Index>> brute;
  for (Index f = 0; f < s.faces.size(); ++f)
    for (Index g = f + 1; g < s.faces.size(); ++g)
      if (mesh_faces_intersect(s.vertices, s.faces[f], s.faces[g])) brute.emplace_back(f, g);
  ASSERT_GT(brute.size(), 10u);
  ASSERT_EQ(pairs.size(), brute.size());
  for (std::size_t k = 0; k < brute.size(); ++k) {
    EXPECT_EQ(pairs[k].f, brute[k].first);
    EXPECT_EQ(pairs[k].g, brute[k].second);
    EXPECT_TRUE(pairs[k].intersect);
  }
  // A closed sphere alone has none.
  SurfaceArrays clean = gamer::test::sphere_surface({0, 0, 0}, 1.0, 3);
  EXPECT_TRUE(find_intersecting_faces(clean.vertices, clean.faces, opt).empty());
  // max_pairs stops early.
  opt.max_pairs = 3;
  EXPECT_EQ(find_intersecting_faces(s.vertices, s.faces, opt).size(), 3u);
}

TEST(TriangleIntersection, NearCoincidenceTolerance) {
  std::vector<Vec3> V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1e-10}, {0.5, 0.2, 1}, {0.2, 0.5, 1}};
  std::vector<Triangle> F = {{0, 1, 2}, {3, 4, 5}};
  FacePairSearchOptions opt;
  EXPECT_TRUE(find_intersecting_faces(V, F, opt).empty());
  opt.tolerance = 1e-9;
  const auto pairs = find_intersecting_faces(V, F, opt);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_FALSE(pairs[0].intersect);
}
