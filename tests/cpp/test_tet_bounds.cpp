// The bounds check of a tetrahedralization (check_tet_bounds): tets with known angles, then TetGen runs
// whose report must agree with the angles measured here from the coordinates.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdint>

#include "gamer/error.h"
#include "gamer/tetrahedralization/tet_bounds.h"
#include "gamer/tetrahedralization/tetrahedralize.h"
#include "tet_test_meshes.h"

using namespace gamer;
using gamer::test::box_surface;
using gamer::test::make_domain;
using gamer::test::sphere_surface;
using gamer::test::tet_grid;

namespace {

// Regular tetrahedron (all dihedral angles acos(1/3) = 70.5 deg, radius-edge sqrt(6)/4) and, apart from it, a
// sliver.
TetArrays regular_and_sliver() {
  TetArrays m;
  m.vertices = {{1, 1, 1}, {-1, 1, -1}, {1, -1, -1}, {-1, -1, 1}};
  m.cells = {{0, 1, 2, 3}};
  // Sliver: four points near the circle x^2 + y^2 = 1 at z = 10, one lifted by 0.02 (tiny dihedral angle,
  // radius-edge ratio near sqrt(2)/2: a radius-edge bound alone would accept it).
  for (const Vec3& p : {Vec3(1, 0, 10), Vec3(0, 1, 10), Vec3(-1, 0, 10), Vec3(0, -1, 10.02)}) m.vertices.push_back(p);
  m.cells.push_back({4, 5, 6, 7});
  return m;
}

double min_dihedral_of(const std::array<Vec3, 4>& p) {
  // Independent of the code under test: angle between the two faces at each edge from the edge-orthogonal
  // components of the two other corners.
  double lo = 180;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      int k = 0;
      while (k == i || k == j) ++k;
      const int l = 6 - i - j - k;
      const Vec3 e = (p[j] - p[i]).normalized();
      Vec3 u = p[k] - p[i], w = p[l] - p[i];
      u -= u.dot(e) * e;
      w -= w.dot(e) * e;
      lo = std::min(lo, std::acos(std::clamp(u.normalized().dot(w.normalized()), -1.0, 1.0)) * 180 / M_PI);
    }
  return lo;
}

}  // namespace

