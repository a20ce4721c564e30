// Exact predicates, triangle-triangle tests and the BVH self-intersection check.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "gamer/analysis/distance.h"
#include "gamer/analysis/intersections.h"
#include "gamer/error.h"
#include "gamer/mesh/primitives.h"
#include "tet_test_meshes.h"

using namespace gamer;
using predicates::orient2d;
using predicates::orient3d;
using predicates::segment_intersects_triangle;
using predicates::triangle_degenerate;
using predicates::triangles_intersect;

namespace {

__extension__ typedef __int128 i128;  // exact reference arithmetic (GCC/Clang)

int sign128(i128 x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

SurfaceArrays concat(const SurfaceArrays& a, const SurfaceArrays& b) {
  SurfaceArrays out = a;
  const Index off = static_cast<Index>(a.vertices.size());
  out.vertices.insert(out.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto f : b.faces) out.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  out.markers.clear();
  return out;
}

}  // namespace

// Kettner et al.'s classroom example: points 0.5 + k ulp near the line y = x through (12,12), (24,24).
// Every coordinate is a multiple of 2^-53, so the exact sign is computable with 128-bit integers.
TEST(Predicates, Orient2dMatchesIntegerArithmeticNearADegenerateLine) {
  const double u = std::ldexp(1.0, -53);
  int wrong = 0, zeros = 0;
  for (int i = 0; i < 128; ++i)
    for (int j = 0; j < 128; ++j) {
      const double px = 0.5 + i * u, py = 0.5 + j * u;
      const int got = predicates::orient2d(px, py, 12, 12, 24, 24);
      const i128 s = i128(1) << 53;
      const i128 ax = i128(s / 2) + i, ay = i128(s / 2) + j;
      const i128 bx = 12 * s, by = 12 * s, cx = 24 * s, cy = 24 * s;
      const int want = sign128((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
      if (got != want) ++wrong;
      if (want == 0) ++zeros;
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(zeros, 128);  // the diagonal i == j is exactly on the line
}

TEST(Predicates, Orient3dMatchesIntegerArithmeticNearAPlane) {
  // Points on a lattice of step 2^-20 close to the plane x + 2y - z = 0: exact in i128.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(0, 1 << 20), jitter(-1, 1);
  const double step = std::ldexp(1.0, -20);
  int wrong = 0, zeros = 0, tested = 0;
  for (int t = 0; t < 20000; ++t) {
    long long P[4][3];
    for (int k = 0; k < 4; ++k) {
      P[k][0] = coord(rng);
      P[k][1] = coord(rng);
      P[k][2] = P[k][0] + 2 * P[k][1] + (k == 3 ? jitter(rng) : 0);
    }
    Vec3 v[4];
    for (int k = 0; k < 4; ++k) v[k] = Vec3(P[k][0] * step, P[k][1] * step, P[k][2] * step);
    i128 u[3], w[3], z[3];
    for (int c = 0; c < 3; ++c) {
      u[c] = P[1][c] - P[0][c];
      w[c] = P[2][c] - P[0][c];
      z[c] = P[3][c] - P[0][c];
    }
    const i128 det = u[0] * (w[1] * z[2] - w[2] * z[1]) + u[1] * (w[2] * z[0] - w[0] * z[2]) +
                         u[2] * (w[0] * z[1] - w[1] * z[0]);
    const int want = sign128(det);
    if (predicates::orient3d(v[0], v[1], v[2], v[3]) != want) ++wrong;
    zeros += want == 0;
    ++tested;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(zeros, 1000);  // a third of the cases are exactly coplanar
  EXPECT_LT(zeros, tested);
}

TEST(Predicates, Orient3dSignConvention) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(predicates::orient3d(a, b, c, Vec3(0.2, 0.2, 1)), 1);
  EXPECT_EQ(predicates::orient3d(a, b, c, Vec3(0.2, 0.2, -1)), -1);
  EXPECT_EQ(predicates::orient3d(a, b, c, Vec3(5, 7, 0)), 0);
  EXPECT_EQ(predicates::orient2d(0, 0, 1, 0, 0, 1), 1);
}

// Points on an axis-aligned plane (the faces of an enclosing box) are exactly coplanar; one ulp off the
// plane is not. The sign for the lifted point follows from geometry: orient2d of abc seen from +axis times
// the side of the lift.
TEST(Predicates, Orient3dOnAndNextToAxisPlanes) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int t = 0; t < 2000; ++t)
    for (int axis = 0; axis < 3; ++axis) {
      const int i = (axis + 1) % 3, j = (axis + 2) % 3;
      const double c = u(rng);
      Vec3 p[4];
      for (Vec3& q : p) {
        q[axis] = c;
        q[i] = u(rng);
        q[j] = u(rng);
      }
      ASSERT_EQ(predicates::orient3d(p[0], p[1], p[2], p[3]), 0);
      const int o = predicates::orient2d(p[0][i], p[0][j], p[1][i], p[1][j], p[2][i], p[2][j]);
      if (o == 0) continue;
      for (const double dir : {1.0, -1.0}) {
        Vec3 d = p[3];
        d[axis] = std::nextafter(c, dir * 1e300);
        // orient3d(a, b, c, d) = (b-a).((c-a)x(d-a)) = lift * orient2d(abc) with the sign of the axis order.
        ASSERT_EQ(predicates::orient3d(p[0], p[1], p[2], d), int(dir) * o) << "axis " << axis;
      }
    }
}

TEST(TriangleTest, CrossingSeparatedTouchingCoplanar) {
  const std::array<Vec3, 3> t{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)};
  // Pierces t through its interior.
  EXPECT_TRUE(triangles_intersect(t, {Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 1), Vec3(3, 3, 0.5)}));
  // Above t.
  EXPECT_FALSE(triangles_intersect(t, {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 2)}));
  // Crosses t's plane outside t (beyond the hypotenuse).
  EXPECT_FALSE(triangles_intersect(t, {Vec3(1.6, 1.6, -1), Vec3(1.6, 1.6, 1), Vec3(3, 3, 0)}));
  // Touches t at its corner only: closed triangles intersect.
  EXPECT_TRUE(triangles_intersect(t, {Vec3(2, 0, 0), Vec3(3, 0, 1), Vec3(3, 1, 0)}));
  // Coplanar: overlapping, contained, disjoint.
  EXPECT_TRUE(triangles_intersect(t, {Vec3(1, 1, 0), Vec3(3, 1, 0), Vec3(1, 3, 0)}));
  EXPECT_TRUE(triangles_intersect(t, {Vec3(0.1, 0.1, 0), Vec3(0.5, 0.1, 0), Vec3(0.1, 0.5, 0)}));
  EXPECT_FALSE(triangles_intersect(t, {Vec3(3, 3, 0), Vec3(4, 3, 0), Vec3(3, 4, 0)}));
  // A degenerate triangle is never reported.
  EXPECT_FALSE(triangles_intersect(t, {Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 0), Vec3(0.5, 0.5, 1)}));
  EXPECT_TRUE(triangle_degenerate(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)));
  EXPECT_FALSE(triangle_degenerate(t[0], t[1], t[2]));
}

