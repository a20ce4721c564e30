// normal_smooth: normals become smoother, the shape is kept, fixed vertices are fixed, results do
// not depend on threads or on a face's stored winding.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gamer/conditioning/normal_smooth.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "mesh_checks.h"

using namespace gamer;
using namespace gamer::testing;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Mean angle (degrees) between the normals of edge-adjacent faces.
double mean_normal_jump(const SurfaceMesh& m) {
  double sum = 0;
  std::size_t n = 0;
  m.for_each<1>([&](EdgeId e) {
    auto f = m.up(e);
    if (f.size() != 2) return;
    const Vec3 a = face_normal(m, f[0]), b = face_normal(m, f[1]);
    sum += std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / kPi;
    ++n;
  });
  return sum / double(n);
}

// Root mean square distance of the vertices from the unit sphere.
double rms_sphere_deviation(const SurfaceMesh& m) {
  double s = 0;
  m.for_each<0>([&](VertexId v) { s += std::pow(position(m, v).norm() - 1.0, 2); });
  return std::sqrt(s / double(m.size<0>()));
}

}  // namespace

TEST(NormalSmooth, NoisySphereGetsSmootherAndKeepsItsShape) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(5, 0.01));
  const TopologySnapshot topo = snapshot(m);
  const double jump = mean_normal_jump(m), dev = rms_sphere_deviation(m);
  const NormalSmoothStats st = normal_smooth(m);
  expect_topology_kept(m, topo);
  EXPECT_EQ(st.iterations, 1);
  EXPECT_EQ(st.free_vertices, m.size<0>());
  EXPECT_GT(st.vertices_moved, m.size<0>() / 2);
  EXPECT_GE(st.min_angle_after, st.min_angle_before);  // the guard
  EXPECT_LT(mean_normal_jump(m), 0.7 * jump);
  EXPECT_LT(rms_sphere_deviation(m), 0.8 * dev);
  EXPECT_NEAR(signed_volume(m), 4.0 / 3.0 * kPi, 0.005 * 4.0 / 3.0 * kPi);
  std::printf("normal smooth: normal jump %.3f -> %.3f deg, rms |r-1| %.5f -> %.5f, vol err %.4f%%\n", jump,
              mean_normal_jump(m), dev, rms_sphere_deviation(m), 100 * (signed_volume(m) / (4.0 / 3.0 * kPi) - 1));
}

TEST(NormalSmooth, FlatGridStaysFlatAndBoundaryStays) {
  SurfaceMesh m = surface_from_arrays(grid(10, 10));
  const SurfaceMesh before = m;
  normal_smooth(m);
  m.for_each<0>([&](VertexId v) { EXPECT_LT((position(m, v) - position(before, v)).norm(), 1e-14); });
  // Bumpy grid: boundary vertices do not move, the bumps shrink.
  SurfaceArrays a = grid(10, 10);
  std::mt19937 gen(3);
  for (Vec3& p : a.vertices) p.z() = 0.03 * (double(gen()) / 4294967295.0 - 0.5);
  SurfaceMesh b = surface_from_arrays(a);
  const SurfaceMesh b0 = b;
  NormalSmoothOptions o;
  o.iterations = 3;
  const NormalSmoothStats st = normal_smooth(b, o);
  EXPECT_EQ(st.iterations, 3);
  EXPECT_EQ(st.free_vertices, 81u);
  double z0 = 0, z1 = 0;
  b.for_each<0>([&](VertexId v) {
    const Vec3 p = position(b, v);
    const bool boundary = p.x() == 0 || p.x() == 1 || p.y() == 0 || p.y() == 1;
    if (boundary) EXPECT_EQ(p, position(b0, v));
    else z0 += std::abs(position(b0, v).z()), z1 += std::abs(p.z());
  });
  EXPECT_LT(z1, 0.7 * z0);
}

TEST(NormalSmooth, MaskThreadsAndWindingDoNotChangeTheResult) {
  const SurfaceArrays input = noisy_sphere(4, 0.02, 5);
  SurfaceMesh a = surface_from_arrays(input), b = surface_from_arrays(input);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  normal_smooth(a);
  omp_set_num_threads(2);
  normal_smooth(b);
  omp_set_num_threads(saved);
  EXPECT_TRUE(same_arrays(a, b));
  // One face stored with the other winding gives the same positions (its neighbours count reversed).
  SurfaceArrays flipped = input;
  std::swap(flipped.faces[10][1], flipped.faces[10][2]);
  SurfaceMesh c = surface_from_arrays(flipped);
  normal_smooth(c);
  a.for_each<0>([&](VertexId v) { EXPECT_LT((position(a, v) - position(c, v)).norm(), 1e-12); });
  // Unselected vertices stay bit for bit.
  SurfaceMesh d = surface_from_arrays(input);
  std::vector<bool> mask(d.capacity<0>());
  d.for_each<0>([&](VertexId v) { mask[v.index] = position(d, v).z() < 0; });
  const NormalSmoothStats st = normal_smooth(d, {}, &mask);
  std::size_t moved = 0;
  d.for_each<0>([&](VertexId v) {
    if (!mask[v.index]) EXPECT_EQ(position(d, v), input.vertices[v.index]);
    else moved += position(d, v) != input.vertices[v.index];
  });
  EXPECT_EQ(moved, st.vertices_moved);
  EXPECT_GT(moved, 0u);
}

