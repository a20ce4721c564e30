// smooth_surface / smooth_vertices: shape kept, quality raised, topology and markers intact,
// fixed vertices fixed, same result for any thread count, cancellation restores the input.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <set>

#include "gamer/conditioning/edge_flip.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "mesh_checks.h"

using namespace gamer;
using namespace gamer::testing;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::set<std::array<Index, 2>> edge_set(const SurfaceMesh& m) {
  std::set<std::array<Index, 2>> s;
  m.for_each<1>([&](EdgeId e) { s.insert(m.vertices(e)); });
  return s;
}

// Marks faces with centroid z > 0 as marker 7, the rest 3.
void mark_hemispheres(SurfaceMesh& m) {
  m.for_each<2>([&](FaceId f) {
    const auto c = corners(m, f);
    m.data(f).marker = (c[0] + c[1] + c[2]).z() > 0 ? 7 : 3;
  });
}

}  // namespace

TEST(Smooth, NoisySphereGetsBetterAndKeepsItsShape) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(5, 0.01));
  ASSERT_EQ(m.size<2>(), 20480u);
  mark_hemispheres(m);
  const TopologySnapshot topo = snapshot(m);
  const auto counts = marker_counts(m);
  const double dev_before = max_sphere_deviation(m);
  const AngleRange a0 = angle_range_degrees(m);
  SmoothOptions o;
  o.iterations = 10;
  const SmoothStats st = smooth_surface(m, o);
  expect_topology_kept(m, topo);
  EXPECT_EQ(marker_counts(m), counts);  // a flip replaces two faces of one marker by two of the same
  EXPECT_EQ(st.iterations, 10);
  EXPECT_EQ(st.free_vertices, m.size<0>());
  EXPECT_EQ(st.min_angle_before, a0.min);
  EXPECT_GT(st.min_angle_after, 25.0);
  EXPECT_GT(st.min_angle_after, st.min_angle_before);
  EXPECT_NEAR(signed_volume(m), 4.0 / 3.0 * kPi, 0.005 * 4.0 / 3.0 * kPi);
  EXPECT_LT(max_sphere_deviation(m), dev_before);
  EXPECT_GT(st.vertices_moved, m.size<0>() / 2);
  EXPECT_EQ(st.flips_per_iteration.size(), 10u);
  std::size_t sum = 0;
  for (auto f : st.flips_per_iteration) sum += f;
  EXPECT_EQ(sum, st.flips);
  std::printf("noisy sphere: min angle %.2f -> %.2f, max %.2f -> %.2f, |r-1| %.5f -> %.5f, vol err %.4f%%, flips %zu\n",
              st.min_angle_before, st.min_angle_after, st.max_angle_before, st.max_angle_after, dev_before,
              max_sphere_deviation(m), 100 * (signed_volume(m) / (4.0 / 3.0 * kPi) - 1), st.flips);
}

TEST(Smooth, SameResultForOneAndTwoThreads) {
  const SurfaceArrays input = noisy_sphere(4, 0.02, 7);
  SurfaceMesh a = surface_from_arrays(input), b = surface_from_arrays(input);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const SmoothStats sa = smooth_surface(a);
  omp_set_num_threads(2);
  const SmoothStats sb = smooth_surface(b);
  omp_set_num_threads(saved);
  EXPECT_TRUE(same_arrays(a, b));
  EXPECT_EQ(sa.flips, sb.flips);
  EXPECT_GT(sa.vertices_moved, a.size<0>() / 2);
  EXPECT_EQ(sa.vertices_moved, sb.vertices_moved);
}