TEST(SelfIntersections, ClosedPrimitivesHaveNone) {
  EXPECT_TRUE(self_intersections(icosphere(3)).empty());
  EXPECT_TRUE(self_intersections(torus(1.0, 0.3, 48, 24)).empty());
  // A subdivided box has many exactly coplanar neighbours: none may be reported.
  EXPECT_TRUE(self_intersections(box(Vec3(0, 0, 0), Vec3(1, 2, 3), 6)).empty());
}

TEST(SelfIntersections, SharedVertexAndSharedEdgeRules) {
  SurfaceArrays a;
  a.vertices = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(1, 1, -1), Vec3(1, 1, 1), Vec3(-2, 0, 0),
                Vec3(0.5, 0.5, 0), Vec3(-1, -1, 0)};
  // Faces 0 and 1 share vertex 0 only, and face 1 passes through the interior of face 0.
  a.faces = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_EQ(self_intersections(a), (std::vector<std::pair<Index, Index>>{{0, 1}}));
  // Sharing vertex 0 and touching nowhere else: not intersecting.
  a.faces = {{0, 1, 2}, {0, 5, 7}};
  EXPECT_TRUE(self_intersections(a).empty());
  // Shared edge 0-1, coplanar, third corners on the same side (folded over): intersecting.
  a.faces = {{0, 1, 2}, {1, 0, 6}};
  EXPECT_EQ(self_intersections(a).size(), 1u);
  // Shared edge, coplanar, opposite sides (a flat fold-out): not intersecting.
  a.faces = {{0, 1, 2}, {1, 0, 7}};
  EXPECT_TRUE(self_intersections(a).empty());
  // Shared edge, not coplanar (a dihedral): not intersecting.
  a.faces = {{0, 1, 2}, {1, 0, 3}};
  EXPECT_TRUE(self_intersections(a).empty());
  // The same face twice (three shared vertices) is reported.
  a.faces = {{0, 1, 2}, {2, 1, 0}};
  EXPECT_EQ(self_intersections(a).size(), 1u);
}

