// The CASC data structure: construction, lookup, traversal, removal and topology queries, checked
// against facts of the shapes (Euler characteristics, boundary counts) and validate() after every
// mutation.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <set>
#include <string>

#include "gamer/mesh/primitives.h"
#include "gamer/mesh/surface_mesh.h"
#include "gamer/tetrahedralization/tet_mesh.h"
#include "mesh_checks.h"
#include "tet_test_meshes.h"

using namespace gamer;
using gamer::testing::enclosed_volume;

namespace {

SurfaceMesh from(const SurfaceArrays& a) {
  SurfaceMesh m = surface_from_arrays(a);
  m.validate();
  return m;
}

// Two triangles fans meeting only at vertex 0: a bow-tie.
SurfaceArrays bowtie() {
  SurfaceArrays a;
  a.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  a.faces = {{0, 1, 2}, {0, 3, 4}};
  return a;
}

}  // namespace

TEST(SurfaceMesh, IcosphereCountsAndEuler) {
  for (int level = 0; level <= 3; ++level) {
    SurfaceMesh m = from(icosphere(level));
    const std::size_t f = 20u << (2 * level);
    EXPECT_EQ(m.size<2>(), f);
    EXPECT_EQ(m.size<1>(), f * 3 / 2);
    EXPECT_EQ(m.size<0>(), f / 2 + 2);
    EXPECT_EQ(m.euler_characteristic(), 2);
    EXPECT_TRUE(m.boundary_facets().empty());
    EXPECT_TRUE(m.nonmanifold_facets().empty());
    EXPECT_TRUE(m.nonmanifold_vertices().empty());
    EXPECT_EQ(m.components(), 1u);
    OrientationReport o = m.orientation();
    EXPECT_TRUE(o.orientable);
    EXPECT_EQ(o.inconsistent_facets, 0u);
    EXPECT_GT(enclosed_volume(m), 0.0);
  }
}

TEST(SurfaceMesh, TorusAndGridTopology) {
  SurfaceMesh t = from(torus(2.0, 0.5, 24, 12));
  EXPECT_EQ(t.euler_characteristic(), 0);
  EXPECT_TRUE(t.boundary_facets().empty());
  SurfaceMesh g = from(grid(5, 4));
  EXPECT_EQ(g.euler_characteristic(), 1);
  EXPECT_EQ(g.boundary_facets().size(), 2u * (5 + 4));
}

TEST(SurfaceMesh, BoxIsClosedAndOutward) {
  SurfaceMesh b = from(box(Vec3(0, 0, 0), Vec3(1, 2, 3), 3));
  EXPECT_EQ(b.euler_characteristic(), 2);
  EXPECT_TRUE(b.boundary_facets().empty());
  EXPECT_NEAR(enclosed_volume(b), 6.0, 1e-12);
}

TEST(SurfaceMesh, RoundTripThroughArraysKeepsOrderAndMarkers) {
  SurfaceArrays a = icosphere(2);
  for (std::size_t i = 0; i < a.faces.size(); ++i) a.markers.push_back(int(i % 7) - 3);
  SurfaceArrays b = to_arrays(from(a));
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.faces, b.faces);  // stored order, not sorted: winding and first vertex kept
  EXPECT_EQ(a.markers, b.markers);
}

TEST(SurfaceMesh, DuplicateFacesAreDroppedAndReported) {
  SurfaceArrays a = icosphere(0);
  a.faces.push_back({a.faces[3][2], a.faces[3][1], a.faces[3][0]});  // same set, other winding
  a.faces.push_back(a.faces[7]);
  BuildReport r;
  SurfaceMesh m = surface_from_arrays(a, &r);
  m.validate();
  EXPECT_EQ(r.duplicate_simplices_dropped, 2u);
  EXPECT_EQ(r.dropped_inputs, (std::vector<Index>{20, 21}));
  EXPECT_EQ(r.duplicate_of, (std::vector<Index>{3, 7}));
  EXPECT_EQ(m.size<2>(), 20u);
}