TEST(TetBounds, RegularTetMeetsTheBounds) {
  TetArrays m = regular_and_sliver();
  m.cells.pop_back();
  const TetBoundsReport r = check_tet_bounds(m, 10.0, 1.3, true);
  EXPECT_TRUE(r.met);
  EXPECT_TRUE(r.message.empty());
  EXPECT_NEAR(r.min_dihedral, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(r.max_radius_edge, std::sqrt(6.0) / 4.0, 1e-12);
}

TEST(TetBounds, SliverOnTheKeptSurfaceIsNamedWithItsCause) {
  TetArrays m = regular_and_sliver();
  m.faces = {{4, 5, 6}};  // the sliver leans on a boundary face
  const TetBoundsReport r = check_tet_bounds(m, 10.0, 1.3, true);
  EXPECT_FALSE(r.met);
  EXPECT_EQ(r.cells_below_dihedral, 1u);
  EXPECT_EQ(r.cells_above_radius_edge, 0u);  // a sliver passes the radius-edge bound
  EXPECT_EQ(r.bad_cells_on_surface, 1u);
  EXPECT_EQ(r.bad_cells_all_on_surface, 0u);  // corner 7 is not on the face
  EXPECT_EQ(r.worst_cell, 1u);
  EXPECT_NEAR(r.worst_centroid.z(), 10.005, 1e-12);
  EXPECT_NEAR(r.min_dihedral, min_dihedral_of({m.vertices[4], m.vertices[5], m.vertices[6], m.vertices[7]}), 1e-9);
  EXPECT_NE(r.message.find("min dihedral angle"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("cell 1 at (0, 0, 10.005)"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("Keep Input Surface (TetGen Y)"), std::string::npos) << r.message;
  // Without Y the cause named is another one.
  const TetBoundsReport free = check_tet_bounds(m, 10.0, 1.3, false);
  EXPECT_EQ(free.message.find("Keep Input Surface"), std::string::npos) << free.message;
  EXPECT_NE(free.message.find("optimization_max_dihedral"), std::string::npos) << free.message;
}

TEST(TetBounds, InteriorSliverAndRadiusEdge) {
  TetArrays m = regular_and_sliver();
  TetBoundsReport r = check_tet_bounds(m, 10.0, 1.3, true);  // no faces: the sliver is inside
  EXPECT_FALSE(r.met);
  EXPECT_EQ(r.bad_cells_on_surface, 0u);
  EXPECT_NE(r.message.find("lie inside"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find("Keep Input Surface"), std::string::npos) << r.message;
  // A bound <= 0 is not checked; a radius-edge bound below the regular tet's sqrt(6)/4 fails both cells.
  r = check_tet_bounds(m, 0.0, 0.5, true);
  EXPECT_EQ(r.cells_below_dihedral, 0u);
  EXPECT_EQ(r.cells_above_radius_edge, 2u);
  EXPECT_NE(r.message.find("radius-edge ratio up to"), std::string::npos) << r.message;
  EXPECT_TRUE(check_tet_bounds(m, 0.0, 0.0, true).met);
}

TEST(TetBounds, IndexOutOfRangeIsAnError) {
  TetArrays m = regular_and_sliver();
  m.cells.push_back({0, 1, 2, 99});
  try {
    check_tet_bounds(m, 10, 1.3, true);
    FAIL() << "no error";
  } catch (const MeshError& e) {
    EXPECT_STREQ(e.what(), "check_tet_bounds: cell 2 refers to vertex 99 of 8");
  }
  m.cells.pop_back();
  m.faces = {{0, 1, 42}};
  EXPECT_THROW(check_tet_bounds(m, 10, 1.3, true), MeshError);
}

// A 14^3 grid of 16,464 jittered tets (eight chunks of the parallel loop) against a 40 degree bound that
// 45 % of them miss, on 1 and 2 threads: the counts measured here, and the first cell of the smallest angle
// as the worst one, whatever the thread count.
TEST(TetBounds, SameReportOnAnyThreadCount) {
  TetArrays m = tet_grid(14);
  std::uint64_t state = 12345;
  for (Vec3& p : m.vertices)
    for (int k = 0; k < 3; ++k) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      p[k] += 0.3 * (double(state >> 11) / double(1ull << 53) - 0.5);
    }
  m.faces = {{0, 1, 15}};
  double lo = 180;
  std::size_t below = 0, worst = 0;
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const auto& t = m.cells[c];
    const double a = min_dihedral_of({m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]});
    below += a < 40.0;
    if (a < lo) {
      lo = a;
      worst = c;
    }
  }
  ASSERT_GT(below, m.cells.size() / 4);
  const int threads = omp_get_max_threads();
  std::vector<TetBoundsReport> reports;
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    reports.push_back(check_tet_bounds(m, 40.0, 1.3, true));
  }
  omp_set_num_threads(threads);
  for (const TetBoundsReport& r : reports) {
    EXPECT_EQ(r.cells_below_dihedral, below);
    EXPECT_NEAR(r.min_dihedral, lo, 1e-6);
    EXPECT_EQ(r.worst_cell, worst);
    EXPECT_FALSE(r.met);
  }
  const TetBoundsReport &a = reports[0], &b = reports[1];
  EXPECT_EQ(a.min_dihedral, b.min_dihedral);
  EXPECT_EQ(a.max_radius_edge, b.max_radius_edge);
  EXPECT_EQ(a.cells_above_radius_edge, b.cells_above_radius_edge);
  EXPECT_EQ(a.bad_cells_on_surface, b.bad_cells_on_surface);
  EXPECT_EQ(a.bad_cells_all_on_surface, b.bad_cells_all_on_surface);
  EXPECT_EQ(a.worst_centroid, b.worst_centroid);
  EXPECT_EQ(a.message, b.message);
}

// tetrahedralize's report agrees with the cells it returns: the smallest dihedral angle measured here, and
// met exactly when no cell is below the asked angle.
TEST(TetBounds, TetrahedralizeReportsWhatItReturns) {
  Domain box = make_domain(box_surface(Vec3(-2, -2, -2), Vec3(2, 2, 2), 5), 1);
  Domain ball = make_domain(sphere_surface(Vec3::Zero(), 1.0, 2, 7), 2);
  for (const double asked : {5.0, 18.0}) {
    TetOptions opt;
    opt.min_dihedral_angle = asked;
    const TetResult r = tetrahedralize({box, ball}, opt);
    double lo = 180;
    std::size_t below = 0;
    for (const Tetrahedron& c : r.mesh.cells) {
      const double a = min_dihedral_of({r.mesh.vertices[c[0]], r.mesh.vertices[c[1]], r.mesh.vertices[c[2]],
                                        r.mesh.vertices[c[3]]});
      lo = std::min(lo, a);
      below += a < asked;
    }
    const TetBoundsReport& b = r.stats.bounds;
    EXPECT_NEAR(b.min_dihedral, lo, 1e-6);
    EXPECT_EQ(b.cells_below_dihedral, below);
    EXPECT_EQ(b.met, below == 0 && b.cells_above_radius_edge == 0) << b.message;
    EXPECT_EQ(b.message.empty(), b.met);
  }
  // An 18 degree bound is beyond what TetGen reaches next to a 12-triangle box it may not refine (Y): the
  // report must say so.
  TetOptions opt;
  opt.min_dihedral_angle = 18.0;
  EXPECT_FALSE(tetrahedralize({box, ball}, opt).stats.bounds.met);
}
