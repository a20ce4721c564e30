// repair_self_intersections: generated meshes with a known defect (a sphere whose vertex is pushed
// through the far side, a wedge with a knife edge), the real tangled cell meshes of shared/data
// followed by the conditioning pipeline of test_coarsen_pipeline.cpp, clean surfaces left bit for
// bit, and every error path with the mesh unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>

#include "cell_pipeline.h"
#include "gamer/analysis/intersections.h"
#include "gamer/conditioning/refine.h"
#include "gamer/io/io.h"
#include "gamer/mesh/geometry.h"
#include "gamer/repair/repair_intersections.h"
#include "mesh_checks.h"
#include "test_data.h"

namespace gamer {
namespace {

using gamer::testing::data_path;

// Unit icosphere (level 3) whose vertex farthest along `dir` is moved to -1.3 * dir: its fan
// passes through the far side of the sphere. Faces with centroid z > 0 get marker 1, the others 2.
SurfaceArrays pierced_sphere(const Vec3& dir) {
  SurfaceArrays a = icosphere(3);
  std::size_t tip = 0;
  for (std::size_t i = 1; i < a.vertices.size(); ++i)
    if (a.vertices[i].dot(dir) > a.vertices[tip].dot(dir)) tip = i;
  a.vertices[tip] = -1.3 * dir;
  for (const Triangle& t : a.faces) {
    const double z = a.vertices[t[0]].z() + a.vertices[t[1]].z() + a.vertices[t[2]].z();
    a.markers.push_back(z > 0 ? 1 : 2);
  }
  return a;
}

// Faces at an edge whose two face normals differ by more than `angle` degrees (counted here, not
// by the code under test).
std::size_t faces_at_pleats(const SurfaceMesh& m, double angle) {
  std::vector<char> at(m.capacity<2>(), 0);
  m.for_each<1>([&](EdgeId e) {
    const auto f = m.up(e);
    if (f.size() == 2 && face_normal(m, f[0]).dot(face_normal(m, f[1])) < std::cos(angle * M_PI / 180))
      at[f[0].index] = at[f[1].index] = 1;
  });
  std::size_t n = 0;
  for (char c : at) n += c;
  return n;
}

// A closed surface, manifold, consistently oriented, with positive volume.
void expect_closed_manifold_oriented(const SurfaceMesh& m) {
  EXPECT_NO_THROW(m.validate());
  const TopologyReport t = topology(m);
  EXPECT_TRUE(t.closed()) << t.boundary_edges.size() << " boundary edges";
  EXPECT_TRUE(t.manifold()) << t.nonmanifold_edges.size() << " nm edges, " << t.nonmanifold_vertices.size() << " nm vertices";
  EXPECT_TRUE(t.consistently_oriented()) << t.inconsistent_edges.size() << " inconsistent edges";
  EXPECT_GT(signed_volume(m), 0);
}

TEST(RepairIntersections, PiercedSphereIsRepairedAndMarkersOfOneMarkerRegionsKept) {
  SurfaceMesh m = surface_from_arrays(pierced_sphere(Vec3::UnitZ()));
  const std::size_t pairs = self_intersections(m).size();
  ASSERT_GT(pairs, 0u);
  const double vol0 = signed_volume(m);
  const RepairIntersectionsStats s = repair_self_intersections(m);
  EXPECT_EQ(s.pairs_before, pairs);
  EXPECT_EQ(s.pairs_after, 0u);
  EXPECT_TRUE(s.faces_left.empty());
  EXPECT_TRUE(self_intersections(m).empty());
  expect_closed_manifold_oriented(m);
  EXPECT_EQ(m.euler_characteristic(), 2);
  // The cut region at the top and the one crossed at the bottom each lie in one marker: their
  // patches take it, so no face is unmarked and each marker is still one region.
  const auto counts = testing::marker_counts(m);
  EXPECT_EQ(counts.count(kUnmarked), 0u);
  EXPECT_EQ(testing::marker_region_counts(m), (std::map<int, std::size_t>{{1, 1}, {2, 1}}));
  // The spike took volume out of the sphere; the repaired surface is the sphere again (the
  // icosphere's own volume is 4/3 pi within 2 %).
  EXPECT_GT(s.volume_after, vol0);
  EXPECT_NEAR(s.volume_after, 4.0 / 3.0 * M_PI, 0.03 * 4.0 / 3.0 * M_PI);
  EXPECT_DOUBLE_EQ(s.volume_before, vol0);
  EXPECT_DOUBLE_EQ(s.volume_after, signed_volume(m));
  EXPECT_EQ(s.faces_after, m.size<2>());
  EXPECT_EQ(s.faces_before - s.faces_removed + s.faces_added, s.faces_after);
  EXPECT_GE(s.holes_filled, 2u);
  EXPECT_GE(s.iterations, 1u);
  EXPECT_EQ(s.euler_before, 2);
  EXPECT_EQ(s.euler_after, 2);
  // Compacted: handles are 0..n-1.
  EXPECT_EQ(m.capacity<0>(), m.size<0>());
  EXPECT_EQ(m.capacity<2>(), m.size<2>());
}

TEST(RepairIntersections, PatchOfARegionSpanningTwoMarkersIsUnmarked) {
  // The spike starts on the equator, where markers 1 and 2 meet, and ends on the opposite side of
  // the equator: both cut regions hold faces of both markers.
  SurfaceMesh m = surface_from_arrays(pierced_sphere(Vec3::UnitX()));
  const std::size_t unmarked_before = testing::marker_counts(m).count(kUnmarked);
  ASSERT_EQ(unmarked_before, 0u);
  const RepairIntersectionsStats s = repair_self_intersections(m);
  EXPECT_EQ(s.pairs_after, 0u);
  expect_closed_manifold_oriented(m);
  const auto counts = testing::marker_counts(m);
  ASSERT_EQ(counts.count(kUnmarked), 1u);
  EXPECT_EQ(counts.at(kUnmarked), s.faces_added);
}

TEST(RepairIntersections, CleanSurfacesAreReturnedBitForBit) {
  for (const std::string& path : {std::string(), data_path("cell_meshes/spines/mushroom_spine.stl")}) {
    SurfaceMesh m = surface_from_arrays(path.empty() ? icosphere(4) : read_surface(path));
    const SurfaceMesh before = m;
    const RepairIntersectionsStats s = repair_self_intersections(m);
    EXPECT_TRUE(testing::same_arrays(m, before)) << path;
    EXPECT_EQ(m.capacity<0>(), before.capacity<0>());
    EXPECT_EQ(s.pairs_before, 0u);
    EXPECT_EQ(s.pleat_faces_before, 0u);
    EXPECT_EQ(s.iterations, 0u);
    EXPECT_EQ(s.faces_removed + s.faces_added, 0u);
    EXPECT_EQ(s.faces_after, m.size<2>());
    EXPECT_DOUBLE_EQ(s.volume_after, s.volume_before);
  }
}

// A closed triangular prism whose apex edge has an interior angle of 20 degrees (face normals 160
// degrees apart), refined three times: a pleat without any intersection.
SurfaceMesh knife_wedge() {
  const double h = 1.0, half = h * std::tan(10 * M_PI / 180);
  SurfaceArrays a;
  a.vertices = {{0, 0, h}, {-half, 0, 0}, {half, 0, 0}, {0, 3, h}, {-half, 3, 0}, {half, 3, 0}};
  a.faces = {{0, 1, 2}, {3, 5, 4}, {0, 4, 1}, {0, 3, 4}, {0, 5, 3}, {0, 2, 5}, {1, 5, 2}, {1, 4, 5}};
  SurfaceMesh m = surface_from_arrays(a);
  for (int i = 0; i < 3; ++i) refine(m);
  return m;
}

TEST(RepairIntersections, PleatsAreCutOnlyWithAPleatAngle) {
  SurfaceMesh m = knife_wedge();
  ASSERT_TRUE(self_intersections(m).empty());
  ASSERT_GT(signed_volume(m), 0);
  const std::size_t pleats = faces_at_pleats(m, 120);
  ASSERT_GT(pleats, 0u);
  const SurfaceMesh before = m;
  RepairIntersectionsOptions off;
  off.pleat_angle = 0;
  const RepairIntersectionsStats s0 = repair_self_intersections(m, off);
  EXPECT_TRUE(testing::same_arrays(m, before));
  EXPECT_EQ(s0.pleat_faces_before, 0u);

  const RepairIntersectionsStats s = repair_self_intersections(m);
  EXPECT_EQ(s.pleat_faces_before, pleats);
  EXPECT_EQ(s.pleat_faces_after, faces_at_pleats(m, 120));
  EXPECT_LT(s.pleat_faces_after, pleats);
  EXPECT_GT(s.faces_removed, 0u);
  EXPECT_TRUE(self_intersections(m).empty());
  expect_closed_manifold_oriented(m);
  EXPECT_EQ(m.euler_characteristic(), 2);
}

TEST(RepairIntersections, IterationLimitReportsWhatIsLeft) {
  // One round without extra rings: on d001 the patches of some tangles still cross other faces
  // (the default's later, wider rounds remove them); on the bouton pleats are left.
  RepairIntersectionsOptions one;
  one.max_iterations = 1;
  one.rings = 0;
  SurfaceMesh m = surface_from_arrays(read_surface(data_path("cell_meshes/d001_dendrite.obj")));
  const RepairIntersectionsStats s = repair_self_intersections(m, one);
  EXPECT_EQ(s.iterations, 1u);
  const auto pairs = self_intersections(m);
  EXPECT_GT(pairs.size(), 0u);
  EXPECT_EQ(s.pairs_after, pairs.size());
  std::vector<Index> faces;
  for (const auto& p : pairs) {
    faces.push_back(p.first.index);
    faces.push_back(p.second.index);
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  EXPECT_EQ(s.faces_left, faces);
  EXPECT_EQ(s.pleat_faces_after, faces_at_pleats(m, 120));
  expect_closed_manifold_oriented(m);

  SurfaceMesh b = surface_from_arrays(read_surface(data_path("cell_meshes/bouton_1_scholl.obj")));
  const RepairIntersectionsStats sb = repair_self_intersections(b, one);
  EXPECT_EQ(sb.iterations, 1u);
  EXPECT_GT(sb.pleat_faces_after, 0u);
  EXPECT_EQ(sb.pleat_faces_after, faces_at_pleats(b, 120));
}

// Two unit right tetrahedra, the second moved by (0.2, 0.2, 0.2): they cross each other.
SurfaceArrays overlapping_tetrahedra(const Vec3& at) {
  SurfaceArrays a;
  const Vec3 corner[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Vec3& shift : {Vec3(0, 0, 0), Vec3(0.2, 0.2, 0.2)})
    for (const Vec3& c : corner) a.vertices.push_back(at + shift + c);
  for (Index k : {0u, 4u})
    for (const Triangle& t : {Triangle{0, 2, 1}, Triangle{0, 1, 3}, Triangle{0, 3, 2}, Triangle{1, 2, 3}})
      a.faces.push_back({t[0] + k, t[1] + k, t[2] + k});
  return a;
}

TEST(RepairIntersections, ATangledSpeckComponentIsDropped) {
  SurfaceArrays a = pierced_sphere(Vec3::UnitZ());
  const SurfaceArrays tets = overlapping_tetrahedra(Vec3(5, 0, 0));
  const Index n = static_cast<Index>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), tets.vertices.begin(), tets.vertices.end());
  for (const Triangle& t : tets.faces) {
    a.faces.push_back({t[0] + n, t[1] + n, t[2] + n});
    a.markers.push_back(3);
  }
  SurfaceMesh m = surface_from_arrays(a);
  ASSERT_EQ(m.components(), 3u);
  const RepairIntersectionsStats s = repair_self_intersections(m);
  EXPECT_EQ(s.specks_dropped, 2u);
  EXPECT_EQ(s.pairs_after, 0u);
  EXPECT_EQ(m.components(), 1u);
  EXPECT_EQ(testing::marker_counts(m).count(3), 0u);
  expect_closed_manifold_oriented(m);
}

// ------------------------------------------------------------------ the real tangled cell meshes

struct Case {
  const char* path;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.path; }
class RepairReal : public ::testing::TestWithParam<Case> {};

TEST_P(RepairReal, NoIntersectionLeftAndThePipelineThenKeepsEveryAngleAbove20) {
  const std::string path = data_path(GetParam().path);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  SurfaceMesh m = surface_from_arrays(read_surface(path));
  ASSERT_GT(self_intersections(m).size(), 0u);
  const double vol0 = signed_volume(m);
  const std::size_t components0 = m.components();
  const RepairIntersectionsStats s = repair_self_intersections(m);
  EXPECT_GT(s.pairs_before, 0u);
  EXPECT_EQ(s.pairs_after, 0u);
  EXPECT_TRUE(self_intersections(m).empty());
  expect_closed_manifold_oriented(m);
  EXPECT_NEAR(signed_volume(m) / vol0, 1.0, 0.01);
  EXPECT_EQ(m.components(), components0);  // nothing split off

  // The pipeline of test_coarsen_pipeline.cpp.
  const double vol1 = signed_volume(m);
  testing::run_cell_pipeline(m);
  EXPECT_NO_THROW(m.validate());
  EXPECT_GE(min_face_angle_deg(m), 20.0);  // issue 21's bound for the cell meshes
  EXPECT_EQ(small_angle_faces(m).below, 0u);
  EXPECT_NEAR(signed_volume(m) / vol1, 1.0, 0.01);
  EXPECT_NEAR(signed_volume(m) / vol0, 1.0, 0.01);
  expect_closed_manifold_oriented(m);
  EXPECT_TRUE(self_intersections(m).empty());
}

TEST(RepairD001, CuttingOnlyTheIntersectionsThePipelineMakesNoNewOne) {
  // With pleat_angle 0 the pleats of d001 stay: thin folds, where the pipeline's smoothing once moved
  // a vertex by a fifth of its clearance into two faces nearer than that (the guard now tests the
  // faces of vertices in such thin places whenever they move), and where normal smoothing, unguarded
  // then, made 5 intersecting pairs.
  SurfaceMesh m = surface_from_arrays(read_surface(data_path("cell_meshes/d001_dendrite.obj")));
  RepairIntersectionsOptions o;
  o.pleat_angle = 0;
  repair_self_intersections(m, o);
  ASSERT_TRUE(self_intersections(m).empty());
  testing::run_cell_pipeline(m);
  EXPECT_TRUE(self_intersections(m).empty());
  expect_closed_manifold_oriented(m);
}

INSTANTIATE_TEST_SUITE_P(CellMeshes, RepairReal,
                         ::testing::Values(Case{"cell_meshes/d001_dendrite.obj"}, Case{"cell_meshes/bouton_1_scholl.obj"}),
                         gamer::testing::FileTestName());

// ------------------------------------------------------------------ errors, mesh unchanged

// The message of the E that call() throws (a MeshError unless said), checking the mesh is unchanged.
template <class E = MeshError, class F>
std::string error_of(SurfaceMesh& m, F&& call) {
  const SurfaceMesh before = m;
  try {
    call();
  } catch (const E& e) {
    EXPECT_TRUE(testing::same_arrays(m, before));
    return e.what();
  }
  ADD_FAILURE() << "no exception of the expected type";
  return {};
}

TEST(RepairIntersectionsErrors, InvalidOptionsAreRefused) {
  SurfaceMesh m = surface_from_arrays(pierced_sphere(Vec3::UnitZ()));
  auto with = [&](auto set) {
    RepairIntersectionsOptions o;
    set(o);
    return error_of<InvalidArgument>(m, [&] { repair_self_intersections(m, o); });
  };
  EXPECT_EQ(with([](auto& o) { o.rings = -1; }), "repair_self_intersections: rings must be in 0..10, got -1");
  EXPECT_EQ(with([](auto& o) { o.rings = 11; }), "repair_self_intersections: rings must be in 0..10, got 11");
  EXPECT_EQ(with([](auto& o) { o.max_iterations = 0; }), "repair_self_intersections: max_iterations must be >= 1, got 0");
  EXPECT_EQ(with([](auto& o) { o.max_growth = -1; }), "repair_self_intersections: max_growth must be >= 0, got -1");
  EXPECT_EQ(with([](auto& o) { o.pleat_angle = 190; }),
            "repair_self_intersections: pleat_angle must be in 0..180 degrees, got 190.000000");
  EXPECT_NE(with([](auto& o) { o.pleat_angle = std::numeric_limits<double>::quiet_NaN(); }).find("pleat_angle must be"),
            std::string::npos);
  // Options are checked even when there is nothing to repair.
  SurfaceMesh clean = surface_from_arrays(icosphere(1));
  RepairIntersectionsOptions bad;
  bad.rings = -1;
  EXPECT_THROW(repair_self_intersections(clean, bad), InvalidArgument);
}

TEST(RepairIntersectionsErrors, InputThatIsNotAClosedOrientedManifold) {
  const SurfaceArrays pierced = pierced_sphere(Vec3::UnitZ());
  {  // a face taken out far from the spike
    SurfaceArrays a = pierced;
    a.faces.erase(a.faces.begin() + 200);
    a.markers.erase(a.markers.begin() + 200);
    SurfaceMesh m = surface_from_arrays(a);
    const std::string e = error_of(m, [&] { repair_self_intersections(m); });
    EXPECT_EQ(e.rfind("repair_self_intersections: the input is not closed: 3 boundary edges (e.g. edge (", 0), 0u) << e;
    EXPECT_NE(e.find("; fill its holes first"), std::string::npos) << e;
  }
  {  // a tetrahedron standing on an edge of the sphere: that edge has four faces
    SurfaceArrays a = pierced;
    const Index p = a.faces[300][0], q = a.faces[300][1];
    const Vec3 mid = 0.5 * (a.vertices[p] + a.vertices[q]), along = a.vertices[q] - a.vertices[p];
    const Vec3 side = mid.cross(along).normalized() * 0.05;
    const Index c = static_cast<Index>(a.vertices.size()), d = c + 1;
    a.vertices.push_back(1.3 * mid + side);
    a.vertices.push_back(1.3 * mid - side);
    for (const Triangle& t : {Triangle{p, q, c}, Triangle{p, c, d}, Triangle{p, d, q}, Triangle{q, d, c}}) {
      a.faces.push_back(t);
      a.markers.push_back(1);
    }
    SurfaceMesh m = surface_from_arrays(a);
    const std::string e = error_of(m, [&] { repair_self_intersections(m); });
    EXPECT_EQ(e.rfind("repair_self_intersections: the input is not manifold: 1 edges in more than two faces (e.g. edge (", 0),
              0u)
        << e;
  }
  {  // two closed pieces sharing one vertex (a pinch), one of them pierced
    SurfaceArrays a = pierced;
    const Index n = static_cast<Index>(a.vertices.size());
    const SurfaceArrays tet = icosphere(0, 0.5, Vec3(2.5, 0, 0));
    Index touching = 0;  // the small sphere's vertex nearest the big one
    for (Index i = 1; i < tet.vertices.size(); ++i)
      if (tet.vertices[i].x() < tet.vertices[touching].x()) touching = i;
    Index on_big = 0;
    for (Index i = 1; i < n; ++i)
      if (a.vertices[i].x() > a.vertices[on_big].x()) on_big = i;
    std::vector<Index> row(tet.vertices.size());
    for (Index i = 0; i < tet.vertices.size(); ++i) {
      if (i == touching) {
        row[i] = on_big;
        continue;
      }
      row[i] = static_cast<Index>(a.vertices.size());
      a.vertices.push_back(tet.vertices[i] + (a.vertices[on_big] - tet.vertices[touching]));
    }
    for (const Triangle& t : tet.faces) {
      a.faces.push_back({row[t[0]], row[t[1]], row[t[2]]});
      a.markers.push_back(1);
    }
    SurfaceMesh m = surface_from_arrays(a);
    const std::string e = error_of(m, [&] { repair_self_intersections(m); });
    EXPECT_EQ(e.rfind("repair_self_intersections: the input is not manifold: 1 pinched vertices (e.g. at (", 0), 0u) << e;
  }
  {  // one face wound the other way
    SurfaceArrays a = pierced;
    std::swap(a.faces[400][1], a.faces[400][2]);
    SurfaceMesh m = surface_from_arrays(a);
    const std::string e = error_of(m, [&] { repair_self_intersections(m); });
    EXPECT_EQ(e.rfind("repair_self_intersections: the input is not consistently oriented: 3 edges (e.g. edge (", 0), 0u)
        << e;
    EXPECT_NE(e.find("; run orient_outward first"), std::string::npos) << e;
  }
}

TEST(RepairIntersectionsErrors, HoleThatCannotBeFilledLeavesTheMeshUnchanged) {
  SurfaceMesh m = surface_from_arrays(pierced_sphere(Vec3::UnitZ()));
  RepairIntersectionsOptions o;
  o.max_hole_edges = 3;
  const std::string e = error_of(m, [&] { repair_self_intersections(m, o); });
  EXPECT_EQ(e.rfind("repair_self_intersections: the result would not be closed: a hole of ", 0), 0u) << e;
  EXPECT_NE(e.find(" could not be filled (too_large); the mesh is unchanged"), std::string::npos) << e;
}

TEST(RepairIntersectionsErrors, ASurfaceTangledThroughoutIsRefused) {
  SurfaceMesh m = surface_from_arrays(overlapping_tetrahedra(Vec3::Zero()));
  EXPECT_EQ(error_of(m, [&] { repair_self_intersections(m); }),
            "repair_self_intersections: the repair would leave no face: the whole surface is tangled; the mesh is "
            "unchanged");
  RepairIntersectionsOptions keep_specks;
  keep_specks.max_speck_faces = 0;
  const std::string e = error_of(m, [&] { repair_self_intersections(m, keep_specks); });
  EXPECT_EQ(e.rfind("repair_self_intersections: a whole component (4 faces, near (", 0), 0u) << e;
  EXPECT_NE(e.find(") is tangled throughout and would be cut away; the mesh is unchanged"), std::string::npos) << e;
}

TEST(RepairIntersectionsErrors, CancelledLeavesTheMeshUnchanged) {
  SurfaceMesh m = surface_from_arrays(pierced_sphere(Vec3::UnitZ()));
  const SurfaceMesh before = m;
  for (int stop_at : {0, 1}) {
    int calls = 0;
    RepairIntersectionsOptions o;
    o.progress = [&](double, const std::string&) { return calls++ < stop_at; };
    EXPECT_THROW(repair_self_intersections(m, o), Cancelled);
    EXPECT_TRUE(testing::same_arrays(m, before));
  }
}

}  // namespace
}  // namespace gamer