TEST(SurfaceMesh, BadFacesAreErrorsNamingTheFace) {
  SurfaceArrays a = icosphere(0);
  a.faces[5] = {1, 2, 99};
  try {
    surface_from_arrays(a);
    FAIL() << "no error";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("simplex 5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
  a.faces[5] = {4, 4, 2};
  EXPECT_THROW(surface_from_arrays(a), MeshError);
  a = icosphere(0);
  a.vertices[3].y() = std::nan("");
  try {
    surface_from_arrays(a);
    FAIL() << "no error";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3"), std::string::npos) << e.what();
  }
  a = icosphere(0);
  a.markers = {1, 2};
  EXPECT_THROW(surface_from_arrays(a), MeshError);
}

TEST(SurfaceMesh, DefectsAreReported) {
  // Bow-tie: one non-manifold vertex; the two fans are one component (they share it).
  SurfaceMesh b = from(bowtie());
  ASSERT_EQ(b.nonmanifold_vertices().size(), 1u);
  EXPECT_EQ(b.nonmanifold_vertices()[0], VertexId(0));
  EXPECT_EQ(b.components(), 1u);

  // Three faces on one edge.
  SurfaceArrays fin;
  fin.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(5, 5, 5)};
  fin.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  SurfaceMesh f = from(fin);
  ASSERT_EQ(f.nonmanifold_facets().size(), 1u);
  EXPECT_EQ(f.vertices(f.nonmanifold_facets()[0]), (std::array<Index, 2>{0, 1}));
  EXPECT_FALSE(f.orientation().pseudo_manifold);
  ASSERT_EQ(f.isolated_vertices().size(), 1u);
  EXPECT_EQ(f.isolated_vertices()[0], VertexId(5));

  // Two separate spheres.
  SurfaceArrays two = icosphere(1);
  SurfaceArrays other = icosphere(1, 1.0, Vec3(5, 0, 0));
  const Index off = Index(two.vertices.size());
  two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (auto t : other.faces) two.faces.push_back({t[0] + off, t[1] + off, t[2] + off});
  std::vector<Index> comp;
  SurfaceMesh s = from(two);
  EXPECT_EQ(s.components(&comp), 2u);
  EXPECT_EQ(comp[0], 0u);
  EXPECT_EQ(comp[s.size<2>() - 1], 1u);
  EXPECT_EQ(s.euler_characteristic(), 4);
}

TEST(SurfaceMesh, OrientFixesFlippedFaces) {
  SurfaceArrays a = icosphere(2);
  const double volume = enclosed_volume(from(a));
  for (std::size_t i = 0; i < a.faces.size(); i += 3) std::swap(a.faces[i][0], a.faces[i][1]);
  SurfaceMesh m = from(a);
  OrientationReport before = m.orientation();
  EXPECT_GT(before.inconsistent_facets, 0u);
  EXPECT_TRUE(before.orientable);
  OrientationReport fixed = m.orient();
  m.validate();
  EXPECT_EQ(m.orientation().inconsistent_facets, 0u);
  // Face 0 was flipped and keeps its (flipped) orientation, so the whole sphere now points inward:
  // every face that was not flipped by us is flipped by orient().
  EXPECT_NEAR(enclosed_volume(m), -volume, 1e-12);
  const std::size_t flipped_by_us = (a.faces.size() + 2) / 3;
  EXPECT_EQ(fixed.flipped, a.faces.size() - flipped_by_us);
}

TEST(SurfaceMesh, KleinBottleLikeStripIsNotOrientable) {
  // A Moebius strip of 5 quads (10 triangles): the classic non-orientable surface.
  SurfaceArrays a;
  const int n = 5;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * 3.14159265358979 * i / n;
    a.vertices.emplace_back(std::cos(u) * 2, std::sin(u) * 2, -0.5);
    a.vertices.emplace_back(std::cos(u) * 2, std::sin(u) * 2, 0.5);
  }
  for (int i = 0; i < n; ++i) {
    Index b0 = 2 * i, t0 = 2 * i + 1;
    Index b1 = 2 * ((i + 1) % n), t1 = 2 * ((i + 1) % n) + 1;
    if (i == n - 1) std::swap(b1, t1);  // the half twist
    a.faces.push_back({b0, b1, t1});
    a.faces.push_back({b0, t1, t0});
  }
  SurfaceMesh m = from(a);
  EXPECT_FALSE(m.orientation().orientable);
  SurfaceMesh copy = m;
  OrientationReport r = m.orient();
  EXPECT_EQ(r.flipped, 0u);  // nothing is flipped in a non-orientable component
  EXPECT_EQ(to_arrays(m).faces, to_arrays(copy).faces);
}

