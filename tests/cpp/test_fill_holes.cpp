// fill_holes: closing holes with valid, size-matched, faired patches; reporting what it cannot fill.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "gamer/repair/fill_holes.h"
#include "mesh_checks.h"

namespace gamer {
namespace {

using testing::SurfaceInvariants;

// Unit sphere (level 4) with the vertices within `radius` of each centre removed (with their stars).
SurfaceMesh sphere_with_holes(const std::vector<Vec3>& centres, double radius) {
  SurfaceMesh m = surface_from_arrays(icosphere(4));
  for (const Vec3& c : centres) {
    std::vector<VertexId> doomed;
    m.for_each<0>([&](VertexId v) {
      if ((position(m, v) - c.normalized()).norm() < radius) doomed.push_back(v);
    });
    for (VertexId v : doomed) m.remove(v);
  }
  // Drop vertices left without faces.
  for (VertexId v : m.isolated_vertices()) m.remove(v);
  return m;
}

TEST(FillHoles, GamerUnitTestCaseAddsNoVertices) {
  // GAMer's SurfaceMeshTest: sphere(0) (42 V / 120 E / 80 F), remove vertices 0 and 8, fillHoles
  // gives V-2, E-6, F-4: each pentagon closes with 3 triangles and no new vertex.
  SurfaceMesh m = surface_from_arrays(icosphere(1));
  ASSERT_EQ(m.size<0>(), 42u);
  ASSERT_EQ(m.size<1>(), 120u);
  m.remove(VertexId(0));
  m.remove(VertexId(8));
  const FillHolesStats s = fill_holes(m);
  EXPECT_EQ(m.size<0>(), 40u);
  EXPECT_EQ(m.size<1>(), 114u);
  EXPECT_EQ(m.size<2>(), 76u);
  EXPECT_EQ(s.holes_found, 2u);
  EXPECT_EQ(s.holes_filled, 2u);
  EXPECT_EQ(s.vertices_added, 0u);
  EXPECT_EQ(s.faces_added, 6u);
  const TopologyReport t = topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.manifold());
  EXPECT_TRUE(t.consistently_oriented());
  EXPECT_NO_THROW(m.validate());
}

TEST(FillHoles, SphereWithThreeHolesClosesWithMatchingTriangles) {
  const std::vector<Vec3> centres = {{1, 0, 0}, {0, 1, 1}, {-1, -1, -0.5}};
  SurfaceMesh m = sphere_with_holes(centres, 0.45);
  ASSERT_EQ(topology(m).boundary_edges.empty(), false);
  const double mean_before = mean_edge_length(m);
  const double vol_sphere = signed_volume(surface_from_arrays(icosphere(4)));
  const SurfaceInvariants inv(m);
  FillHolesOptions o;
  o.marker = 9;
  const FillHolesStats s = fill_holes(m, o);
  inv.expect_kept_by(m);
  EXPECT_EQ(s.holes_found, 3u);
  EXPECT_EQ(s.holes_filled, 3u);
  EXPECT_GT(s.vertices_added, 30u);  // large holes get interior vertices
  const TopologyReport t = topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.manifold());
  EXPECT_TRUE(t.consistently_oriented());
  EXPECT_EQ(t.euler_characteristic, 2);
  // New triangles: every edge within a factor 2.5 of the surrounding mean, no sliver.
  std::size_t new_faces = 0;
  double min_angle = 180;
  m.for_each<2>([&](FaceId f) {
    if (m.data(f).marker != 9) return;
    ++new_faces;
    for (int i = 0; i < 3; ++i) {
      const double len = edge_length(m, m.down(f, i));
      EXPECT_LT(len, 2.5 * mean_before);
      EXPECT_GT(len, mean_before / 2.5);
    }
    for (double a : face_angles(m, f)) min_angle = std::min(min_angle, a * 180 / M_PI);
  });
  EXPECT_EQ(new_faces, s.faces_added);
  EXPECT_GT(min_angle, 15.0);
  EXPECT_NEAR(s.min_angle_new_deg, min_angle, 1e-9);
  // Fairing follows the sphere: the volume is close to the full sphere's, closer than flat caps.
  SurfaceMesh flat = sphere_with_holes(centres, 0.45);
  FillHolesOptions no_refine;
  no_refine.refine = false;
  fill_holes(flat, no_refine);
  const double err = std::abs(signed_volume(m) - vol_sphere) / vol_sphere;
  const double err_flat = std::abs(signed_volume(flat) - vol_sphere) / vol_sphere;
  // Three caps of chord radius ~0.45: flat caps miss ~2 % of the volume (cap height ~0.1).
  EXPECT_GT(err_flat, 0.01);
  EXPECT_LT(err, 0.01);
  EXPECT_LT(err, err_flat / 3) << err << " vs flat " << err_flat;
}

