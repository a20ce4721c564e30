// Tetrahedralization of nested domains: volumes, markers, holes, pre-flight errors, crash isolation.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "gamer/error.h"
#include "gamer/tetrahedralization/region_point.h"
#include "gamer/tetrahedralization/tetrahedralize.h"
#include "tet_test_meshes.h"

using namespace gamer;
using gamer::test::box_surface;
using gamer::test::make_domain;
using gamer::test::sphere_surface;
using gamer::test::surface_volume;
using gamer::test::tet_volume;

namespace {

std::map<int, double> region_volumes(const TetArrays& m) {
  std::map<int, double> v;
  for (std::size_t c = 0; c < m.cells.size(); ++c) v[m.cell_markers[c]] += tet_volume(m, c);
  return v;
}

using CoordTri = std::array<std::array<double, 3>, 3>;
CoordTri coord_tri(const std::vector<Vec3>& V, const Triangle& t) {
  CoordTri r;
  for (int k = 0; k < 3; ++k) r[k] = {V[t[k]].x(), V[t[k]].y(), V[t[k]].z()};
  std::sort(r.begin(), r.end());
  return r;
}

// Marked faces of the result as (coordinate triangle -> marker).
std::map<CoordTri, int> marked_faces(const TetArrays& m) {
  std::map<CoordTri, int> r;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (m.face_markers[f] != kUnmarked) r[coord_tri(m.vertices, m.faces[f])] = m.face_markers[f];
  return r;
}
std::map<CoordTri, int> marked_faces(const std::vector<Domain>& ds) {
  std::map<CoordTri, int> r;
  for (const auto& d : ds)
    for (std::size_t f = 0; f < d.surface.faces.size(); ++f)
      if (d.surface.markers[f] != kUnmarked) r[coord_tri(d.surface.vertices, d.surface.faces[f])] = d.surface.markers[f];
  return r;
}

void expect_valid(const TetArrays& m) {
  ASSERT_EQ(m.cell_markers.size(), m.cells.size());
  ASSERT_EQ(m.face_markers.size(), m.faces.size());
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    for (Index v : m.cells[c]) ASSERT_LT(v, m.vertices.size());
    ASSERT_GT(tet_volume(m, c), 0.0) << "cell " << c << " not positively oriented";
  }
  for (const auto& f : m.faces)
    for (Index v : f) ASSERT_LT(v, m.vertices.size());
}

}  // namespace

TEST(Tetrahedralize, CubeVolumeAndMarkers) {
  std::vector<Domain> ds{make_domain(box_surface({0, 0, 0}, {2, 1, 3}, 7), 5)};
  ds[0].surface.markers[0] = kUnmarked;  // one unmarked face
  const TetResult r = tetrahedralize(ds);
  expect_valid(r.mesh);
  double total = 0;
  for (std::size_t c = 0; c < r.mesh.cells.size(); ++c) total += tet_volume(r.mesh, c);
  EXPECT_NEAR(total, 6.0, 6.0 * 1e-9);
  for (int m : r.mesh.cell_markers) EXPECT_EQ(m, 5);
  EXPECT_EQ(marked_faces(r.mesh), marked_faces(ds));
  EXPECT_EQ(r.stats.num_regions, 1u);
  EXPECT_EQ(r.stats.num_cells, r.mesh.cells.size());
  EXPECT_NE(r.stats.switches.find("q1.3/10"), std::string::npos);
  EXPECT_NE(r.stats.switches.find('Y'), std::string::npos);
  // The input vertices come first, unchanged.
  for (std::size_t v = 0; v < 8; ++v) EXPECT_EQ(r.mesh.vertices[v], ds[0].surface.vertices[v]);
}

TEST(Tetrahedralize, NestedSphereInCubePerRegionVolume) {
  std::vector<Domain> ds{make_domain(box_surface({-2, -2, -2}, {2, 2, 2}, 10), 1),
                         make_domain(sphere_surface({0.1, 0, 0}, 1.0, 2, 20), 2)};
  const double vs = surface_volume(ds[1].surface);
  const TetResult r = tetrahedralize(ds);
  expect_valid(r.mesh);
  const auto vol = region_volumes(r.mesh);
  ASSERT_EQ(vol.size(), 2u);
  EXPECT_NEAR(vol.at(2), vs, vs * 1e-9);
  EXPECT_NEAR(vol.at(1), 64.0 - vs, 64.0 * 1e-9);
  EXPECT_EQ(marked_faces(r.mesh), marked_faces(ds));  // interface faces keep their markers
  // The region point of the box is outside the sphere.
  ASSERT_EQ(r.stats.region_points.size(), 2u);
  EXPECT_FALSE(point_inside(ds[1].surface, r.stats.region_points[0]));
}

