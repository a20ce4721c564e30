// The smoothers' vertex classes (flip_detail::classify_vertices: interior, boundary, non-manifold),
// on meshes whose classes follow from how they are built: the fast path for closed fans oriented
// alike must give what the general rules give, and the fans it does not take (an open fan, a face
// oriented the other way, two fans at one vertex, an edge with three faces) must still be told apart.
#include <gtest/gtest.h>

#include <vector>

#include "conditioning/edge_flip_detail.h"
#include "gamer/mesh/mesh_arrays.h"

namespace gamer {
namespace {

using smooth_detail::kBoundary;
using smooth_detail::kInterior;
using smooth_detail::kNonManifold;

// The octahedron: vertices on the axes (0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z), faces outward.
SurfaceArrays octahedron(const Vec3& shift = Vec3::Zero()) {
  SurfaceArrays a;
  for (const Vec3& v : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)})
    a.vertices.push_back(v + shift);
  const Index f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (const auto& t : f) a.faces.push_back({t[0], t[1], t[2]});
  return a;
}

std::vector<std::uint8_t> classes(const SurfaceArrays& a) {
  const SurfaceMesh m = surface_from_arrays(a);
  smooth_detail::VertexFaces vf;
  vf.build(m);
  std::vector<std::uint8_t> cls = flip_detail::classify_vertices(m, vf);
  cls.resize(a.vertices.size());
  return cls;
}

TEST(ClassifyVertices, EveryVertexOfAClosedSurfaceIsInterior) {
  EXPECT_EQ(classes(octahedron()), std::vector<std::uint8_t>(6, kInterior));
}

TEST(ClassifyVertices, AFaceOrientedTheOtherWayKeepsItsCornersInterior) {
  // Orientation is not looked at: the fan around 0 is still closed, only not walked a -> b.
  SurfaceArrays a = octahedron();
  std::swap(a.faces[0][1], a.faces[0][2]);
  EXPECT_EQ(classes(a), std::vector<std::uint8_t>(6, kInterior));
}

TEST(ClassifyVertices, TheCornersOfAHoleAreBoundary) {
  SurfaceArrays a = octahedron();
  a.faces.erase(a.faces.begin());  // (0, 2, 4)
  const std::vector<std::uint8_t> expected{kBoundary, kInterior, kBoundary, kInterior, kBoundary, kInterior};
  EXPECT_EQ(classes(a), expected);
}

TEST(ClassifyVertices, TwoClosedFansAtOneVertexMakeItNonManifold) {
  // Two octahedra touching at a vertex: the second, shifted by 2 along x, has its -x corner at the
  // first's +x corner (0) and its other five corners as vertices 6-10, so vertex 0 has two closed
  // fans of four faces each.
  SurfaceArrays a = octahedron();
  const SurfaceArrays b = octahedron(Vec3(2, 0, 0));
  const Index renamed[6] = {6, 0, 7, 8, 9, 10};  // b's vertex i is a's renamed[i]
  for (Index i : {0, 2, 3, 4, 5}) a.vertices.push_back(b.vertices[i]);
  for (const auto& t : b.faces) a.faces.push_back({renamed[t[0]], renamed[t[1]], renamed[t[2]]});
  const std::vector<std::uint8_t> cls = classes(a);
  EXPECT_EQ(cls[0], kNonManifold);
  for (Index v = 1; v < 11; ++v) EXPECT_EQ(cls[v], kInterior) << "vertex " << v;
}

TEST(ClassifyVertices, TheEndsOfAnEdgeWithThreeFacesAreNonManifold) {
  // A fin (0, 4, 6) on the edge 0-4 of the octahedron, its third corner outside.
  SurfaceArrays a = octahedron();
  a.vertices.push_back(Vec3(1, 1, 1));
  a.faces.push_back({0, 4, 6});
  const std::vector<std::uint8_t> cls = classes(a);
  EXPECT_EQ(cls[0], kNonManifold);
  EXPECT_EQ(cls[4], kNonManifold);
  EXPECT_EQ(cls[6], kBoundary);
  for (Index v : {1, 2, 3, 5}) EXPECT_EQ(cls[v], kInterior) << "vertex " << v;
}

}  // namespace
}  // namespace gamer