TEST(SurfaceMesh, InsertAndRemoveKeepInvariants) {
  SurfaceMesh m = from(icosphere(1));
  const std::size_t v0 = m.size<0>(), e0 = m.size<1>(), f0 = m.size<2>();
  // Removing a vertex removes its star; its link ring stays.
  VertexId v(0);
  const std::size_t valence = m.up_count(v);
  m.remove(v);
  m.validate();
  EXPECT_EQ(m.size<0>(), v0 - 1);
  EXPECT_EQ(m.size<1>(), e0 - valence);
  EXPECT_EQ(m.size<2>(), f0 - valence);
  EXPECT_EQ(m.boundary_facets().size(), valence);
  EXPECT_FALSE(m.alive(v));
  // Fill the hole with a fan around a new vertex: back to a closed sphere.
  VertexId c = m.add_vertex(SurfaceVertex{Vec3(0, 0, 0)});
  auto hole = m.boundary_facets();
  for (EdgeId e : hole) {
    auto faces = m.up(e);
    const auto& t = m.vertices(faces[0]);
    // The new face runs along the edge opposite to its existing face.
    const auto& n = m.vertices(e);
    // If the existing face runs n0 -> n1, the new one runs n1 -> n0.
    bool forward = false;
    for (int i = 0; i < 3; ++i)
      if (t[i] == n[0]) forward = t[(i + 1) % 3] == n[1];
    m.insert<2>(forward ? std::array<Index, 3>{n[1], n[0], c.index} : std::array<Index, 3>{n[0], n[1], c.index});
    m.validate();
  }
  EXPECT_TRUE(m.boundary_facets().empty());
  EXPECT_EQ(m.euler_characteristic(), 2);
  EXPECT_EQ(m.orientation().inconsistent_facets, 0u);
  EXPECT_EQ(m.size<0>(), v0);
  // Inserting an existing face returns its handle and changes nothing.
  FaceId any = m.simplices<2>()[0];
  EXPECT_EQ(m.insert<2>(m.vertices(any)), any);
  EXPECT_EQ(m.size<2>(), f0);
  // Removing an edge removes its two faces only.
  EdgeId e = m.simplices<1>()[0];
  m.remove(e);
  m.validate();
  EXPECT_EQ(m.size<2>(), f0 - 2);
  EXPECT_EQ(m.boundary_facets().size(), 4u);
}

TEST(SurfaceMesh, LookupTraversalRingsStarLink) {
  SurfaceMesh m = from(icosphere(1));
  // Vertex 0 of the icosahedron has valence 5.
  VertexId v(0);
  EXPECT_EQ(m.neighbours(v).size(), 5u);
  EXPECT_EQ(m.k_ring(v, 1).size(), 5u);
  // 2-ring: the 5 neighbours plus the next ring.
  std::vector<VertexId> r2 = m.k_ring(v, 2);
  std::set<Index> distinct;
  for (VertexId w : r2) distinct.insert(w.index);
  EXPECT_EQ(distinct.size(), r2.size());
  EXPECT_EQ(distinct.count(0), 0u);
  EXPECT_GT(r2.size(), 5u);
  SimplicialComplex<2, SurfaceColors>::VisitMarks marks;
  EXPECT_EQ(m.k_ring(v, 2, &marks).size(), r2.size());
  EXPECT_EQ(m.k_ring(v, 2, &marks).size(), r2.size());

  SimplexSet<2> st = m.star(v);
  EXPECT_EQ(st.level[0].size(), 1u);
  EXPECT_EQ(st.level[1].size(), 5u);
  EXPECT_EQ(st.level[2].size(), 5u);
  SimplexSet<2> lk = m.link(v);
  EXPECT_EQ(lk.level[0].size(), 5u);  // the ring of neighbours
  EXPECT_EQ(lk.level[1].size(), 5u);  // the edges opposite v
  EXPECT_TRUE(lk.level[2].empty());

  FaceId f = m.simplices<2>()[10];
  SimplexSet<2> cl = m.closure(f);
  EXPECT_EQ(cl.level[0].size(), 3u);
  EXPECT_EQ(cl.level[1].size(), 3u);
  EXPECT_EQ(cl.level[2].size(), 1u);
  // find() accepts the names in any order.
  auto n = m.vertices(f);
  EXPECT_EQ(m.find<2>({n[2], n[0], n[1]}), f);
  EXPECT_EQ(m.find<2>({n[1], n[0], n[2]}), f);
  EXPECT_EQ(m.adjacent(f).size(), 3u);
  EXPECT_FALSE(m.find<1>({0, 40}).valid());
  // down(): facet i is opposite stored vertex i.
  for (int i = 0; i < 3; ++i) {
    const auto& e = m.vertices(m.down(f, i));
    EXPECT_TRUE(std::find(e.begin(), e.end(), n[i]) == e.end());
  }
}

TEST(SurfaceMesh, FlipReversesWindingAndKeepsLists) {
  SurfaceMesh m = from(icosphere(1));
  FaceId f = m.simplices<2>()[4];
  const auto before = m.vertices(f);
  const int parity = m.parity(f);
  m.flip(f);
  m.validate();
  EXPECT_EQ(m.parity(f), -parity);
  EXPECT_EQ(m.orientation().inconsistent_facets, 3u);
  m.flip(f);
  m.validate();
  EXPECT_EQ(m.vertices(f), before);
}