TEST(Tetrahedralize, ThreeLevelsOfNesting) {
  std::vector<Domain> ds{make_domain(sphere_surface({0, 0, 0}, 0.5, 1, 3), 3),
                         make_domain(box_surface({-3, -3, -3}, {3, 3, 3}, 1), 1),
                         make_domain(sphere_surface({0, 0, 0}, 1.5, 2, 2), 2)};
  const double v3 = surface_volume(ds[0].surface), v2 = surface_volume(ds[2].surface);
  const TetResult r = tetrahedralize(ds);
  expect_valid(r.mesh);
  const auto vol = region_volumes(r.mesh);
  EXPECT_NEAR(vol.at(3), v3, v3 * 1e-9);
  EXPECT_NEAR(vol.at(2), v2 - v3, v2 * 1e-9);
  EXPECT_NEAR(vol.at(1), 216.0 - v2, 216.0 * 1e-9);
  EXPECT_EQ(vol.count(0), 0u);
}

TEST(Tetrahedralize, HoleGetsNoTets) {
  std::vector<Domain> ds{make_domain(box_surface({-2, -2, -2}, {2, 2, 2}, 10), 1),
                         make_domain(sphere_surface({0, 0, 0}, 1.0, 2, 20), 0, /*hole=*/true)};
  const double vs = surface_volume(ds[1].surface);
  const TetResult r = tetrahedralize(ds);
  expect_valid(r.mesh);
  double total = 0;
  for (std::size_t c = 0; c < r.mesh.cells.size(); ++c) {
    total += tet_volume(r.mesh, c);
    const auto& t = r.mesh.cells[c];
    const Vec3 centroid = (r.mesh.vertices[t[0]] + r.mesh.vertices[t[1]] + r.mesh.vertices[t[2]] +
                           r.mesh.vertices[t[3]]) / 4.0;
    ASSERT_FALSE(point_inside(ds[1].surface, centroid)) << "cell " << c << " inside the hole";
    EXPECT_EQ(r.mesh.cell_markers[c], 1);
  }
  EXPECT_NEAR(total, 64.0 - vs, 64.0 * 1e-9);
  EXPECT_EQ(r.stats.num_holes, 1u);
  EXPECT_EQ(marked_faces(r.mesh), marked_faces(ds));
}

TEST(Tetrahedralize, ThinShellRegionPoint) {
  // Domain 0 is a sphere with a nested sphere 1% smaller: its region is a thin shell, where the centre
  // (or "centroid minus normal" on a coarse mesh) is wrong.
  std::vector<Domain> ds{make_domain(sphere_surface({0, 0, 0}, 1.0, 2, 1), 1),
                         make_domain(sphere_surface({0, 0, 0}, 0.99, 2, 2), 2)};
  const auto pts = find_region_points(ds);
  ASSERT_EQ(pts[0].size(), 1u);
  EXPECT_TRUE(point_inside(ds[0].surface, pts[0][0]));
  EXPECT_FALSE(point_inside(ds[1].surface, pts[0][0]));
  EXPECT_TRUE(point_inside(ds[1].surface, pts[1][0]));
  const TetResult r = tetrahedralize(ds);
  const auto vol = region_volumes(r.mesh);
  const double v0 = surface_volume(ds[0].surface), v1 = surface_volume(ds[1].surface);
  EXPECT_NEAR(vol.at(1), v0 - v1, v0 * 1e-9);
  EXPECT_NEAR(vol.at(2), v1, v1 * 1e-9);
}