TEST(SelfIntersections, TwoOverlappingSpheresMatchBruteForce) {
  const SurfaceArrays s = concat(icosphere(2, 1.0), icosphere(2, 0.8, Vec3(0.9, 0.1, 0.05)));
  const auto fast = self_intersections(s);
  const auto slow = self_intersections_brute_force(s);
  EXPECT_EQ(fast, slow);
  ASSERT_FALSE(fast.empty());
  // Every pair mixes the two spheres (each alone is clean).
  const Index n0 = static_cast<Index>(icosphere(2).faces.size());
  for (const auto& [f, g] : fast) {
    EXPECT_LT(f, n0);
    EXPECT_GE(g, n0);
  }
}

TEST(SelfIntersections, RandomSoupMatchesBruteForceAndThreadCount) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(0.0, 1.0), small(-0.08, 0.08);
  SurfaceArrays s;
  for (int i = 0; i < 600; ++i) s.vertices.push_back(Vec3(pos(rng), pos(rng), pos(rng)));
  // Faces from nearby vertices (so many share vertices) plus jittered copies.
  std::uniform_int_distribution<int> pick(0, 599);
  for (int f = 0; f < 900; ++f) {
    const Index a = static_cast<Index>(pick(rng));
    Index b = static_cast<Index>(pick(rng)), c = static_cast<Index>(pick(rng));
    if (f % 2) {
      s.vertices.push_back(s.vertices[a] + Vec3(small(rng), small(rng), small(rng)));
      b = static_cast<Index>(s.vertices.size() - 1);
      s.vertices.push_back(s.vertices[a] + Vec3(small(rng), small(rng), small(rng)));
      c = static_cast<Index>(s.vertices.size() - 1);
    }
    if (a == b || b == c || a == c) continue;
    s.faces.push_back({a, b, c});
  }
  const auto slow = self_intersections_brute_force(s);
  omp_set_num_threads(1);
  const auto one = self_intersections(s);
  omp_set_num_threads(2);
  const auto two = self_intersections(s);
  EXPECT_EQ(one, slow);
  EXPECT_EQ(two, slow);
  EXPECT_GT(slow.size(), 10u);
}

TEST(SelfIntersections, MeshVariantReturnsFaceHandles) {
  SurfaceMesh m = surface_from_arrays(concat(icosphere(1), icosphere(1, 1.0, Vec3(1, 0, 0))));
  const auto pairs = self_intersections(m);
  const auto rows = self_intersections(to_arrays(m));
  ASSERT_EQ(pairs.size(), rows.size());
  ASSERT_FALSE(pairs.empty());
  // No removals: handles equal rows.
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(pairs[k].first.index, rows[k].first);
    EXPECT_EQ(pairs[k].second.index, rows[k].second);
  }
  // After removing a face that is not involved, handles stay and rows shift.
  Index untouched = 0;
  while (std::any_of(rows.begin(), rows.end(), [&](auto p) { return p.first == untouched || p.second == untouched; }))
    ++untouched;
  m.remove(FaceId(untouched));
  const auto after = self_intersections(m);
  ASSERT_EQ(after.size(), pairs.size());
  EXPECT_EQ(after, pairs);
}

TEST(SelfIntersections, IndexOutOfRangeThrows) {
  SurfaceArrays a;
  a.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  a.faces = {{0, 1, 2}, {0, 1, 7}};
  try {
    self_intersections(a);
    FAIL() << "no throw";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("face 1 uses vertex 7"), std::string::npos) << e.what();
  }
}

TEST(SelfIntersections, ProgressCanCancel) {
  SelfIntersectionOptions o;
  o.progress = [](double, const std::string&) { return false; };
  EXPECT_THROW(self_intersections(icosphere(2), o), Cancelled);
}

// The cases below came with the tetrahedralization pre-flight checks (formerly
// triangle_intersection.h, now served by this implementation).

