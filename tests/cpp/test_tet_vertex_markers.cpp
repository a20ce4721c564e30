// Vertex markers of the tetrahedralization (boundary_vertex_markers): the rule on a hand-made mesh, then
// nested spheres, a hole, an interface between two domains, Steiner points and 10-node cells, each through
// the child process and in process. Expected markers come from the geometry (which input surface or box
// side a vertex lies on), not from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "gamer/error.h"
#include "gamer/tetrahedralization/tet_mesh.h"
#include "gamer/tetrahedralization/tetrahedralize.h"
#include "tet_test_meshes.h"

using namespace gamer;
using gamer::test::box_surface;
using gamer::test::make_domain;
using gamer::test::sphere_surface;

namespace {

using Coord = std::array<double, 3>;
Coord coord(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

std::set<Coord> coords(const SurfaceArrays& s) {
  std::set<Coord> r;
  for (const Vec3& p : s.vertices) r.insert(coord(p));
  return r;
}

// Vertex coordinates of the result grouped by vertex marker.
std::map<int, std::set<Coord>> by_marker(const TetArrays& m) {
  std::map<int, std::set<Coord>> r;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) r[m.vertex_markers[v]].insert(coord(m.vertices[v]));
  return r;
}

// Runs the domains through the child process and in process; both must give the same vertex markers.
std::vector<TetResult> both_paths(const std::vector<Domain>& ds, TetOptions opt = {}) {
  opt.isolate = true;
  TetResult a = tetrahedralize(ds, opt);
  opt.isolate = false;
  TetResult b = tetrahedralize(ds, opt);
  EXPECT_EQ(a.mesh.vertex_markers, b.mesh.vertex_markers);
  return {std::move(a), std::move(b)};
}

// Expected marker of a point of the box [0,1]^3 whose side k (x=0, x=1, y=0, y=1, z=0, z=1) has marker
// side_marker[k]: the largest marker of the sides it lies on, 0 inside.
int box_rule(const Vec3& p, const std::array<int, 6>& side_marker) {
  int best = kUnmarked;
  bool on_side = false;
  for (int k = 0; k < 6; ++k)
    if (std::abs(p[k / 2] - double(k % 2)) < 1e-12) {
      best = on_side ? std::max(best, side_marker[k]) : side_marker[k];
      on_side = true;
    }
  return best;
}

// The unit box with markers per side: the faces of box_surface come in pairs per side (z=0, z=1, y=0, y=1,
// x=0, x=1 order of its quads), so each face gets the marker of the side its vertices lie on.
SurfaceArrays box_with_side_markers(const std::array<int, 6>& side_marker) {
  SurfaceArrays s = box_surface({0, 0, 0}, {1, 1, 1});
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const Vec3 c = (s.vertices[s.faces[f][0]] + s.vertices[s.faces[f][1]] + s.vertices[s.faces[f][2]]) / 3.0;
    for (int k = 0; k < 6; ++k)
      if (std::abs(c[k / 2] - double(k % 2)) < 1e-12) s.markers[f] = side_marker[k];
  }
  return s;
}

}  // namespace

TEST(BoundaryVertexMarkers, LargestMarkerWinsUnmarkedGetsBoundaryValue) {
  // Vertices 0..5; faces (0,1,2) marker 3, (1,2,3) marker 5, (3,4,1) unmarked; vertex 5 on no face.
  const std::vector<Triangle> faces{{0, 1, 2}, {1, 2, 3}, {3, 4, 1}};
  const std::vector<int> markers{3, 5, kUnmarked};
  EXPECT_EQ(boundary_vertex_markers(6, faces, markers), (std::vector<int>{3, 5, 5, 5, 0, 0}));
  EXPECT_EQ(boundary_vertex_markers(6, faces, markers, -1), (std::vector<int>{3, 5, 5, 5, -1, 0}));
  // Face order does not matter, and a negative marker is a marker (it beats the unmarked face).
  const std::vector<Triangle> reversed{{3, 4, 1}, {1, 2, 3}, {0, 1, 2}};
  EXPECT_EQ(boundary_vertex_markers(6, reversed, {kUnmarked, -4, -2}, 9), (std::vector<int>{-2, -2, -2, -4, 9, 0}));
}