TEST(Smooth, MaskedVerticesStayBitForBit) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(4, 0.02, 3));
  const TopologySnapshot topo = snapshot(m);
  std::vector<bool> mask(m.capacity<0>(), false);
  m.for_each<0>([&](VertexId v) { mask[v.index] = position(m, v).x() > 0.2; });
  SurfaceMesh before = m;
  std::set<std::array<Index, 3>> fixed_faces;  // faces touching an unselected vertex
  m.for_each<2>([&](FaceId f) {
    auto n = m.vertices(f);
    if (!mask[n[0]] || !mask[n[1]] || !mask[n[2]]) {
      std::sort(n.begin(), n.end());
      fixed_faces.insert(n);
    }
  });
  const SmoothStats st = smooth_surface(m, {}, &mask);
  expect_topology_kept(m, topo);
  std::size_t moved = 0;
  m.for_each<0>([&](VertexId v) {
    if (!mask[v.index]) EXPECT_EQ(position(m, v), position(before, v)) << "vertex " << v.index;
    else moved += position(m, v) != position(before, v);
  });
  EXPECT_GT(moved, 0u);
  EXPECT_EQ(moved, st.vertices_moved);
  // Faces with an unselected vertex are untouched by flips.
  std::set<std::array<Index, 3>> now;
  m.for_each<2>([&](FaceId f) {
    auto n = m.vertices(f);
    std::sort(n.begin(), n.end());
    now.insert(n);
  });
  for (const auto& f : fixed_faces) EXPECT_TRUE(now.count(f)) << f[0] << " " << f[1] << " " << f[2];
}

TEST(Smooth, BoundaryAndNonManifoldVerticesDoNotMove) {
  // An open grid with bumps, plus a flap glued on one interior edge (a non-manifold edge).
  SurfaceArrays a = grid(12, 12);
  std::mt19937 gen(5);
  for (Vec3& p : a.vertices) p.z() = 0.02 * (double(gen()) / 4294967295.0 - 0.5);
  const Index e0 = 6 * 13 + 6, e1 = 6 * 13 + 7;  // an interior grid edge
  a.vertices.emplace_back(0.5, 0.5, 0.3);
  a.faces.push_back({e0, e1, Index(a.vertices.size() - 1)});
  SurfaceMesh m = surface_from_arrays(a);
  SurfaceMesh before = m;
  const TopologySnapshot topo = snapshot(m);
  ASSERT_EQ(topo.nonmanifold_edges, 1u);
  const SmoothStats st = smooth_surface(m);
  expect_topology_kept(m, topo);
  EXPECT_EQ(position(m, e0), position(before, e0));
  EXPECT_EQ(position(m, e1), position(before, e1));
  for (int i = 0; i <= 12; ++i)
    for (Index v : {Index(i), Index(12 * 13 + i), Index(i * 13), Index(i * 13 + 12)})
      EXPECT_EQ(position(m, v), position(before, v)) << "boundary vertex " << v;
  EXPECT_GT(st.vertices_moved, 50u);
  // The non-manifold edge is still there with its three faces.
  EXPECT_EQ(m.up_count(m.find<1>({e0, e1})), 3u);
}