TEST(Predicates, ExactSignsOneUlpOffAPlaneOrALine) {
  EXPECT_EQ(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), 1);
  EXPECT_EQ(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}), -1);
  EXPECT_EQ(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 0}), 0);
  // Nearly coplanar: the naive determinant rounds, the exact sign does not.
  // A tilted plane through three points with inexact coordinates; the fourth point one ulp off in z.
  const Vec3 a3(0.1, 0.2, 0.3), b3(1.1, 0.2, 0.7), c3(0.1, 1.3, 0.3);
  const Vec3 mid = (a3 + b3) * 0.5;  // on the plane up to rounding
  const int s0 = orient3d(a3, b3, c3, mid);
  const Vec3 up(mid.x(), mid.y(), std::nextafter(mid.z(), 10.0)), down(mid.x(), mid.y(), std::nextafter(mid.z(), -10.0));
  EXPECT_GE(orient3d(a3, b3, c3, up), s0);
  EXPECT_LE(orient3d(a3, b3, c3, down), s0);
  EXPECT_NE(orient3d(a3, b3, c3, up), orient3d(a3, b3, c3, down));
  EXPECT_EQ(orient3d({0.1, 0.1, 0.1}, {1.1, 0.1, 0.1}, {0.1, 1.1, 0.1}, {0.7, 0.3, std::nextafter(0.1, 1.0)}), 1);
  EXPECT_EQ(orient3d({0.1, 0.1, 0.1}, {1.1, 0.1, 0.1}, {0.1, 1.1, 0.1}, {0.7, 0.3, std::nextafter(0.1, 0.0)}), -1);
  // Collinear points on a line with inexact coordinates: exactly zero only if truly collinear.
  EXPECT_EQ(orient2d(0.1, 0.1, 0.3, 0.3, 0.7, 0.7), 0);
  EXPECT_EQ(orient2d(0.1, 0.1, 0.3, 0.3, 0.7, std::nextafter(0.7, 1.0)), 1);
}

TEST(TriangleTest, GeneralPositionsAndSegments) {
  const Vec3 p0(0, 0, 0), p1(2, 0, 0), p2(0, 2, 0);
  const std::array<Vec3, 3> t{p0, p1, p2};
  // Crossing: a triangle piercing the first one.
  EXPECT_TRUE(triangles_intersect(t, {Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 1), Vec3(1.5, 1.5, 1)}));
  // Disjoint: above the plane.
  EXPECT_FALSE(triangles_intersect(t, {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 2)}));
  // Disjoint: in the plane's "shadow" but beyond the hypotenuse.
  EXPECT_FALSE(triangles_intersect(t, {Vec3(1.2, 1.2, -1), Vec3(1.2, 1.2, 1), Vec3(3, 3, 0)}));
  // Touching at a vertex only (closed sets): counts.
  EXPECT_TRUE(triangles_intersect(t, {Vec3(2, 0, 0), Vec3(3, 0, 1), Vec3(3, 1, 0)}));
  // Coplanar overlapping, containment, and coplanar disjoint.
  EXPECT_TRUE(triangles_intersect(t, {Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(3, 0, 0)}));
  EXPECT_TRUE(triangles_intersect(t, {Vec3(0.2, 0.2, 0), Vec3(0.5, 0.2, 0), Vec3(0.2, 0.5, 0)}));
  EXPECT_FALSE(triangles_intersect(t, {Vec3(2, 2, 0), Vec3(3, 2, 0), Vec3(2, 3, 0)}));
  // Segment tests.
  EXPECT_TRUE(segment_intersects_triangle({0.5, 0.5, -1}, {0.5, 0.5, 1}, p0, p1, p2));
  EXPECT_FALSE(segment_intersects_triangle({0.5, 0.5, 0.1}, {0.5, 0.5, 1}, p0, p1, p2));
  EXPECT_TRUE(segment_intersects_triangle({-1, 1, 0}, {1, 1, 0}, p0, p1, p2));  // coplanar, crossing an edge
}

namespace {
// Faces f and g of the vertex array V intersect (by the shared-vertex rules of intersections.h).
bool pair_intersects(const std::vector<Vec3>& V, const Triangle& f, const Triangle& g) {
  return !self_intersections(SurfaceArrays{V, {f, g}, {}}).empty();
}
}  // namespace