TEST(TetMesh, CubeOfSixTetsSameApi) {
  // The unit cube split into six positively oriented tetrahedra around the diagonal 0-7.
  TetArrays a;
  for (int i = 0; i < 8; ++i) a.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  a.cells = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (int i = 0; i < 6; ++i) a.cell_markers.push_back(10 + i);
  a.faces = {{0, 1, 3}};
  a.face_markers = {42};
  TetMesh m = tet_from_arrays(a);
  m.validate();
  EXPECT_EQ(m.size<3>(), 6u);
  EXPECT_EQ(m.size<0>(), 8u);
  EXPECT_EQ(m.euler_characteristic(), 1);  // a ball
  EXPECT_EQ(m.boundary_facets().size(), 12u);
  EXPECT_TRUE(m.nonmanifold_facets().empty());
  EXPECT_TRUE(m.nonmanifold_vertices().empty());
  double total = 0;
  m.for_each<3>([&](CellId c) {
    EXPECT_GT(signed_volume(m, c), 0.0);
    total += signed_volume(m, c);
  });
  EXPECT_NEAR(total, 1.0, 1e-12);
  OrientationReport o = m.orientation();
  EXPECT_TRUE(o.orientable);
  EXPECT_EQ(o.inconsistent_facets, 0u);
  EXPECT_EQ(m.up_count(m.find<1>({0, 7})), 6u);
  TetArrays b = to_arrays(m);
  EXPECT_EQ(b.cells, a.cells);
  EXPECT_EQ(b.cell_markers, a.cell_markers);
  EXPECT_EQ(b.faces, a.faces);
  EXPECT_EQ(b.face_markers, a.face_markers);
  // Flip one: inconsistent with its neighbours; orient() repairs it.
  m.flip(CellId(2));
  m.validate();
  EXPECT_EQ(m.orientation().inconsistent_facets, 2u);
  EXPECT_LT(signed_volume(m, CellId(2)), 0.0);
  EXPECT_EQ(m.orient().flipped, 1u);
  EXPECT_GT(signed_volume(m, CellId(2)), 0.0);
  // Removing the diagonal edge removes every cell (they all contain it).
  m.remove(m.find<1>({0, 7}));
  m.validate();
  EXPECT_EQ(m.size<3>(), 0u);
  EXPECT_EQ(m.size<2>(), 12u);  // the boundary triangles stay
  a.faces = {{0, 1, 6}};
  EXPECT_THROW(tet_from_arrays(a), MeshError);
}

TEST(TetMesh, BuildNumbersSimplicesInNameOrderOnAnyThreadCount) {
  // A 16^3 grid of cubes of six tets (4,913 vertices: the buckets of build's grouping span several
  // chunks of its parallel loops), every 97th tet given again later with its corners rotated (a
  // duplicate to drop). Whatever the thread count, build keeps the first of each tet in input order and
  // numbers faces and edges in the lexicographic order of their sorted names, as a std::set of them does.
  TetArrays a = gamer::test::tet_grid(16);
  const std::size_t unique_cells = a.cells.size();
  std::vector<Index> dropped, duplicate_of;
  for (std::size_t c = 0; c < unique_cells; c += 97) {
    const Tetrahedron& t = a.cells[c];
    dropped.push_back(Index(a.cells.size()));
    duplicate_of.push_back(Index(c));
    a.cells.push_back({t[1], t[2], t[0], t[3]});
  }
  std::set<std::array<Index, 3>> faces;
  std::set<std::array<Index, 2>> edges;
  for (std::size_t c = 0; c < unique_cells; ++c) {
    Tetrahedron s = a.cells[c];
    std::sort(s.begin(), s.end());
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        edges.insert({s[i], s[j]});
        for (int k = j + 1; k < 4; ++k) faces.insert({s[i], s[j], s[k]});
      }
  }
  const int threads = omp_get_max_threads();
  for (int t : {1, 2}) {
    SCOPED_TRACE(std::to_string(t) + " threads");
    omp_set_num_threads(t);
    BuildReport report;
    TetMesh m = tet_from_arrays(a, &report);
    m.validate();
    EXPECT_EQ(report.dropped_inputs, dropped);
    EXPECT_EQ(report.duplicate_of, duplicate_of);
    ASSERT_EQ(m.size<3>(), unique_cells);
    for (std::size_t c = 0; c < unique_cells; ++c) ASSERT_EQ(m.vertices(CellId(Index(c))), a.cells[c]) << c;
    ASSERT_EQ(m.size<2>(), faces.size());
    Index f = 0;
    for (const auto& names : faces) ASSERT_EQ(m.vertices(FaceId(f++)), names);
    ASSERT_EQ(m.size<1>(), edges.size());
    Index e = 0;
    for (const auto& names : edges) ASSERT_EQ(m.vertices(EdgeId(e++)), names);
  }
  omp_set_num_threads(threads);
}
