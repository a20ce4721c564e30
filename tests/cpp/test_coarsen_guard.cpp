// Coarsening's intersection guard (coarsen.h guard_intersections, core/src/conditioning/coarsen_guard.h): no pass
// makes two faces intersect that did not, counted after every pass with gamer's own intersection
// finder (self_intersections). Two mechanisms it closes: holes re-triangulated in the same pass
// crossing each other (single-TT recipe; the sliver rounds re-triangulate next to earlier holes of
// the pass), and the end-of-pass rim moves (volume restoring, local smoothing) pushing a sheet
// through a nearby one (a sphere in a shell). Then the guard's parts: the face grid against a brute-force
// box search, the fan certificate, and the move check.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "conditioning/coarsen_guard.h"
#include "gamer/analysis/intersections.h"
#include "gamer/conditioning/coarsen.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/io/io.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "test_data.h"

namespace gamer {
namespace {

using gamer::testing::data_path;

// Self-intersecting pairs after every pass of a coarsen_dense call (the progress callback runs before
// each pass and once at the end, so entry k > 0 is the count after pass k).
template <class Options>
std::vector<std::size_t> pairs_after_each_pass(SurfaceMesh& m, Options o, CoarsenStats* stats = nullptr) {
  std::vector<std::size_t> counts;
  o.progress = [&](double, const std::string&) {
    counts.push_back(self_intersections(m).size());
    return true;
  };
  const CoarsenStats st = coarsen_dense(m, o);
  if (stats) *stats = st;
  counts.erase(counts.begin());  // the count before the first pass
  return counts;
}

TEST(CoarsenGuard, SingleTTRecipeMakesNoNewPairInAnyPass) {
  // The tutorial's recipe: smooth 10, coarsen dense x3. Before the grid followed the pass, holes were
  // checked only against the faces at its start and the second pass left 3 intersecting pairs.
  SurfaceMesh m = surface_from_arrays(read_surface(data_path("cell_meshes/cru_ttubule/single-TT.off")));
  SmoothOptions so;
  so.iterations = 10;
  smooth_surface(m, so);
  ASSERT_TRUE(self_intersections(m).empty());
  CoarsenDenseOptions o;
  o.iterations = 3;
  CoarsenStats st;
  const std::vector<std::size_t> counts = pairs_after_each_pass(m, o, &st);
  EXPECT_EQ(counts, std::vector<std::size_t>(3, 0));
  m.validate();
  EXPECT_GT(st.vertices_before - st.vertices_after, 3000u);  // the guard keeps a few vertices, not the coarsening
}

TEST(CoarsenGuard, RimMovesDoNotPushTheSphereThroughAShellAroundIt) {
  // A sphere (icosphere level 3) inside a fine shell 2e-4 outside it (level 5, masked: it stays). A
  // hole's new faces are chords, inside; the rim moves are what reach the shell: restoring the cut
  // cap pushes the rim out along its normals by more than 2e-4, and the smoothing slides rim vertices
  // along their tangent planes, which lie outside the sphere. Unguarded rim moves (the state before
  // this guard) left 2868 and 20 intersecting pairs here.
  SurfaceArrays a = icosphere(3);
  const Index inner = static_cast<Index>(a.vertices.size());
  const SurfaceArrays shell = icosphere(5, 1.0 + 2e-4);
  a.vertices.insert(a.vertices.end(), shell.vertices.begin(), shell.vertices.end());
  for (Triangle t : shell.faces) a.faces.push_back({t[0] + inner, t[1] + inner, t[2] + inner});
  const SurfaceMesh input = surface_from_arrays(a);
  ASSERT_TRUE(self_intersections(input).empty());
  std::vector<bool> mask(input.capacity<0>(), false);
  std::fill(mask.begin(), mask.begin() + inner, true);
  for (const auto& [keep_volume, smooth_iterations] : {std::pair{true, 0}, std::pair{false, 1}, std::pair{true, 1}}) {
    SurfaceMesh m = input;
    CoarsenDenseOptions o;
    o.rate = 1e30;  // every sphere vertex is a candidate (the shell's short edges set the mean)
    o.sliver_angle = 0;
    o.keep_volume = keep_volume;
    o.smooth_iterations = smooth_iterations;
    const CoarsenStats st = coarsen_dense(m, o, &mask);
    EXPECT_TRUE(self_intersections(m).empty()) << "keep_volume " << keep_volume << " smooth " << smooth_iterations;
    EXPECT_GT(st.vertices_before - st.vertices_after, 100u);  // removals go on; only moves are put back
    m.validate();
    // Every sphere vertex stays inside the shell; the smoothing still moves some (the guard puts back
    // the moves that cross, not all of them; the restoring moves all cross here).
    double moved = 0, radius = 0;
    input.for_each<0>([&](VertexId v) {
      if (v.index >= inner || !m.alive(v)) return;
      moved = std::max(moved, (position(m, v) - position(input, v)).norm());
      radius = std::max(radius, position(m, v).norm());
    });
    EXPECT_LT(radius, 1.0 + 2e-4);
    if (!keep_volume) {
      EXPECT_GT(moved, 0.0);
    }
  }
}

TEST(CoarsenGuard, SameResultWhateverTheThreadCount) {
  // The end-of-pass check runs its hole groups in parallel when there are many (here about a
  // thousand holes a pass); what it puts back must not depend on how many threads ran it.
  SurfaceArrays a = icosphere(5);
  std::mt19937 gen(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (Vec3& p : a.vertices) p *= 1.0 + 0.003 * g(gen);
  auto run = [&](int threads) {
    SurfaceMesh m = surface_from_arrays(a);
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    CoarsenDenseOptions o;
    o.iterations = 2;
    coarsen_dense(m, o);
    omp_set_num_threads(saved);
    return to_arrays(m);
  };
  const SurfaceArrays one = run(1), two = run(2);
  EXPECT_LT(one.vertices.size(), a.vertices.size() * 9 / 10);
  EXPECT_EQ(one.faces, two.faces);
  EXPECT_EQ(one.vertices, two.vertices);  // bit for bit
}

TEST(CoarsenGuard, OptionsShareOneBase) {
  // The fields every coarsening call shares live in CoarsenCommonOptions, with one set of defaults.
  CoarsenDenseOptions d;
  CoarsenFlatOptions f;
  CoarsenOptions c;
  for (const CoarsenCommonOptions* o : {static_cast<const CoarsenCommonOptions*>(&d),
                                        static_cast<const CoarsenCommonOptions*>(&f),
                                        static_cast<const CoarsenCommonOptions*>(&c)}) {
    EXPECT_EQ(o->iterations, 1);
    EXPECT_EQ(o->smooth_iterations, 1);
    EXPECT_EQ(o->sliver_angle, 18.0);
    EXPECT_TRUE(o->keep_volume);
    EXPECT_TRUE(o->guard_intersections);
  }
  // coarsen_dense passes them on: a cancelled call throws (progress), zero passes change nothing.
  SurfaceMesh m = surface_from_arrays(icosphere(2));
  const SurfaceMesh before = m;
  d.iterations = 0;
  EXPECT_EQ(coarsen_dense(m, d).vertices_after, before.size<0>());
  d.iterations = 1;
  d.progress = [](double, const std::string&) { return false; };
  EXPECT_THROW(coarsen_dense(m, d), Cancelled);
  EXPECT_EQ(m.size<0>(), before.size<0>());
}

// --- the guard's parts ---------------------------------------------------------------------------

using coarsen_detail::FaceGrid;
using coarsen_detail::GuardScratch;
using coarsen_detail::Spoke;

std::set<Index> grid_query(const FaceGrid& grid, const Aabb& box) {
  std::set<Index> out;
  std::vector<Index> buckets;
  grid.for_each_overlap(box, buckets, [&](FaceId f, const Aabb&) { EXPECT_TRUE(out.insert(f.index).second) << "twice"; });
  return out;
}

std::set<Index> brute_force_query(const SurfaceMesh& m, const Aabb& box) {
  std::set<Index> out;
  m.for_each<2>([&](FaceId f) {
    Aabb b;
    for (Index u : m.vertices(f)) b.expand(position(m, u));
    if (b.overlaps(box)) out.insert(f.index);
  });
  return out;
}

Aabb box_around(const Vec3& c, double r) {
  Aabb b;
  b.expand(c - Vec3::Constant(r));
  b.expand(c + Vec3::Constant(r));
  return b;
}

TEST(CoarsenGuardGrid, FindsExactlyTheOverlappingFacesAfterMovesAndRemovals) {
  // Faces of very different sizes (a fine sphere inside a coarse one, 200 times larger, so several
  // levels are in use) and query boxes from tiny to larger than everything.
  SurfaceArrays a = icosphere(3, 0.01);
  const SurfaceArrays big = icosphere(1, 2.0);
  const Index off = static_cast<Index>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), big.vertices.begin(), big.vertices.end());
  for (Triangle t : big.faces) a.faces.push_back({t[0] + off, t[1] + off, t[2] + off});
  SurfaceMesh m = surface_from_arrays(a);
  FaceGrid grid;
  grid.build(m, mean_edge_length(m));
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-2.5, 2.5), r(0, 1);
  auto check = [&](const char* when) {
    for (int q = 0; q < 200; ++q) {
      const Aabb box = box_around(Vec3(u(gen), u(gen), u(gen)) * (q % 2 ? 0.01 : 1.0), std::pow(10.0, -4 + 5 * r(gen)));
      ASSERT_EQ(grid_query(grid, box), brute_force_query(m, box)) << when << " query " << q;
    }
  };
  check("built");
  // Move every vertex of the small sphere out to radius 1.5 (its faces grow 150 times, changing
  // level and cell) and tell the grid.
  for (Index v = 0; v < off; ++v) m.data(VertexId(v)).position *= 150.0;
  m.for_each<2>([&](FaceId f) {
    if (m.vertices(f)[0] < off) grid.update(m, f);
  });
  check("moved");
  // Remove a vertex of each sphere: its faces are forgotten first, the hole is left open.
  for (Index v : {Index(0), off}) {
    m.for_each_up(VertexId(v), [&](EdgeId e) { m.for_each_up(e, [&](FaceId f) { grid.forget(f); }); });
    m.remove(VertexId(v));
  }
  check("removed");
  // A box with an infinite side, and one far beyond the cells' coordinate range, walk every bucket.
  Aabb everything;
  everything.expand(Vec3::Constant(-std::numeric_limits<double>::infinity()));
  everything.expand(Vec3::Constant(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(grid_query(grid, everything).size(), m.size<2>());
  EXPECT_TRUE(grid_query(grid, box_around(Vec3::Constant(1e30), 1.0)).empty());
}

constexpr double kDegree = 3.14159265358979323846 / 180;

// The fan of w = 0 through points at these angles (degrees) around the z axis, odd ones at height z.
std::vector<Spoke> fan_at(const std::vector<double>& degrees, double z_of_odd) {
  const int n = static_cast<int>(degrees.size());
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(std::cos(degrees[i] * kDegree), std::sin(degrees[i] * kDegree), i % 2 ? z_of_odd : 0.0);
  std::vector<Spoke> s;
  for (int i = 0; i < n; ++i) s.push_back({Index(i + 1), Index((i + 1) % n + 1), p[i], p[(i + 1) % n]});
  return s;
}

std::vector<Spoke> regular_fan(int n, double z_of_odd) {
  std::vector<double> degrees;
  for (int i = 0; i < n; ++i) degrees.push_back(360.0 * i / n);
  return fan_at(degrees, z_of_odd);
}

TEST(CoarsenGuardFan, CertifiesFansThatTurnOnceAndNothingElse) {
  const Vec3 w = Vec3::Zero();
  EXPECT_TRUE(coarsen_detail::fan_embedded(w, regular_fan(6, 0.0)));   // flat
  EXPECT_TRUE(coarsen_detail::fan_embedded(w, regular_fan(8, 0.7)));   // a crown, far from flat
  std::vector<Spoke> open = regular_fan(6, 0.0);
  open.pop_back();
  EXPECT_FALSE(coarsen_detail::fan_embedded(w, open));  // not closed
  // The third point pushed past the fourth: the triangle between them turns over (a fold).
  EXPECT_TRUE(coarsen_detail::fan_embedded(w, fan_at({0, 60, 170, 180, 240, 300}, 0.0)));
  EXPECT_FALSE(coarsen_detail::fan_embedded(w, fan_at({0, 60, 200, 180, 240, 300}, 0.0)));
  EXPECT_FALSE(coarsen_detail::fan_embedded(w, regular_fan(2, 0.0)));  // too few
  // Twelve spokes going round twice (a closed chain through 12 names): winding 2.
  std::vector<Spoke> twice;
  for (int i = 0; i < 12; ++i) {
    const double a = 60.0 * i * kDegree, b = 60.0 * (i + 1) * kDegree;
    twice.push_back({Index(i + 1), Index((i + 1) % 12 + 1), Vec3(std::cos(a), std::sin(a), 0.01 * i),
                     Vec3(std::cos(b), std::sin(b), 0.01 * ((i + 1) % 12))});
  }
  EXPECT_FALSE(coarsen_detail::fan_embedded(w, twice));
  std::vector<Spoke> flat_spoke = regular_fan(6, 0.0);
  flat_spoke[1].at_q = flat_spoke[1].at_p * 2.0;  // collinear with w: zero area
  EXPECT_FALSE(coarsen_detail::fan_embedded(w, flat_spoke));
}

TEST(CoarsenGuardFan, TheMarginIsTheBoundOfEveryTriangleAndMovesWithinItKeepTheFanEmbedded) {
  // The regular hexagon of unit spokes, flat: every projected triangle has cross = sin 60 degrees and
  // |dp| + |dq| = 2, so the margin is 0.999 sin 60 / (2 + sqrt(4 + 2 sin 60)).
  const Vec3 w = Vec3::Zero();
  const std::vector<Spoke> hexagon = regular_fan(6, 0.0);
  double margin = -1;
  ASSERT_TRUE(coarsen_detail::fan_embedded(w, hexagon, &margin));
  const double c = std::sin(60 * kDegree);
  EXPECT_NEAR(margin, 0.999 * c / (2 + std::sqrt(4 + 2 * c)), 1e-12);
  // Moves of w and of every neighbour that add up to at most the margin (|move of w| + the largest
  // |move of a neighbour|), in random directions, leave the fan embedded, also a crown's.
  std::mt19937 gen(16);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> share(0, 1);
  auto direction = [&] { return Vec3(normal(gen), normal(gen), normal(gen)).normalized(); };
  for (const std::vector<Spoke>& fan : {hexagon, regular_fan(8, 0.7)}) {
    double d = -1;
    ASSERT_TRUE(coarsen_detail::fan_embedded(w, fan, &d));
    for (int trial = 0; trial < 2000; ++trial) {
      const double own = share(gen) * d, rest = d - own;
      const Vec3 w2 = w + own * direction();
      std::map<Index, Vec3> moved;
      for (const Spoke& s : fan) moved[s.p] = s.at_p + share(gen) * rest * direction();
      std::vector<Spoke> after;
      for (const Spoke& s : fan) after.push_back({s.p, s.q, moved[s.p], moved[s.q]});
      ASSERT_TRUE(coarsen_detail::fan_embedded(w2, after)) << "trial " << trial;
    }
  }
  // Not slack by orders of magnitude: w moved onto the edge between its first two neighbours (cos 30
  // degrees away) flattens a triangle, and the margin is more than a fifth of that distance.
  const Vec3 onto = 0.5 * (hexagon[0].at_p + hexagon[0].at_q);
  EXPECT_NEAR(onto.norm(), std::cos(30 * kDegree), 1e-12);
  EXPECT_FALSE(coarsen_detail::fan_embedded(onto, hexagon));
  EXPECT_GT(margin, 0.2 * onto.norm());
}

// --- the patch certificate (patch_embedded.h) ------------------------------------------------------

// Whether patch_embedded certifies all the faces of a (as one patch).
bool certified(const SurfaceArrays& a) {
  const SurfaceMesh m = surface_from_arrays(a);
  coarsen_detail::PatchScratch scratch;
  return coarsen_detail::patch_embedded(m, a.faces, scratch);
}

// An n x n grid of squares, two triangles each, in the plane z = height(x, y); cut: squares left out.
SurfaceArrays grid_patch(int n, const std::function<double(double, double)>& height,
                         const std::function<bool(int, int)>& cut = [](int, int) { return false; }) {
  SurfaceArrays a;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) a.vertices.emplace_back(i, j, height(i, j));
  auto at = [&](int i, int j) { return Index(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (!cut(i, j)) {
        a.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        a.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  return a;
}

TEST(CoarsenGuardPatch, CertifiesDiscsThatProjectOneToOne) {
  const auto flat = [](double, double) { return 0.0; };
  EXPECT_TRUE(certified(grid_patch(4, flat)));
  // Curved (a cap of 70 degrees), and wavy: still one to one onto the mean plane.
  EXPECT_TRUE(certified(grid_patch(6, [](double x, double y) { return 0.1 * ((x - 3) * (x - 3) + (y - 3) * (y - 3)); })));
  EXPECT_TRUE(certified(grid_patch(6, [](double x, double y) { return 0.3 * std::sin(x) * std::cos(y); })));
  // A C shape: the boundary is simple but not star-shaped from its centroid (the pairwise test).
  EXPECT_TRUE(certified(grid_patch(5, flat, [](int i, int j) { return i >= 1 && j >= 2 && j <= 3; })));
  // A cap of an icosphere, its faces around one vertex out to two rings.
  const SurfaceArrays ico = icosphere(2);
  SurfaceArrays cap = ico;
  cap.faces.clear();
  for (const Triangle& t : ico.faces)
    if ((ico.vertices[t[0]] + ico.vertices[t[1]] + ico.vertices[t[2]]).normalized().z() > 0.8) cap.faces.push_back(t);
  ASSERT_GT(cap.faces.size(), 10u);
  EXPECT_TRUE(certified(cap));
}

TEST(CoarsenGuardPatch, RefusesEverythingThatMayOverlap) {
  const auto flat = [](double, double) { return 0.0; };
  // A vertex pushed over its neighbours: two triangles turn over (their projections overlap others).
  SurfaceArrays fold = grid_patch(4, flat);
  fold.vertices[2 * 5 + 2] = Vec3(3.5, 2.2, 0.1);
  EXPECT_FALSE(certified(fold));
  // A fan going twice round its centre, rising (a disc in space, a double cover in the plane):
  // every triangle keeps its orientation; only the boundary shows it.
  SurfaceArrays twice;
  twice.vertices.push_back(Vec3::Zero());
  for (int i = 0; i < 12; ++i)
    twice.vertices.emplace_back(std::cos(60.0 * i * kDegree), std::sin(60.0 * i * kDegree), 0.01 * i);
  for (Index i = 0; i < 11; ++i) twice.faces.push_back({0, i + 1, i + 2});
  EXPECT_FALSE(certified(twice));
  // A strip winding 1.2 times round an axis as it rises (a helicoid): the boundary crosses itself.
  SurfaceArrays helix;
  for (int i = 0; i <= 24; ++i) {
    const double a = 18.0 * i * kDegree;
    helix.vertices.emplace_back(std::cos(a), std::sin(a), 0.05 * i);
    helix.vertices.emplace_back(2 * std::cos(a), 2 * std::sin(a), 0.05 * i);
  }
  for (Index i = 0; i < 24; ++i) {
    helix.faces.push_back({2 * i, 2 * i + 1, 2 * i + 3});
    helix.faces.push_back({2 * i, 2 * i + 3, 2 * i + 2});
  }
  EXPECT_FALSE(certified(helix));
  // Two squares sharing only a corner (pinched), a closed surface, a sliver, nothing.
  EXPECT_FALSE(certified(grid_patch(2, flat, [](int i, int j) { return i != j; })));
  EXPECT_FALSE(certified(icosphere(1)));
  SurfaceArrays sliver = grid_patch(1, flat);
  sliver.vertices[3] = Vec3(0.5, 1e-14, 0);  // face (0, 1, 3) flat within rounding
  EXPECT_FALSE(certified(sliver));
  SurfaceArrays none = grid_patch(1, flat);
  none.faces.clear();
  EXPECT_FALSE(certified(none));
  // Rows fit in a byte: 225 vertices are certified, 256 are too many (not certified, checked pair
  // by pair by the guard).
  EXPECT_TRUE(certified(grid_patch(14, flat)));
  EXPECT_FALSE(certified(grid_patch(15, flat)));
}

TEST(CoarsenGuardHole, FindsTheFaceAHoleWouldCrossOutsideItsPatch) {
  // A square sheet with a cone in its middle (apex (2, 2, 1)), and under the apex a small triangle
  // of its own, crossing the sheet's plane. Removing the apex fills its hole in that plane, through
  // the triangle, which shares no vertex with the hole: only the exact test outside the (certified)
  // patch of the filled hole can see it. Lowered below the plane, the triangle is crossed by nothing.
  for (const double lift : {0.0, -0.6}) {
    SurfaceArrays a = grid_patch(4, [](double x, double y) { return x == 2 && y == 2 ? 1.0 : 0.0; });
    const Index apex = 2 * 5 + 2, t0 = static_cast<Index>(a.vertices.size());
    a.vertices.insert(a.vertices.end(), {Vec3(1.9, 1.95, -0.2 + lift), Vec3(2.1, 1.95, -0.2 + lift), Vec3(2.0, 2.1, 0.3 + lift)});
    a.faces.push_back({t0, t0 + 1, t0 + 2});
    const SurfaceMesh m = surface_from_arrays(a);
    // The link of the apex in the order of its faces (apex, link[i], link[i + 1]), filled as a fan.
    std::map<Index, Index> next;
    for (const Triangle& t : a.faces)
      for (int k = 0; k < 3; ++k)
        if (t[k] == apex) next[t[(k + 1) % 3]] = t[(k + 2) % 3];
    std::vector<Index> link{next.begin()->first};
    while (link.size() < next.size()) link.push_back(next[link.back()]);
    std::vector<Vec3> points;
    for (Index u : link) points.push_back(position(m, u));
    std::vector<std::array<int, 3>> triangles;
    for (int i = 1; i + 1 < int(link.size()); ++i) triangles.push_back({0, i, i + 1});
    FaceGrid grid;
    grid.build(m, 1.0);
    GuardScratch s;
    EXPECT_EQ(coarsen_detail::hole_meets_faces(m, grid, apex, link, points, triangles, s), lift == 0.0) << lift;
  }
}

TEST(CoarsenGuardMoves, ReportsOnlyPairsTheMoveMade) {
  // Two unit squares (two triangles each) 0.1 apart, and a third square crossing the upper one.
  SurfaceArrays a;
  auto square = [&](double z, double x0) {
    const Index b = static_cast<Index>(a.vertices.size());
    a.vertices.insert(a.vertices.end(), {Vec3(x0, 0, z), Vec3(x0 + 1, 0, z), Vec3(x0 + 1, 1, z), Vec3(x0, 1, z)});
    a.faces.push_back({b, b + 1, b + 2});
    a.faces.push_back({b, b + 2, b + 3});
  };
  square(0.0, 0.0);
  square(0.1, 0.0);
  SurfaceMesh m = surface_from_arrays(a);
  FaceGrid grid;
  grid.build(m, 1.0);
  GuardScratch s;
  const std::vector<Index> group{0};
  // Corner 2 of the lower square up through the upper square: a new pair.
  const Vec3 old = position(m, Index(2));
  m.data(VertexId(2)).position = Vec3(0.9, 0.9, 0.3);
  m.for_each<2>([&](FaceId f) { grid.update(m, f); });
  EXPECT_TRUE(coarsen_detail::moves_make_intersections(m, grid, {2}, {old}, group, s));
  ASSERT_FALSE(s.pairs.empty());
  for (const auto& [f, g] : s.pairs) {
    const bool lower_f = m.vertices(f)[0] < 4, lower_g = m.vertices(g)[0] < 4;
    EXPECT_NE(lower_f, lower_g);  // always one face of each square
  }
  // The same position reached from a start that already intersected: not new, not reported.
  const Vec3 crossing(0.8, 0.8, 0.2);
  m.data(VertexId(2)).position = crossing;
  m.for_each<2>([&](FaceId f) { grid.update(m, f); });
  m.data(VertexId(2)).position = Vec3(0.9, 0.9, 0.3);
  m.for_each<2>([&](FaceId f) { grid.update(m, f); });
  EXPECT_FALSE(coarsen_detail::moves_make_intersections(m, grid, {2}, {crossing}, group, s));
  // A small move that stays below the upper square: nothing.
  m.data(VertexId(2)).position = Vec3(1, 1, 0.05);
  m.for_each<2>([&](FaceId f) { grid.update(m, f); });
  EXPECT_FALSE(coarsen_detail::moves_make_intersections(m, grid, {2}, {old}, group, s));
  EXPECT_TRUE(s.pairs.empty());
}

}  // namespace
}  // namespace gamer