TEST(Smooth, CubeRidgesArePreservedOnlyWithPreserveRidges) {
  // A subdivided cube whose side vertices are jittered inside their side planes (and the vertices of
  // its edges along the edges).
  SurfaceArrays a = box(Vec3(0, 0, 0), Vec3(1, 1, 1), 8);
  std::mt19937 gen(11);
  for (Vec3& p : a.vertices) {
    for (int k = 0; k < 3; ++k) {
      const bool on_side = p[k] == 0 || p[k] == 1;
      if (!on_side) p[k] += 0.04 * (double(gen()) / 4294967295.0 - 0.5);
    }
  }
  const SurfaceMesh input = surface_from_arrays(a);
  // Corners: three coordinates at 0 or 1; vertices of the cube's edges: two.
  std::vector<Index> corners, on_edges;
  input.for_each<0>([&](VertexId v) {
    int extreme = 0;
    for (int k = 0; k < 3; ++k) extreme += position(input, v)[k] == 0 || position(input, v)[k] == 1;
    if (extreme == 3) corners.push_back(v.index);
    if (extreme == 2) on_edges.push_back(v.index);
  });
  ASSERT_EQ(corners.size(), 8u);
  ASSERT_EQ(on_edges.size(), 12u * 7u);
  std::set<std::array<Index, 2>> sharp;
  input.for_each<1>([&](EdgeId e) {
    if (dihedral_angle_degrees(input, e) > 60) sharp.insert(input.vertices(e));
  });
  ASSERT_EQ(sharp.size(), 12u * 8u);

  // What happened to the ridges: how far a corner moved, how far a vertex of a cube edge left its
  // edge's line (its two coordinates at 0 or 1), how far one moved along it, sharp edges lost.
  struct Ridges {
    double corner_moved = 0, left_line = 0, slid = 0;
    std::size_t lost = 0;
  };
  auto run = [&](bool preserve, double angle) {
    SurfaceMesh m = input;
    const TopologySnapshot topo = snapshot(m);
    SmoothOptions o;
    o.iterations = 10;
    o.preserve_ridges = preserve;
    o.ridge_angle = angle;
    const SmoothStats st = smooth_surface(m, o);
    expect_topology_kept(m, topo);
    if (preserve && angle < 90) {
      EXPECT_EQ(st.ridge_vertices, corners.size());
      EXPECT_EQ(st.ridge_sliding, on_edges.size());
    }
    Ridges r;
    for (Index v : corners) r.corner_moved = std::max(r.corner_moved, (position(m, v) - position(input, v)).norm());
    for (Index v : on_edges) {
      const Vec3 d = position(m, v) - position(input, v);
      for (int k = 0; k < 3; ++k) {
        const bool extreme = position(input, v)[k] == 0 || position(input, v)[k] == 1;
        if (extreme) r.left_line = std::max(r.left_line, std::abs(d[k]));
        else r.slid = std::max(r.slid, std::abs(d[k]));
      }
    }
    const auto edges = edge_set(m);
    for (const auto& e : sharp) r.lost += !edges.count(e);
    return r;
  };
  // Kept: corners fixed, edge vertices exactly on their edges (each step moves a vertex along one of
  // its own ridge edges, which lies on the cube edge), and sliding there to even out the jitter.
  for (double angle : {60.0, 89.0}) {
    const Ridges on = run(true, angle);
    EXPECT_EQ(on.corner_moved, 0.0) << angle;
    EXPECT_EQ(on.left_line, 0.0) << angle;
    EXPECT_GT(on.slid, 1e-3) << angle;
    EXPECT_EQ(on.lost, 0u) << angle;  // no flip crossed a ridge
  }
  // Not kept without preserve_ridges, nor with a threshold above the cube's 90 degrees.
  for (const auto& [preserve, angle] : {std::pair<bool, double>{false, 60.0}, {true, 91.0}}) {
    const Ridges off = run(preserve, angle);
    EXPECT_TRUE(off.corner_moved > 1e-3 || off.left_line > 1e-3 || off.lost > 0) << preserve << " " << angle;
  }
}

TEST(Smooth, MarkerInterfacesAreKept) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(4, 0.02, 9));
  mark_hemispheres(m);
  std::set<std::array<Index, 2>> interface;
  m.for_each<1>([&](EdgeId e) {
    auto f = m.up(e);
    if (m.data(f[0]).marker != m.data(f[1]).marker) interface.insert(m.vertices(e));
  });
  ASSERT_FALSE(interface.empty());
  const auto regions = marker_regions(m);
  smooth_surface(m);
  const auto edges = edge_set(m);
  for (const auto& e : interface) EXPECT_TRUE(edges.count(e));
  EXPECT_EQ(marker_regions(m), regions);
}