TEST(Tetrahedralize, NonConvexDomainTwoComponents) {
  // One domain made of two disjoint boxes (two components): both get tets with its marker. A box with
  // a clockwise (inverted) winding works too.
  SurfaceArrays a = box_surface({0, 0, 0}, {1, 1, 1}, 3), b = box_surface({2, 0, 0}, {3, 2, 1}, 4);
  for (auto& f : b.faces) std::swap(f[1], f[2]);
  SurfaceArrays s = a;
  for (auto& v : b.vertices) s.vertices.push_back(v);
  for (auto f : b.faces) {
    for (auto& i : f) i += 8;
    s.faces.push_back(f);
  }
  s.markers.insert(s.markers.end(), b.markers.begin(), b.markers.end());
  std::vector<Domain> ds{make_domain(s, 9)};
  const TetResult r = tetrahedralize(ds);
  const auto vol = region_volumes(r.mesh);
  ASSERT_EQ(vol.size(), 1u);
  EXPECT_NEAR(vol.at(9), 3.0, 3e-9);
  EXPECT_EQ(r.stats.region_points.size(), 2u);
}

TEST(Tetrahedralize, GivenRegionPointAndOutsideError) {
  std::vector<Domain> ds{make_domain(box_surface({0, 0, 0}, {1, 1, 1}), 1)};
  ds[0].region_point = Vec3(0.5, 0.5, 0.5);
  EXPECT_EQ(tetrahedralize(ds).stats.region_points.at(0), Vec3(0.5, 0.5, 0.5));
  ds[0].region_point = Vec3(1.5, 0.5, 0.5);
  try {
    tetrahedralize(ds);
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("region point"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("domain 0"), std::string::npos) << e.what();
  }
}

TEST(Tetrahedralize, VolumeConstraints) {
  std::vector<Domain> ds{make_domain(box_surface({-2, -2, -2}, {2, 2, 2}, 10), 1),
                         make_domain(box_surface({-1, -1, -1}, {1, 1, 1}, 20), 2)};
  ds[1].max_volume = 0.01;
  TetOptions opt;
  opt.max_volume = 0.5;
  opt.keep_input_surface = false;  // with Y, TetGen rejects interior points that encroach the 2-triangle sides
  const TetResult r = tetrahedralize(ds, opt);
  std::size_t inner = 0;
  for (std::size_t c = 0; c < r.mesh.cells.size(); ++c) {
    const double v = tet_volume(r.mesh, c);
    EXPECT_LE(v, r.mesh.cell_markers[c] == 2 ? 0.01 * (1 + 1e-9) : 0.5 * (1 + 1e-9));
    inner += r.mesh.cell_markers[c] == 2;
  }
  EXPECT_GE(inner, 800u);  // 8 / 0.01
  EXPECT_NE(r.stats.switches.find("Aaa0.5"), std::string::npos);
  const auto vol = region_volumes(r.mesh);
  EXPECT_NEAR(vol.at(2), 8.0, 8e-9);
  EXPECT_NEAR(vol.at(1), 56.0, 56e-9);
}

TEST(Tetrahedralize, SecondOrderEdgeNodesAtMidpoints) {
  std::vector<Domain> ds{make_domain(box_surface({0, 0, 0}, {1, 1, 1}), 1)};
  TetOptions opt;
  opt.second_order = true;
  const TetResult r = tetrahedralize(ds, opt);
  ASSERT_EQ(r.edge_nodes.size(), r.mesh.cells.size());
  const int edges[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};
  for (std::size_t c = 0; c < r.mesh.cells.size(); ++c)
    for (int e = 0; e < 6; ++e) {
      const Vec3 mid = 0.5 * (r.mesh.vertices[r.mesh.cells[c][edges[e][0]]] + r.mesh.vertices[r.mesh.cells[c][edges[e][1]]]);
      EXPECT_LT((r.mesh.vertices[r.edge_nodes[c][e]] - mid).norm(), 1e-12);
    }
}

TEST(Tetrahedralize, InProcessMatchesIsolated) {
  std::vector<Domain> ds{make_domain(box_surface({-2, -2, -2}, {2, 2, 2}, 10), 1),
                         make_domain(sphere_surface({0, 0, 0}, 1.0, 1, 20), 2)};
  TetOptions opt;
  const TetResult a = tetrahedralize(ds, opt);
  opt.isolate = false;
  const TetResult b = tetrahedralize(ds, opt);
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mesh.cells, b.mesh.cells);
  EXPECT_EQ(a.mesh.cell_markers, b.mesh.cell_markers);
  EXPECT_EQ(a.mesh.faces, b.mesh.faces);
  EXPECT_EQ(a.mesh.face_markers, b.mesh.face_markers);
  EXPECT_GT(a.stats.child_max_rss_kb, 0);
}