TEST(SelfIntersections, SharedVerticesAndEdgesMoreCases) {
  std::vector<Vec3> V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.2, 0.2, 0}, {1, 1, 0}, {0.3, 0.2, 0}, {-1, -1, 0.5}};
  // Neighbours across an edge, not coplanar: fine.
  EXPECT_FALSE(pair_intersects(V, {0, 1, 2}, {0, 1, 3}));
  // Coplanar neighbours on opposite sides of the shared edge (1,2): fine.
  EXPECT_FALSE(pair_intersects(V, {0, 1, 2}, {2, 1, 5}));
  // Folded onto each other (coplanar, same side of edge (0,1)): intersect.
  EXPECT_TRUE(pair_intersects(V, {0, 1, 2}, {0, 1, 4}));
  // Sharing vertex 0 only: apart, or one lying inside the other.
  EXPECT_FALSE(pair_intersects(V, {0, 1, 2}, {0, 3, 7}));  // the plane x = y on the far side: only 0
  EXPECT_TRUE(pair_intersects(V, {0, 1, 2}, {0, 3, 5}));   // the plane x = y cuts it beyond 0
  EXPECT_TRUE(pair_intersects(V, {0, 1, 2}, {0, 4, 6}));   // coplanar, inside
  // Duplicates.
  EXPECT_TRUE(pair_intersects(V, {0, 1, 2}, {2, 0, 1}));
  EXPECT_TRUE(triangle_degenerate(V[0], V[1], Vec3(2, 0, 0)));
  EXPECT_FALSE(triangle_degenerate(V[0], V[1], V[2]));
}

TEST(Distance, PointTriangleDistanceSquaredByRegion) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const auto d2 = [&](const Vec3& p) { return (closest_point_on_triangle(p, a, b, c) - p).squaredNorm(); };
  EXPECT_DOUBLE_EQ(d2({0.2, 0.2, 3}), 9.0);
  EXPECT_DOUBLE_EQ(d2({-1, -1, 0}), 2.0);
  EXPECT_DOUBLE_EQ(d2({1, 1, 0}), 0.5);
  EXPECT_DOUBLE_EQ(d2({0.5, -2, 0}), 4.0);
}

TEST(SelfIntersections, ClassifiedPairsMatchBruteForceAndStopAtMaxPairs) {
  // A sphere plus a box crossing it, then random triangles: the BVH finds the same pairs as all pairs.
  SurfaceArrays s = gamer::test::sphere_surface({0, 0, 0}, 1.0, 2);
  SurfaceArrays b = gamer::test::box_surface({0.5, -0.3, -0.3}, {1.5, 0.3, 0.3});
  const Index off = Index(s.vertices.size());
  for (const auto& v : b.vertices) s.vertices.push_back(v);
  for (auto f : b.faces) s.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  s.markers.clear();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 40; ++k) {
    const Index i = Index(s.vertices.size());
    const Vec3 c(u(rng), u(rng), u(rng));
    for (int j = 0; j < 3; ++j) s.vertices.push_back(c + 0.2 * Vec3(u(rng), u(rng), u(rng)));
    s.faces.push_back({i, i + 1, i + 2});
  }
  SelfIntersectionOptions opt;
  const auto pairs = intersecting_face_pairs(s, opt);
  const auto brute = self_intersections_brute_force(s);
  ASSERT_GT(brute.size(), 10u);
  ASSERT_EQ(pairs.size(), brute.size());
  for (std::size_t k = 0; k < brute.size(); ++k) {
    EXPECT_EQ(pairs[k].f, brute[k].first);
    EXPECT_EQ(pairs[k].g, brute[k].second);
    EXPECT_TRUE(pairs[k].intersect);
  }
  // A closed sphere alone has none.
  SurfaceArrays clean = gamer::test::sphere_surface({0, 0, 0}, 1.0, 3);
  EXPECT_TRUE(intersecting_face_pairs(clean, opt).empty());
  // max_pairs stops early, keeping the first pairs in (f, g) order.
  opt.max_pairs = 3;
  const auto first = intersecting_face_pairs(s, opt);
  ASSERT_EQ(first.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(first[k].f, brute[k].first);
    EXPECT_EQ(first[k].g, brute[k].second);
  }
}

TEST(SelfIntersections, NearCoincidenceTolerance) {
  SurfaceArrays a;
  a.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1e-10}, {0.5, 0.2, 1}, {0.2, 0.5, 1}};
  a.faces = {{0, 1, 2}, {3, 4, 5}};
  SelfIntersectionOptions opt;
  EXPECT_TRUE(intersecting_face_pairs(a, opt).empty());
  opt.tolerance = 1e-9;
  const auto pairs = intersecting_face_pairs(a, opt);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_FALSE(pairs[0].intersect);
  // self_intersections honours the tolerance too.
  EXPECT_EQ(self_intersections(a, opt).size(), 1u);
}