TEST(Smooth, CancellationRestoresTheInput) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(3, 0.03, 2));
  const SurfaceMesh before = m;
  std::vector<double> seen;
  SmoothOptions o;
  o.iterations = 5;
  auto cb = [&](double f, const std::string& msg) {
    seen.push_back(f);
    EXPECT_NE(msg.find("iteration"), std::string::npos);
    return seen.size() < 3;
  };
  EXPECT_THROW(smooth_surface(m, o, nullptr, cb), Cancelled);
  EXPECT_EQ(seen.size(), 3u);
  EXPECT_TRUE(same_arrays(m, before));
  EXPECT_NO_THROW(m.validate());
  // Uncancelled, the callback sees every iteration, ending at 1.
  seen.clear();
  smooth_surface(m, o, nullptr, [&](double f, const std::string&) {
    seen.push_back(f);
    return true;
  });
  ASSERT_EQ(seen.size(), 5u);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_FALSE(same_arrays(m, before));
}

TEST(Smooth, InvalidArgumentsThrowAndLeaveTheMeshAlone) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(2, 0.02));
  const SurfaceMesh before = m;
  auto expect_error = [&](const SmoothOptions& o, const char* text, const std::vector<bool>* mask = nullptr) {
    try {
      smooth_surface(m, o, mask);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
    EXPECT_TRUE(same_arrays(m, before));
  };
  SmoothOptions o;
  o.iterations = -1;
  expect_error(o, "iterations");
  o = {};
  o.rings = 0;
  expect_error(o, "rings");
  o.rings = 6;
  expect_error(o, "rings");
  o = {};
  o.ridge_angle = 0;
  expect_error(o, "ridge_angle");
  o.ridge_angle = 180;
  expect_error(o, "ridge_angle");
  o.ridge_angle = std::nan("");
  expect_error(o, "ridge_angle");
  o = {};
  o.flip.valence_weight = -1;
  expect_error(o, "valence_weight");
  o = {};
  o.flip.keep_min_angle = 70;
  expect_error(o, "keep_min_angle");
  o = {};
  o.flip.max_area_growth = -0.1;
  expect_error(o, "max_area_growth");
  std::vector<bool> small(3, true);
  expect_error({}, "mask", &small);
  VertexSmoothOptions vo;
  vo.rings = 9;
  EXPECT_THROW(smooth_vertices(m, {VertexId(0)}, vo), InvalidArgument);
  vo = {};
  vo.iterations = -2;
  EXPECT_THROW(smooth_vertices(m, {VertexId(0)}, vo), InvalidArgument);
}

TEST(Smooth, ZeroIterationsAndEmptyMeshDoNothing) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(2, 0.02));
  const SurfaceMesh before = m;
  SmoothOptions o;
  o.iterations = 0;
  const SmoothStats st = smooth_surface(m, o);
  EXPECT_TRUE(same_arrays(m, before));
  EXPECT_EQ(st.vertices_moved, 0u);
  EXPECT_EQ(st.min_angle_before, st.min_angle_after);
  SurfaceMesh empty;
  const SmoothStats se = smooth_surface(empty);
  EXPECT_EQ(se.free_vertices, 0u);
  EXPECT_EQ(se.min_angle_after, 0.0);
}

TEST(Smooth, LocalSmoothingMatchesTheWholeMeshStep) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(3, 0.03, 4));
  std::vector<VertexId> pick = {VertexId(5), VertexId(17), VertexId(100), VertexId(101), VertexId(400)};
  std::vector<bool> mask(m.capacity<0>(), false);
  for (VertexId v : pick) mask[v.index] = true;
  SurfaceMesh whole = m, local = m;
  SmoothOptions o;
  o.iterations = 1;
  o.flip_edges = false;
  smooth_surface(whole, o, &mask);
  SmoothWorkspace ws;
  std::vector<VertexId> with_repeats = pick;
  with_repeats.push_back(VertexId(5));
  std::size_t moved_whole = 0;
  for (VertexId v : pick) moved_whole += position(whole, v) != position(m, v);
  EXPECT_GT(moved_whole, 0u);
  EXPECT_EQ(smooth_vertices(local, with_repeats, {}, &ws), moved_whole);
  m.for_each<0>([&](VertexId v) {
    if (mask[v.index]) {
      EXPECT_LT((position(local, v) - position(whole, v)).norm(), 1e-12);
    } else {
      EXPECT_EQ(position(local, v), position(m, v));
    }
  });
  // Boundary vertices are left in place by the local call too.
  SurfaceMesh g = surface_from_arrays(grid(4, 4));
  EXPECT_EQ(smooth_vertices(g, {VertexId(0), VertexId(2)}), 0u);
}