TEST(BoundaryVertexMarkers, MidsideNodesOfFaceEdges) {
  // One tet (0,1,2,3) with midside nodes 4..9 in kEdgeNodeOrder; face (0,1,2) marked 7, the others not listed.
  const std::vector<Tetrahedron> cells{{0, 1, 2, 3}};
  const std::vector<std::array<Index, 6>> edge_nodes{{4, 5, 6, 7, 8, 9}};
  const auto vm = boundary_vertex_markers(10, {{0, 1, 2}}, {7}, kUnmarked, cells, edge_nodes);
  // Edges (0,1), (1,2), (0,2) are the face's: nodes 4, 5, 6; edges to vertex 3 are not.
  EXPECT_EQ(vm, (std::vector<int>{7, 7, 7, 0, 7, 7, 7, 0, 0, 0}));
}

TEST(BoundaryVertexMarkers, Errors) {
  try {
    boundary_vertex_markers(3, {{0, 1, 3}}, {1});
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_STREQ(e.what(), "boundary_vertex_markers: face 0 refers to vertex 3 of 3");
  }
  try {
    boundary_vertex_markers(3, {{0, 1, 2}}, {});
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_STREQ(e.what(), "boundary_vertex_markers: 0 face markers for 1 faces");
  }
  try {
    boundary_vertex_markers(4, {{0, 1, 2}}, {1}, 0, {{0, 1, 2, 3}}, {{0, 1, 2, 3, 0, 99}});
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_STREQ(e.what(), "boundary_vertex_markers: edge node 5 of cell 0 refers to vertex 99 of 4");
  }
  try {
    boundary_vertex_markers(4, {{0, 1, 2}}, {1}, 0, {}, {{0, 1, 2, 3, 0, 1}});
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_STREQ(e.what(), "boundary_vertex_markers: edge nodes of 1 cells for 0 cells");
  }
}

TEST(TetVertexMarkers, NestedSpheres) {
  const SurfaceArrays outer = sphere_surface({0, 0, 0}, 2.0, 2, 10), inner = sphere_surface({0.1, 0, 0}, 1.0, 2, 20);
  const std::vector<Domain> ds{make_domain(outer, 1), make_domain(inner, 2)};
  for (const TetResult& r : both_paths(ds)) {
    ASSERT_EQ(r.mesh.vertex_markers.size(), r.mesh.vertices.size());
    const auto groups = by_marker(r.mesh);
    ASSERT_EQ(groups.size(), 3u);
    // With Y the surfaces get no Steiner points: the marked vertices are exactly the input vertices.
    EXPECT_EQ(groups.at(20), coords(inner));
    EXPECT_EQ(groups.at(10), coords(outer));
    EXPECT_EQ(groups.at(20).size() + groups.at(10).size(), outer.vertices.size() + inner.vertices.size());
    for (const Coord& p : groups.at(0)) {
      const double r_out = Vec3(p[0], p[1], p[2]).norm(), r_in = (Vec3(p[0], p[1], p[2]) - Vec3(0.1, 0, 0)).norm();
      EXPECT_LT(r_out, 2.0 - 1e-3);  // interior: strictly inside the outer sphere, off the inner one
      EXPECT_GT(std::abs(r_in - 1.0), 1e-6);
    }
    EXPECT_GT(groups.at(0).size(), 0u);
  }
}

TEST(TetVertexMarkers, UnmarkedSurfaceGetsTheBoundaryValue) {
  SurfaceArrays outer = sphere_surface({0, 0, 0}, 2.0, 1, kUnmarked);
  const SurfaceArrays inner = sphere_surface({0, 0, 0}, 1.0, 1, 20);
  TetOptions opt;
  opt.unmarked_boundary_vertex_marker = -7;
  for (const TetResult& r : both_paths({make_domain(outer, 1), make_domain(inner, 2)}, opt)) {
    const auto groups = by_marker(r.mesh);
    EXPECT_EQ(groups.at(-7), coords(outer));
    EXPECT_EQ(groups.at(20), coords(inner));
  }
  // By default an unmarked boundary vertex is unmarked (0), like an interior one.
  const TetResult r = tetrahedralize({make_domain(outer, 1), make_domain(inner, 2)});
  EXPECT_EQ(by_marker(r.mesh).count(-7), 0u);
  for (std::size_t v = 0; v < outer.vertices.size(); ++v) EXPECT_EQ(r.mesh.vertex_markers[v], 0);
}

TEST(TetVertexMarkers, HoleSurfaceVerticesCarryItsMarker) {
  const SurfaceArrays box = box_surface({-2, -2, -2}, {2, 2, 2}, 10), hole = sphere_surface({0, 0, 0}, 1.0, 2, 30);
  for (const TetResult& r : both_paths({make_domain(box, 1), make_domain(hole, 0, /*hole=*/true)})) {
    const auto groups = by_marker(r.mesh);
    EXPECT_EQ(groups.at(30), coords(hole));
    EXPECT_EQ(groups.at(10), coords(box));
  }
}

