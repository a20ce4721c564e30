#pragma once
// Helpers shared by the C++ tests: invariants every mesh operation must keep.
#include <gtest/gtest.h>

#include "gamer/surface_mesh.h"

namespace gamer::testing {

// Signed volume enclosed by the faces (divergence theorem); positive when oriented outward.
inline double enclosed_volume(const SurfaceMesh& mesh) {
  double v = 0;
  mesh.for_each<2>([&](FaceId f) {
    const auto& n = mesh.vertices(f);
    const Vec3& a = mesh.data(VertexId(n[0])).position;
    const Vec3& b = mesh.data(VertexId(n[1])).position;
    const Vec3& c = mesh.data(VertexId(n[2])).position;
    v += a.dot(b.cross(c)) / 6.0;
  });
  return v;
}

}  // namespace gamer::testing
