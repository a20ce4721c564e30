// Self-intersections and topology of the real meshes in shared/data, against the counts in its
// README (an independent brute-force check by the data curator) and our own O(n^2) reference.
#include <gtest/gtest.h>

#include <string>

#include "gamer/analysis/intersections.h"
#include "gamer/analysis/quality.h"
#include "gamer/io/io.h"

using namespace gamer;

namespace {
std::string data(const std::string& rel) { return std::string(GAMER_DATA_DIR) + "/" + rel; }

int shared_vertices(const SurfaceArrays& a, Index f, Index g) {
  int n = 0;
  for (Index x : a.faces[f])
    for (Index y : a.faces[g]) n += x == y;
  return n;
}

// The README's brute force counts triangles crossing a triangle with which they share no vertex.
std::size_t faces_in_vertex_disjoint_pairs(const SurfaceArrays& a, const std::vector<std::pair<Index, Index>>& pairs) {
  std::vector<std::pair<Index, Index>> disjoint;
  for (const auto& p : pairs)
    if (shared_vertices(a, p.first, p.second) == 0) disjoint.push_back(p);
  return faces_in_pairs(disjoint).size();
}

// Independent floating-point check of a pair sharing exactly one vertex v (not coplanar): both
// triangles meet the line L of their planes' intersection (through v) in an interval starting at
// v; they intersect beyond v iff both intervals extend to the same side. Returns the overlap
// length (0 if none).
double overlap_beyond_shared_vertex(const SurfaceArrays& a, Index f, Index g) {
  Index v = 0;
  for (Index x : a.faces[f])
    for (Index y : a.faces[g])
      if (x == y) v = x;
  Vec3 t[3], u[3];
  for (int k = 0; k < 3; ++k) {
    t[k] = a.vertices[a.faces[f][k]];
    u[k] = a.vertices[a.faces[g][k]];
  }
  const Vec3 n1 = (t[1] - t[0]).cross(t[2] - t[0]).normalized(), n2 = (u[1] - u[0]).cross(u[2] - u[0]).normalized();
  const Vec3 d = n1.cross(n2).normalized(), o = a.vertices[v];
  auto interval = [&](const Vec3* p, const Vec3& n, double& lo, double& hi) {
    lo = 0;
    hi = 0;
    for (int k = 0; k < 3; ++k) {
      const int l = (k + 1) % 3;
      const double sk = n.dot(p[k] - o), sl = n.dot(p[l] - o);
      if (sk == 0) {  // a corner on the other plane (e.g. an edge lying in it)
        lo = std::min(lo, (p[k] - o).dot(d));
        hi = std::max(hi, (p[k] - o).dot(d));
      }
      if (sk * sl < 0) {
        const double s = (p[k] + sk / (sk - sl) * (p[l] - p[k]) - o).dot(d);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
    }
  };
  double l1, h1, l2, h2;
  interval(t, n2, l1, h1);
  interval(u, n1, l2, h2);
  return std::max(std::min(h1, h2), std::min(-l1, -l2));
}

void check_shared_vertex_pairs(const SurfaceArrays& a, const std::vector<std::pair<Index, Index>>& pairs) {
  std::size_t checked = 0;
  for (const auto& [f, g] : pairs)
    if (shared_vertices(a, f, g) == 1) {
      EXPECT_GT(overlap_beyond_shared_vertex(a, f, g), 0.0) << "faces " << f << " " << g;
      ++checked;
    }
  EXPECT_GT(checked, 0u);
}
}  // namespace

TEST(SelfIntersectionsData, D001DendriteHas111IntersectingTriangles) {
  const SurfaceArrays a = read_surface(data("cell_meshes/d001_dendrite.obj"));
  ASSERT_EQ(a.faces.size(), 44576u);
  const auto pairs = self_intersections(a);
  EXPECT_EQ(faces_in_vertex_disjoint_pairs(a, pairs), 111u);
  // Beyond the README's count: faces sharing one vertex that cut through each other.
  check_shared_vertex_pairs(a, pairs);
}

TEST(SelfIntersectionsData, CowMatchesBruteForceAndReadme) {
  const SurfaceArrays a = read_surface(data("test_meshes/classic/cow.obj"));
  const auto fast = self_intersections(a);
  EXPECT_EQ(fast, self_intersections_brute_force(a));
  EXPECT_EQ(faces_in_vertex_disjoint_pairs(a, fast), 72u);
  check_shared_vertex_pairs(a, fast);
}

TEST(SelfIntersectionsData, BeetleCountAndTopology) {
  const SurfaceArrays a = read_surface(data("test_meshes/classic/beetle.obj"));
  const auto pairs = self_intersections(a);
  EXPECT_EQ(faces_in_vertex_disjoint_pairs(a, pairs), 42u);
  check_shared_vertex_pairs(a, pairs);
  const auto t = topology_summary(surface_from_arrays(a));
  EXPECT_EQ(t.solid.nonmanifold_edges.size(), 47u);
  EXPECT_EQ(t.solid.boundary_edges.size(), 296u);
  EXPECT_EQ(t.boundary_loops, 23u);
  EXPECT_EQ(t.components.size(), 2u);
}

TEST(SelfIntersectionsData, BoutonCount) {
  const SurfaceArrays a = read_surface(data("cell_meshes/bouton_1_scholl.obj"));
  EXPECT_EQ(faces_in_vertex_disjoint_pairs(a, self_intersections(a)), 6u);
}

TEST(TopologyData, CowPinchedVertexAndDendriteGenus) {
  const auto cow = topology_summary(surface_from_arrays(read_surface(data("test_meshes/classic/cow.obj"))));
  EXPECT_EQ(cow.solid.nonmanifold_vertices.size(), 1u);
  EXPECT_TRUE(cow.solid.closed());
  const auto d001 = topology_summary(surface_from_arrays(read_surface(data("cell_meshes/d001_dendrite.obj"))));
  ASSERT_EQ(d001.components.size(), 1u);
  EXPECT_EQ(d001.genus, 7);
  EXPECT_EQ(d001.betti, (std::array<long long, 3>{1, 14, 1}));
  EXPECT_TRUE(d001.is_solid());
}
