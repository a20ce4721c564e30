// refine: 1 -> 4 midpoint subdivision keeps the surface exactly (same area and volume), counts follow
// V' = V + E, F' = 4F, markers and orientation are kept; masked refinement stays conforming.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "gamer/conditioning/refine.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "mesh_checks.h"

using namespace gamer;
using namespace gamer::testing;

namespace {

std::set<std::array<double, 3>> position_set(const SurfaceMesh& m) {
  std::set<std::array<double, 3>> s;
  m.for_each<0>([&](VertexId v) { s.insert({position(m, v).x(), position(m, v).y(), position(m, v).z()}); });
  return s;
}

std::set<std::array<Index, 3>> face_sets(const SurfaceMesh& m) {
  std::set<std::array<Index, 3>> s;
  m.for_each<2>([&](FaceId f) {
    auto n = m.vertices(f);
    std::sort(n.begin(), n.end());
    s.insert(n);
  });
  return s;
}

}  // namespace

TEST(Refine, WholeMeshQuadruplesFacesAndKeepsTheSurface) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(2, 0.05));
  m.for_each<2>([&](FaceId f) { m.data(f).marker = int(f.index % 3) + 1; });
  const std::size_t V = m.size<0>(), E = m.size<1>(), F = m.size<2>();
  const auto counts = marker_counts(m);
  const double volume = signed_volume(m), area = surface_area(m);
  std::set<std::array<double, 3>> expected = position_set(m);
  m.for_each<1>([&](EdgeId e) {
    const auto& n = m.vertices(e);
    const Vec3 mid = 0.5 * (position(m, n[0]) + position(m, n[1]));
    expected.insert({mid.x(), mid.y(), mid.z()});
  });
  const TopologySnapshot topo = snapshot(m);
  const RefineStats st = refine(m);
  EXPECT_NO_THROW(m.validate());
  EXPECT_EQ(m.size<0>(), V + E);
  EXPECT_EQ(m.size<1>(), 2 * E + 3 * F);
  EXPECT_EQ(m.size<2>(), 4 * F);
  EXPECT_EQ(st.faces_before, F);
  EXPECT_EQ(st.faces_after, 4 * F);
  EXPECT_EQ(st.faces_split, F);
  EXPECT_EQ(st.faces_closed, 0u);
  EXPECT_EQ(st.vertices_after - st.vertices_before, E);
  EXPECT_EQ(m.euler_characteristic(), topo.euler);
  EXPECT_EQ(m.orientation().inconsistent_facets, 0u);
  EXPECT_NEAR(signed_volume(m), volume, 1e-12);
  EXPECT_NEAR(surface_area(m), area, 1e-12);
  EXPECT_EQ(position_set(m), expected);  // every new vertex is an edge midpoint
  for (auto& [marker, n] : counts) EXPECT_EQ(marker_counts(m)[marker], 4 * n) << "marker " << marker;
  EXPECT_EQ(marker_regions(m), topo.regions);
}

TEST(Refine, GamerSphereZeroCountsTimesFour) {
  // GAMer's unit test: its sphere(0) (42 V, 120 E, 80 F) refines to 4x the faces.
  SurfaceMesh m = surface_from_arrays(icosphere(1));
  ASSERT_EQ(m.size<0>(), 42u);
  ASSERT_EQ(m.size<2>(), 80u);
  refine(m);
  EXPECT_EQ(m.size<0>(), 162u);
  EXPECT_EQ(m.size<1>(), 480u);
  EXPECT_EQ(m.size<2>(), 320u);
}

TEST(Refine, MaskedRefinementIsConforming) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(3, 0.03));
  std::vector<bool> mask(m.capacity<0>());
  m.for_each<0>([&](VertexId v) { mask[v.index] = position(m, v).x() > 0.3; });
  std::size_t full = 0;
  std::set<std::array<Index, 3>> untouched;  // faces with no selected vertex and no split edge nearby
  m.for_each<2>([&](FaceId f) {
    const auto& n = m.vertices(f);
    full += mask[n[0]] && mask[n[1]] && mask[n[2]];
    if (!mask[n[0]] && !mask[n[1]] && !mask[n[2]]) {
      auto s = n;
      std::sort(s.begin(), s.end());
      untouched.insert(s);
    }
  });
  const double volume = signed_volume(m), area = surface_area(m);
  const TopologySnapshot topo = snapshot(m);
  const RefineStats st = refine(m, &mask);
  expect_topology_kept(m, topo);
  EXPECT_TRUE(m.boundary_facets().empty());  // no T-junction opened the closed surface
  EXPECT_EQ(st.faces_split, full);
  EXPECT_GT(st.faces_closed, 0u);
  EXPECT_NEAR(signed_volume(m), volume, 1e-12);
  EXPECT_NEAR(surface_area(m), area, 1e-12);
  const auto now = face_sets(m);
  for (const auto& f : untouched) EXPECT_TRUE(now.count(f));
  EXPECT_EQ(m.orientation().inconsistent_facets, 0u);
  // No vertex was added outside the selected region's edges.
  EXPECT_LT(m.size<0>(), st.vertices_before + 3 * full + 1);
}

TEST(Refine, OpenAndNonManifoldMeshes) {
  SurfaceArrays a = grid(3, 3);
  a.vertices.emplace_back(0.5, 0.5, 1.0);
  a.faces.push_back({5, 6, Index(a.vertices.size() - 1)});  // a flap on interior edge (5, 6)
  SurfaceMesh m = surface_from_arrays(a);
  const std::size_t boundary = m.boundary_facets().size();
  ASSERT_EQ(m.nonmanifold_facets().size(), 1u);
  refine(m);
  EXPECT_NO_THROW(m.validate());
  EXPECT_EQ(m.nonmanifold_facets().size(), 2u);  // both halves of the split edge keep three faces
  EXPECT_EQ(m.boundary_facets().size(), 2 * boundary);
  std::vector<bool> small(2, true);
  EXPECT_THROW(refine(m, &small), InvalidArgument);
}

TEST(Refine, EmptyMaskChangesNothing) {
  SurfaceMesh m = surface_from_arrays(icosphere(2));
  const SurfaceMesh before = m;
  std::vector<bool> none(m.capacity<0>(), false);
  const RefineStats st = refine(m, &none);
  EXPECT_TRUE(same_arrays(m, before));
  EXPECT_EQ(st.faces_split + st.faces_closed, 0u);
}