TEST(TetVertexMarkers, InterfaceBetweenTwoDomains) {
  // Two unit boxes side by side, sharing the side x = 1: A's faces there carry the interface marker 5, B
  // gives them unmarked (the first non-zero marker wins). A's other sides are 1, B's 2.
  SurfaceArrays a = box_with_side_markers({1, 5, 1, 1, 1, 1});
  SurfaceArrays b = box_with_side_markers({kUnmarked, 2, 2, 2, 2, 2});
  for (Vec3& p : b.vertices) p.x() += 1.0;
  const std::set<Coord> corners = [&] {
    std::set<Coord> c = coords(a);
    for (const Coord& p : coords(b)) c.insert(p);
    return c;
  }();
  ASSERT_EQ(corners.size(), 12u);
  for (const TetResult& r : both_paths({make_domain(a, 1), make_domain(b, 2)})) {
    std::size_t seen = 0;
    for (std::size_t v = 0; v < r.mesh.vertices.size(); ++v) {
      const Vec3& p = r.mesh.vertices[v];
      if (!corners.count(coord(p))) {
        // With Y the boundary gets no Steiner points: any other vertex is interior.
        EXPECT_EQ(r.mesh.vertex_markers[v], kUnmarked) << "vertex " << v;
        continue;
      }
      ++seen;
      // On the interface the largest of 5 (interface), 1 (A's sides) and 2 (B's sides) wins.
      const int want = p.x() == 0.0 ? 1 : p.x() == 1.0 ? 5 : 2;
      EXPECT_EQ(r.mesh.vertex_markers[v], want) << "vertex " << v << " at x = " << p.x();
    }
    EXPECT_EQ(seen, 12u);
  }
}

TEST(TetVertexMarkers, SteinerPointsOnFacesAndEdges) {
  // Without Y and with a volume bound TetGen splits the box's faces and edges; a vertex on one side gets
  // its marker, on an edge or corner the largest of its sides, inside 0.
  const std::array<int, 6> sides{4, 9, 6, 3, 8, 2};
  TetOptions opt;
  opt.keep_input_surface = false;
  opt.max_volume = 0.002;
  for (const TetResult& r : both_paths({make_domain(box_with_side_markers(sides), 1)}, opt)) {
    ASSERT_GT(r.mesh.vertices.size(), 100u);
    std::size_t on_boundary = 0;
    for (std::size_t v = 0; v < r.mesh.vertices.size(); ++v) {
      const int want = box_rule(r.mesh.vertices[v], sides);
      on_boundary += want != kUnmarked;
      ASSERT_EQ(r.mesh.vertex_markers[v], want) << "vertex " << v;
    }
    EXPECT_GT(on_boundary, 8u);  // Steiner points on the boundary, not only the corners
  }
}

TEST(TetVertexMarkers, SecondOrderMidsideNodes) {
  const std::array<int, 6> sides{4, 9, 6, 3, 8, 2};
  TetOptions opt;
  opt.second_order = true;
  for (const TetResult& r : both_paths({make_domain(box_with_side_markers(sides), 1)}, opt)) {
    ASSERT_EQ(r.edge_nodes.size(), r.mesh.cells.size());
    std::set<Index> boundary_midside;
    for (const auto& nodes : r.edge_nodes)
      for (Index n : nodes) {
        const int want = box_rule(r.mesh.vertices[n], sides);
        if (want != kUnmarked) boundary_midside.insert(n);
        ASSERT_EQ(r.mesh.vertex_markers[n], want) << "midside node " << n;
      }
    EXPECT_EQ(boundary_midside.size(), 18u);  // 12 box edges + 6 face diagonals
  }
}

TEST(TetMeshVertexMarkers, RoundTripAndSizeError) {
  TetArrays a;
  a.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  a.cells = {{0, 1, 2, 3}};
  a.vertex_markers = {4, 0, -2, 7};
  EXPECT_EQ(to_arrays(tet_from_arrays(a)).vertex_markers, a.vertex_markers);
  a.vertex_markers.clear();
  EXPECT_EQ(to_arrays(tet_from_arrays(a)).vertex_markers, (std::vector<int>{0, 0, 0, 0}));
  a.vertex_markers = {1, 2};
  try {
    tet_from_arrays(a);
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_STREQ(e.what(), "vertex_markers: 2 markers for 4 vertices");
  }
}