TEST(Tetrahedralize, LogAndProgress) {
  std::vector<Domain> ds{make_domain(box_surface({0, 0, 0}, {1, 1, 1}), 1)};
  TetOptions opt;
  opt.quiet = false;
  std::vector<double> fractions;
  std::set<std::string> labels;
  const TetResult r = tetrahedralize(ds, opt, [&](double f, const std::string& what) {
    fractions.push_back(f);
    labels.insert(what);
    return true;
  });
  EXPECT_NE(r.stats.log.find("Delaunizing"), std::string::npos);
  ASSERT_GE(fractions.size(), 3u);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_EQ(fractions.back(), 1.0);
}

TEST(Tetrahedralize, CruTTubuleInsideBox) {
  const char* env = std::getenv("GAMER_DATA_DIR");
  SurfaceArrays cru = gamer::test::read_obj_triangles(std::string(env ? env : GAMER_DATA_DIR) +
                                                      "/cell_meshes/cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj");
  ASSERT_EQ(cru.vertices.size(), 23031u);
  ASSERT_EQ(cru.faces.size(), 46070u);
  cru.markers.assign(cru.faces.size(), 3);
  Vec3 lo = cru.vertices[0], hi = lo;
  for (const auto& v : cru.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 pad = 0.1 * (hi - lo);
  std::vector<Domain> ds{make_domain(box_surface(lo - pad, hi + pad, 1), 1), make_domain(cru, 2)};
  TetOptions opt;
  opt.quality = false;  // the CDT alone keeps this test fast; quality runs are in the benchmark
  const TetResult r = tetrahedralize(ds, opt);
  expect_valid(r.mesh);
  const auto vol = region_volumes(r.mesh);
  const Vec3 size = (hi - lo) + 2 * pad;
  const double vbox = size.x() * size.y() * size.z();
  // Volume of the CRU region: the parity-inside volume of its four components (none nested).
  const double vcru = std::fabs(surface_volume(cru));
  EXPECT_NEAR(vcru, 2.646e7, 0.001e7);
  EXPECT_NEAR(vol.at(2), vcru, vcru * 1e-9);
  EXPECT_NEAR(vol.at(1) + vol.at(2), vbox, vbox * 1e-9);
  EXPECT_EQ(marked_faces(r.mesh), marked_faces(ds));
}

// ----------------------------------------------------------------------------------------------------
// Pre-flight errors name the faces.

namespace {
std::string error_of(const std::vector<Domain>& ds, TetOptions opt = {}) {
  try {
    tetrahedralize(ds, opt);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TetrahedralizeErrors, NotClosed) {
  SurfaceArrays s = box_surface({0, 0, 0}, {1, 1, 1});
  s.faces.pop_back();
  s.markers.pop_back();
  const std::string msg = error_of({make_domain(s, 1)});
  EXPECT_NE(msg.find("domain 0 is not closed"), std::string::npos) << msg;
  EXPECT_NE(msg.find("of face 1"), std::string::npos) << msg;  // a neighbour of the removed face 11
}

TEST(TetrahedralizeErrors, NonManifoldEdge) {
  // Two closed tetrahedron surfaces sharing the edge (0, 1): four faces at that edge.
  SurfaceArrays s;
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 0.3, 1}, {0.5, -1, 0}, {0.5, -0.3, -1}};
  s.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 1, 4}, {0, 5, 1}, {1, 5, 4}, {4, 5, 0}};
  s.markers.assign(8, 1);
  const std::string msg = error_of({make_domain(s, 1)});
  EXPECT_NE(msg.find("not manifold"), std::string::npos) << msg;
  EXPECT_NE(msg.find("edge (0, 1)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("faces 0, 1, 4, 5"), std::string::npos) << msg;
}

TEST(TetrahedralizeErrors, InconsistentOrientation) {
  SurfaceArrays s = box_surface({0, 0, 0}, {1, 1, 1});
  std::swap(s.faces[4][1], s.faces[4][2]);
  const std::string msg = error_of({make_domain(s, 1)});
  EXPECT_NE(msg.find("domain 0 is not consistently oriented"), std::string::npos) << msg;
  EXPECT_NE(msg.find("4 and"), std::string::npos) << msg;
  // A shared interface face may be oriented either way in the two domains.
  SurfaceArrays a = box_surface({0, 0, 0}, {1, 1, 1}), b = box_surface({1, 0, 0}, {2, 1, 1});
  const auto r = tetrahedralize({make_domain(a, 1), make_domain(b, 2)});
  const auto vol = region_volumes(r.mesh);
  EXPECT_NEAR(vol.at(1), 1.0, 1e-9);
  EXPECT_NEAR(vol.at(2), 1.0, 1e-9);
}

TEST(TetrahedralizeErrors, SelfIntersectingNamesFaces) {
  // Two overlapping boxes in one surface: closed and manifold, but self-intersecting.
  SurfaceArrays a = box_surface({0, 0, 0}, {2, 2, 2}), b = box_surface({1, 1, 1}, {3, 3, 3});
  for (auto& v : b.vertices) a.vertices.push_back(v);
  for (auto f : b.faces) {
    for (auto& i : f) i += 8;
    a.faces.push_back(f);
  }
  a.markers.assign(a.faces.size(), 1);
  const std::string msg = error_of({make_domain(a, 1)});
  EXPECT_NE(msg.find("domain 0 is self-intersecting: faces "), std::string::npos) << msg;
}

TEST(TetrahedralizeErrors, ClosedSurfaceOfZeroVolumeSaysSo) {
  // A box squashed flat (a Blender object scaled to 0 along z): closed by its indices, no volume.
  SurfaceArrays flat = box_surface({0, 0, 0}, {2, 1, 1});
  for (auto& v : flat.vertices) v.z() = 0;
  EXPECT_EQ(error_of({make_domain(flat, 1)}),
            "domain 0 encloses no volume: its surface is closed but flat or collapsed (bounding box 2 x 1 x 0), "
            "so there is nothing to fill with tetrahedra; check its vertices (in Blender, an object scaled to 0 "
            "along an axis: see its Scale)");
  // Tilted, the flat box is no longer axis-aligned; as the second of two components it is named.
  SurfaceArrays two = box_surface({5, 5, 5}, {6, 6, 6});
  const Index offset = Index(two.vertices.size());
  for (const auto& v : flat.vertices) two.vertices.push_back(Vec3(v.x(), v.y() + v.x(), v.y()) * 0.3);
  for (auto f : flat.faces) {
    for (auto& i : f) i += offset;
    two.faces.push_back(f);
  }
  two.markers.assign(two.faces.size(), 1);
  const std::string msg = error_of({make_domain(two, 1)});
  EXPECT_NE(msg.find("domain 0 (its component 1) encloses no volume"), std::string::npos) << msg;
  // Two cubes of opposite winding cancel in the total signed volume, yet each encloses one.
  SurfaceArrays pair = box_surface({0, 0, 0}, {1, 1, 1}), inverted = box_surface({3, 0, 0}, {4, 1, 1});
  const Index n = Index(pair.vertices.size());
  for (const auto& v : inverted.vertices) pair.vertices.push_back(v);
  for (auto f : inverted.faces) pair.faces.push_back({f[0] + n, f[2] + n, f[1] + n});
  pair.markers.assign(pair.faces.size(), 1);
  EXPECT_EQ(error_of({make_domain(pair, 1)}).find("encloses no volume"), std::string::npos);
}

TEST(TetrahedralizeErrors, CrossingDomains) {
  const std::string msg = error_of({make_domain(box_surface({0, 0, 0}, {2, 2, 2}), 1),
                                    make_domain(sphere_surface({2, 1, 1}, 0.5, 1), 2)});
  EXPECT_NE(msg.find("the surfaces of domains 0 and 1 cross"), std::string::npos) << msg;
  EXPECT_NE(msg.find("of domain 1"), std::string::npos) << msg;
  // The same check runs before TetGen when not isolated (and while the child runs when isolated).
  TetOptions opt;
  opt.isolate = false;
  const std::string msg2 = error_of({make_domain(box_surface({0, 0, 0}, {2, 2, 2}), 1),
                                     make_domain(sphere_surface({2, 1, 1}, 0.5, 1), 2)}, opt);
  EXPECT_EQ(msg2, msg);
}

TEST(TetrahedralizeErrors, DuplicateFaces) {
  SurfaceArrays s = box_surface({0, 0, 0}, {1, 1, 1});
  s.faces.push_back({s.faces[3][1], s.faces[3][2], s.faces[3][0]});
  s.markers.push_back(1);
  const std::string msg = error_of({make_domain(s, 1)});
  EXPECT_NE(msg.find("faces 3 and 12 are duplicates"), std::string::npos) << msg;
}

TEST(TetrahedralizeErrors, NearlyCoincidentFacets) {
  // The inner box's top face lies 1e-11 below the outer box's top face.
  const std::string msg = error_of({make_domain(box_surface({0, 0, 0}, {2, 2, 2}), 1),
                                    make_domain(box_surface({0.5, 0.5, 0.5}, {1.5, 1.5, 2.0 - 1e-11}), 2)});
  EXPECT_NE(msg.find("nearly touch"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face"), std::string::npos) << msg;
}

TEST(TetrahedralizeErrors, DegenerateAndBadIndices) {
  SurfaceArrays s = box_surface({0, 0, 0}, {1, 1, 1});
  s.faces[2][1] = 99;
  EXPECT_NE(error_of({make_domain(s, 1)}).find("face 2 refers to vertex 99"), std::string::npos);
  s = box_surface({0, 0, 0}, {1, 1, 1});
  s.markers.pop_back();
  EXPECT_NE(error_of({make_domain(s, 1)}).find("11 face markers for 12 faces"), std::string::npos);
  EXPECT_NE(error_of({}).find("no domains"), std::string::npos);
  std::vector<Domain> ds{make_domain(box_surface({0, 0, 0}, {1, 1, 1}), 1)};
  ds[0].max_volume = -1.0;
  EXPECT_NE(error_of(ds).find("domain 0: max_volume must be > 0"), std::string::npos);
  EXPECT_NE(error_of({make_domain(SurfaceArrays{}, 1)}).find("domain 0 has no faces"), std::string::npos);
  EXPECT_THROW(find_region_points({make_domain(SurfaceArrays{}, 1)}), MeshError);
}

TEST(TetrahedralizeErrors, InputThatCrashesTetGen) {
  // With our checks off, two crossing boxes make Debian's TetGen 1.5.0 segfault (it does not throw 3).
  // The crash stays in the child; the caller gets a MeshError and can go on.
  SurfaceArrays a = box_surface({0, 0, 0}, {2, 2, 2}), b = box_surface({1, 1, 1}, {3, 3, 3});
  TetOptions opt;
  opt.check_input = false;
  std::vector<Domain> ds{make_domain(a, 1), make_domain(b, 2)};
  ds[0].region_point = Vec3(0.5, 0.5, 0.5);
  ds[1].region_point = Vec3(2.5, 2.5, 2.5);
  const std::string msg = error_of(ds, opt);
  EXPECT_TRUE(msg.find("TetGen crashed") != std::string::npos ||
              msg.find("TetGen detected a self-intersection") != std::string::npos) << msg;
  // With the checks on, the same input is refused before TetGen runs.
  opt.check_input = true;
  EXPECT_NE(error_of(ds, opt).find("the surfaces of domains 0 and 1 cross"), std::string::npos);
  EXPECT_GT(tetrahedralize({make_domain(a, 1)}).mesh.cells.size(), 0u);
}

TEST(TetrahedralizeErrors, TetGenErrorCodesAndEmptyResult) {
  EXPECT_NE(tetgen_error_message(1).find("out of memory"), std::string::npos);
  EXPECT_NE(tetgen_error_message(3).find("self-intersection"), std::string::npos);
  EXPECT_NE(tetgen_error_message(4).find("small input feature"), std::string::npos);
  EXPECT_NE(tetgen_error_message(5).find("two very close input facets"), std::string::npos);
  EXPECT_NE(tetgen_error_message(10).find("input error"), std::string::npos);
  EXPECT_NE(tetgen_error_message(77).find("77"), std::string::npos);
  // An open box (checks off) gives TetGen nothing to keep: an error, not an empty mesh.
  SurfaceArrays s = box_surface({0, 0, 0}, {1, 1, 1});
  s.faces.pop_back();
  s.markers.pop_back();
  std::vector<Domain> ds{make_domain(s, 1)};
  ds[0].region_point = Vec3(0.5, 0.5, 0.5);
  TetOptions opt;
  opt.check_input = false;
  EXPECT_NE(error_of(ds, opt).find("TetGen produced no tetrahedra"), std::string::npos);
}

// ----------------------------------------------------------------------------------------------------
// Crash isolation: the caller survives and gets a clear error; the next run works.

class TetCrash : public ::testing::Test {
 protected:
  void TearDown() override { gamer::testing::set_tetgen_child_fault(gamer::testing::ChildFault::none); }
  std::vector<Domain> cube{make_domain(box_surface({0, 0, 0}, {1, 1, 1}), 1)};
  std::string fail_with(gamer::testing::ChildFault fault, TetOptions opt = {}) {
    gamer::testing::set_tetgen_child_fault(fault);
    std::string msg = error_of(cube, opt);
    gamer::testing::set_tetgen_child_fault(gamer::testing::ChildFault::none);
    EXPECT_GT(tetrahedralize(cube).mesh.cells.size(), 0u);  // the caller is alive and TetGen works again
    return msg;
  }
};

TEST_F(TetCrash, Abort) {
  const std::string msg = fail_with(gamer::testing::ChildFault::abort);
  EXPECT_NE(msg.find("TetGen crashed (signal 6"), std::string::npos) << msg;
}
TEST_F(TetCrash, Segfault) {
  const std::string msg = fail_with(gamer::testing::ChildFault::segfault);
  EXPECT_NE(msg.find("TetGen crashed (signal 11"), std::string::npos) << msg;
}
TEST_F(TetCrash, ExitWithoutResult) {
  const std::string msg = fail_with(gamer::testing::ChildFault::exit_nonzero);
  EXPECT_NE(msg.find("exit status 7"), std::string::npos) << msg;
}
TEST_F(TetCrash, OutOfMemory) {
  const std::string msg = fail_with(gamer::testing::ChildFault::out_of_memory);
  EXPECT_NE(msg.find("out of memory"), std::string::npos) << msg;
}
TEST_F(TetCrash, TetGenThrowsInt) {
  const std::string msg = fail_with(gamer::testing::ChildFault::throw_int);
  EXPECT_NE(msg.find("internal error (error 2)"), std::string::npos) << msg;
}
TEST_F(TetCrash, HangIsKilledByTimeLimit) {
  TetOptions opt;
  opt.time_limit = 0.3;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = fail_with(gamer::testing::ChildFault::hang, opt);
  EXPECT_NE(msg.find("time limit of 0.3 s"), std::string::npos) << msg;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}
TEST_F(TetCrash, CancelKillsChild) {
  gamer::testing::set_tetgen_child_fault(gamer::testing::ChildFault::hang);
  int calls = 0;
  EXPECT_THROW(tetrahedralize(cube, {}, [&](double f, const std::string&) { return f < 0.1 || ++calls < 3; }),
               Cancelled);
}
TEST_F(TetCrash, RealMemoryLimit) {
  // A real allocation failure inside TetGen: 64 MB of address space is too little for this input.
  std::vector<Domain> ds{make_domain(box_surface({0, 0, 0}, {1, 1, 1}), 1)};
  TetOptions opt;
  opt.max_volume = 1e-7;  // about 1e7 tets: far more than 64 MB
  opt.keep_input_surface = false;
  opt.memory_limit = std::size_t(64) << 20;
  const std::string msg = error_of(ds, opt);
  EXPECT_TRUE(msg.find("out of memory") != std::string::npos || msg.find("crashed") != std::string::npos) << msg;
}

// Options are checked before anything is built, against the one table of bounds, with the value in the message.
namespace {
std::string option_error(void (*set)(TetOptions&)) {
  TetOptions opt;
  set(opt);
  SurfaceArrays open = box_surface({0, 0, 0}, {1, 1, 1});
  open.faces.pop_back();  // a surface the checks after the options would refuse
  open.markers.pop_back();
  try {
    tetrahedralize({make_domain(open, 1)}, opt);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TetrahedralizeOptions, BadValuesAreInvalidArgumentsNamingOptionAndValue) {
  EXPECT_EQ(option_error([](TetOptions& o) { o.min_dihedral_angle = 80; }),
            "tetrahedralize: min_dihedral_angle must be in [0, 70.5] degrees, got 80");
  EXPECT_EQ(option_error([](TetOptions& o) { o.optimization_level = 11; }),
            "tetrahedralize: optimization_level must be in [0, 10], got 11");
  EXPECT_EQ(option_error([](TetOptions& o) { o.optimization_max_dihedral = 80; }),
            "tetrahedralize: optimization_max_dihedral must be in [90, 180] degrees, got 80");
  EXPECT_EQ(option_error([](TetOptions& o) { o.max_radius_edge_ratio = -1; }),
            "tetrahedralize: max_radius_edge_ratio must be a number >= 0, got -1");
  EXPECT_EQ(option_error([](TetOptions& o) { o.max_volume = 0.0; }), "tetrahedralize: max_volume must be > 0, got 0");
  EXPECT_EQ(option_error([](TetOptions& o) { o.epsilon = -1e-8; }), "tetrahedralize: epsilon must be > 0, got -1e-08");
  EXPECT_EQ(option_error([](TetOptions& o) { o.size_field = SizeField{std::nullopt, 0.9, std::nullopt}; }),
            "tetrahedralize: size_field.gradation must be a number >= 1, got 0.9");
  EXPECT_EQ(option_error([](TetOptions& o) { o.size_field = SizeField{2.0, 1.2, 1.0}; }),
            "tetrahedralize: size_field.max_size (1) must be >= size_field.surface_size (2)");
  EXPECT_EQ(option_error([](TetOptions& o) {
              o.size_field = SizeField{};
              o.quality = false;
            }),
            "tetrahedralize: size_field needs quality=True (TetGen refines to the sizes only with q)");
  // The limits of the table are allowed.
  TetOptions edge;
  edge.min_dihedral_angle = 70.5;
  edge.optimization_max_dihedral = 180;
  EXPECT_NO_THROW(check_tet_options(edge));
}

// The size field: cells near the marked sphere have about its edge length, cells far away are larger, by no
// more than the gradation allows; the in-process run (isolate off) gives the same mesh as the child.
TEST(TetrahedralizeSizeField, CellsGrowAwayFromTheMarkedSurface) {
  SurfaceArrays ball = sphere_surface({0, 0, 0}, 1.0, 2, 5);
  SurfaceArrays box = box_surface({-5, -5, -5}, {5, 5, 5}, kUnmarked);
  double h0 = 0;
  for (const auto& f : ball.faces) h0 += (ball.vertices[f[0]] - ball.vertices[f[1]]).norm();
  h0 /= double(ball.faces.size());
  std::vector<Domain> ds{make_domain(box, 1), make_domain(ball, 2)};
  ds[1].is_hole = true;
  TetOptions opt;
  opt.size_field = SizeField{std::nullopt, 1.3, std::nullopt};
  const TetResult r = tetrahedralize(ds, opt);
  expect_valid(r.mesh);
  EXPECT_NE(r.stats.switches.find('m'), std::string::npos);
  double near_sum = 0, far_sum = 0;
  int near_n = 0, far_n = 0;
  for (const auto& c : r.mesh.cells) {
    Vec3 centroid = Vec3::Zero();
    for (Index v : c) centroid += r.mesh.vertices[v] / 4.0;
    const double d = centroid.norm() - 1.0;
    const double edge = (r.mesh.vertices[c[0]] - r.mesh.vertices[c[1]]).norm();
    if (d < 2 * h0) near_sum += edge, ++near_n;
    if (d > 2.5 && d < 3.5) far_sum += edge, ++far_n;
  }
  ASSERT_GT(near_n, 100);
  ASSERT_GT(far_n, 20);
  EXPECT_LT(near_sum / near_n, 1.6 * h0);
  EXPECT_GT(far_sum / far_n, 2.5 * h0);
  EXPECT_LT(far_sum / far_n, 1.6 * (h0 + 0.3 * 3.5));  // size(3.5) = h0 + (1.3 - 1) 3.5 on the straight path
  opt.isolate = false;
  const TetResult same = tetrahedralize(ds, opt);
  EXPECT_EQ(same.mesh.cells, r.mesh.cells);
}