TEST(Smooth, LocalSmoothingOfManyVerticesIsTheWholeMeshStepsOnAnyThreadCount) {
  // 10,242 listed vertices: enough for smooth_vertices to share them between threads, and many more
  // than the slots of its memo of normals and umbrella vectors (so slots are taken over, and a step
  // that read the last step's values would be off). Its first step moves from the tables its
  // classification builds, later steps build their own; both must be the whole-mesh Jacobi steps,
  // and the same bit for bit on one thread and on two.
  const SurfaceMesh m = surface_from_arrays(noisy_sphere(5, 0.03, 9));
  std::vector<VertexId> all;
  m.for_each<0>([&](VertexId v) { all.push_back(v); });
  SmoothOptions o;
  o.iterations = 2;
  o.flip_edges = false;
  o.guard_intersections = false;
  SurfaceMesh whole = m;
  smooth_surface(whole, o);
  std::size_t moved_whole = 0;
  for (VertexId v : all) moved_whole += position(whole, v) != position(m, v);
  EXPECT_GT(moved_whole, all.size() / 2);
  VertexSmoothOptions vo;
  vo.iterations = 2;
  auto local = [&](int threads) {
    SurfaceMesh copy = m;
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    EXPECT_EQ(smooth_vertices(copy, all, vo), moved_whole);
    omp_set_num_threads(saved);
    return copy;
  };
  const SurfaceMesh one = local(1), two = local(2);
  for (VertexId v : all) {
    EXPECT_EQ(position(one, v), position(two, v));
    EXPECT_LT((position(one, v) - position(whole, v)).norm(), 1e-12);
  }
}

TEST(Smooth, AFoldedStarIsUnfolded) {
  // Vertex 0 of an icosphere pushed sideways past its neighbours: some of its faces turn inwards
  // (a pleat). The damped move cannot undo that; the umbrella move of a folded star does.
  SurfaceMesh m = surface_from_arrays(icosphere(2));
  const Vec3 x = position(m, VertexId(0));
  const Vec3 side = x.unitOrthogonal();
  m.data(VertexId(0)).position = x + 1.2 * mean_edge_length(m) * side;
  auto inward_faces = [&]() {
    int n = 0;
    m.for_each<2>([&](FaceId f) {
      const auto c = corners(m, f);
      n += face_area_vector(m, f).dot(c[0] + c[1] + c[2]) < 0;
    });
    return n;
  };
  ASSERT_GT(inward_faces(), 0);
  const TopologySnapshot topo = snapshot(m);
  SmoothOptions o;
  o.iterations = 3;
  smooth_surface(m, o);
  EXPECT_EQ(inward_faces(), 0);
  expect_topology_kept(m, topo);
}

TEST(Smooth, SmallAngleFacesCountsFacesAtPleats) {
  SurfaceMesh m = surface_from_arrays(icosphere(2));
  EXPECT_EQ(small_angle_faces(m).below, 0u);               // icosphere angles are above 50 degrees
  EXPECT_EQ(small_angle_faces(m, 180.0).below, m.size<2>());
  EXPECT_EQ(small_angle_faces(m, 180.0).at_pleat, 0u);     // neighbouring normals differ by ~10 degrees
  // Push vertex 0 sideways past its neighbours: some of its faces turn over (a pleat).
  const Vec3 x = position(m, VertexId(0));
  m.data(VertexId(0)).position = x + 1.2 * mean_edge_length(m) * x.unitOrthogonal();
  const SmallAngleFaces all = small_angle_faces(m, 180.0);
  EXPECT_GE(all.at_pleat, m.up_count(VertexId(0)));  // at least the faces around vertex 0
  EXPECT_LT(all.at_pleat, 40u);                       // and not far beyond its 2-ring
}