TEST(FillHoles, NewFacesGetTheMarkerOptionDefaultUnmarked) {
  SurfaceMesh m = sphere_with_holes({{0, 0, 1}}, 0.3);
  m.for_each<2>([&](FaceId f) { m.data(f).marker = 4; });
  const std::size_t f0 = m.size<2>();
  const FillHolesStats s = fill_holes(m);
  std::size_t unmarked = 0;
  m.for_each<2>([&](FaceId f) { unmarked += m.data(f).marker == kUnmarked; });
  EXPECT_EQ(unmarked, m.size<2>() - f0);
  EXPECT_EQ(unmarked, s.faces_added);
}

TEST(FillHoles, HolesAboveTheLimitAreReportedAndLeftOpen) {
  SurfaceMesh m = sphere_with_holes({{0, 0, 1}, {0, 0, -1}}, 0.2);
  const SurfaceArrays before = to_arrays(m);
  FillHolesOptions o;
  o.max_hole_edges = 3;
  const FillHolesStats s = fill_holes(m, o);
  EXPECT_EQ(s.holes_found, 2u);
  EXPECT_EQ(s.holes_filled, 0u);
  ASSERT_EQ(s.holes.size(), 2u);
  for (const HoleReport& h : s.holes) {
    EXPECT_EQ(h.status, HoleStatus::too_large);
    EXPECT_GT(h.loop.size(), 3u);
    for (Index v : h.loop) EXPECT_TRUE(m.alive(VertexId(v)));
  }
  EXPECT_EQ(s.unfilled_vertices.size(), s.holes[0].loop.size() + s.holes[1].loop.size());
  EXPECT_EQ(to_arrays(m).faces, before.faces);
}

TEST(FillHoles, LoopThroughANonManifoldVertexIsReportedNotCrashedOn) {
  SurfaceMesh m = surface_from_arrays(icosphere(2));
  // Remove two faces that share exactly one vertex: the boundary pinches there (bow-tie).
  const FaceId f0(0);
  const auto n0 = m.vertices(f0);
  FaceId other;
  m.for_each<2>([&](FaceId f) {
    if (other.valid()) return;
    int shared = 0;
    for (Index a : m.vertices(f))
      for (Index b : n0) shared += a == b;
    if (shared == 1) other = f;
  });
  ASSERT_TRUE(other.valid());
  const auto n1 = m.vertices(other);
  m.remove(f0);
  m.remove(other);
  const std::size_t faces = m.size<2>();
  const FillHolesStats s = fill_holes(m);
  ASSERT_EQ(s.holes.size(), 1u);
  EXPECT_EQ(s.holes[0].status, HoleStatus::nonmanifold);
  EXPECT_EQ(s.holes[0].loop.size(), 5u);  // 3 + 3 vertices, one shared
  std::set<Index> expect(n0.begin(), n0.end());
  expect.insert(n1.begin(), n1.end());
  EXPECT_EQ(std::set<Index>(s.unfilled_vertices.begin(), s.unfilled_vertices.end()), expect);
  EXPECT_EQ(m.size<2>(), faces);
  EXPECT_NO_THROW(m.validate());
}

TEST(FillHoles, ClosedMeshIsANoOpAndBadDensityThrows) {
  SurfaceMesh m = surface_from_arrays(icosphere(2));
  const FillHolesStats s = fill_holes(m);
  EXPECT_EQ(s.holes_found, 0u);
  EXPECT_EQ(m.size<2>(), 320u);
  FillHolesOptions o;
  o.density = 0;
  try {
    fill_holes(m, o);
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("density"), std::string::npos);
  }
}

TEST(FillHoles, CancelRestoresTheMesh) {
  SurfaceMesh m = sphere_with_holes({{0, 0, 1}, {0, 0, -1}}, 0.3);
  const SurfaceArrays before = to_arrays(m);
  FillHolesOptions o;
  int calls = 0;
  o.progress = [&](double, const std::string&) { return ++calls < 2; };
  EXPECT_THROW(fill_holes(m, o), Cancelled);
  EXPECT_EQ(to_arrays(m).faces, before.faces);
  EXPECT_EQ(to_arrays(m).vertices, before.vertices);
}

}  // namespace
}  // namespace gamer