TEST(NormalSmooth, AnisotropyKeepsCreasesBetter) {
  // Cube with bumpy sides: a large k weights across-crease neighbours down, so ridges move less.
  SurfaceArrays a = box(Vec3(0, 0, 0), Vec3(1, 1, 1), 6);
  std::mt19937 gen(8);
  for (Vec3& p : a.vertices)
    for (int k = 0; k < 3; ++k)
      if (p[k] == 0 || p[k] == 1) p[k] += 0.01 * (double(gen()) / 4294967295.0 - 0.5);
  auto ridge_motion = [&](double k) {
    SurfaceMesh m = surface_from_arrays(a);
    NormalSmoothOptions o;
    o.anisotropy = k;
    o.guard = false;  // the weighting alone
    normal_smooth(m, o);
    double sum = 0;
    m.for_each<0>([&](VertexId v) {
      int extreme = 0;
      for (int c = 0; c < 3; ++c) extreme += std::abs(a.vertices[v.index][c] - 0.5) > 0.45;
      if (extreme >= 2) sum += (position(m, v) - a.vertices[v.index]).norm();
    });
    return sum;
  };
  const double plain = ridge_motion(0), aniso = ridge_motion(8);
  EXPECT_LT(aniso, 0.8 * plain) << plain << " " << aniso;
}

TEST(NormalSmooth, ErrorsAndCancellation) {
  SurfaceMesh m = surface_from_arrays(noisy_sphere(2, 0.02));
  const SurfaceMesh before = m;
  NormalSmoothOptions o;
  o.anisotropy = -1;
  EXPECT_THROW(normal_smooth(m, o), InvalidArgument);
  o = {};
  o.iterations = -1;
  EXPECT_THROW(normal_smooth(m, o), InvalidArgument);
  std::vector<bool> small(2);
  EXPECT_THROW(normal_smooth(m, {}, &small), InvalidArgument);
  o = {};
  o.iterations = 4;
  int calls = 0;
  EXPECT_THROW(normal_smooth(m, o, nullptr, [&](double, const std::string&) { return ++calls < 2; }), Cancelled);
  EXPECT_EQ(calls, 2);
  EXPECT_TRUE(same_arrays(m, before));
  o.iterations = 0;
  EXPECT_EQ(normal_smooth(m, o).vertices_moved, 0u);
  EXPECT_TRUE(same_arrays(m, before));
}

TEST(NormalSmooth, GuardTurnsNoFaceByMoreThanThirtyDegrees) {
  // A spiky sphere with only an independent set of vertices selected, so every face has at most
  // one moving corner and its turn is exactly what the guard checked. Without the guard the
  // rotations towards the averaged normals turn some faces further (and can fold a star).
  const SurfaceArrays a = noisy_sphere(3, 0.25, 5);
  const SurfaceMesh input = surface_from_arrays(a);
  std::vector<bool> mask(input.capacity<0>(), false), blocked(input.capacity<0>(), false);
  input.for_each<0>([&](VertexId v) {
    if (blocked[v.index]) return;
    mask[v.index] = true;
    input.for_each_up(v, [&](EdgeId e) { blocked[input.other_vertex(e, v).index] = true; });
  });
  auto largest_turn = [&](const SurfaceMesh& m) {
    double worst = 0;
    m.for_each<2>([&](FaceId f) {
      const double c = face_normal(m, f).dot(face_normal(input, f));
      worst = std::max(worst, std::acos(std::clamp(c, -1.0, 1.0)) * 180 / kPi);
    });
    return worst;
  };
  SurfaceMesh guarded = input, free = input;
  NormalSmoothOptions o;
  const NormalSmoothStats st = normal_smooth(guarded, o, &mask);
  EXPECT_GT(st.vertices_moved, 50u);
  EXPECT_LE(largest_turn(guarded), 30.0 + 1e-6);
  o.guard = false;
  normal_smooth(free, o, &mask);
  EXPECT_GT(largest_turn(free), 30.0);
}
