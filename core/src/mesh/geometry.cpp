#include "gamer/mesh/geometry.h"

#include <algorithm>

namespace gamer {

std::vector<FaceId> incident_faces(const SurfaceMesh& m, VertexId v) {
  std::vector<FaceId> faces;
  m.for_each_up(v, [&](EdgeId e) {
    m.for_each_up(e, [&](FaceId f) {
      // Each face around v is reached through its two edges at v; keep it once.
      if (std::find(faces.begin(), faces.end(), f) == faces.end()) faces.push_back(f);
    });
  });
  return faces;
}

Vec3 vertex_normal(const SurfaceMesh& m, VertexId v) {
  Vec3 sum = Vec3::Zero();
  for (FaceId f : incident_faces(m, v)) {
    const auto& n = m.vertices(f);
    const auto p = corners(m, f);
    const int i = n[0] == v.index ? 0 : (n[1] == v.index ? 1 : 2);
    sum += corner_angle(p[i], p[(i + 1) % 3], p[(i + 2) % 3]) * face_normal(m, f);
  }
  const double len = sum.norm();
  return len > 0 ? Vec3(sum / len) : Vec3::Zero();
}

Eigen::Matrix3d local_structure_tensor(const SurfaceMesh& m, VertexId v, int rings, SurfaceMesh::VisitMarks* marks) {
  Eigen::Matrix3d t = Eigen::Matrix3d::Zero();
  std::vector<VertexId> ring = m.k_ring(v, std::max(rings - 1, 0), marks);
  ring.push_back(v);
  std::vector<FaceId> faces;
  for (VertexId w : ring)
    for (FaceId f : incident_faces(m, w)) faces.push_back(f);
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  for (FaceId f : faces) {
    const Vec3 n = face_normal(m, f);
    t += n * n.transpose();
  }
  return t;
}

SymmetricEigen eigen_decreasing(const Eigen::Matrix3d& a) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(a);  // closed form: fast and deterministic for 3x3
  SymmetricEigen out;
  // Eigen returns increasing order.
  for (int i = 0; i < 3; ++i) {
    out.values[i] = solver.eigenvalues()[2 - i];
    out.vectors.col(i) = solver.eigenvectors().col(2 - i);
  }
  return out;
}

double edge_length(const SurfaceMesh& m, EdgeId e) {
  const auto& n = m.vertices(e);
  return (position(m, n[0]) - position(m, n[1])).norm();
}

double mean_edge_length(const SurfaceMesh& m) {
  double sum = 0;
  m.for_each<1>([&](EdgeId e) { sum += edge_length(m, e); });
  return m.size<1>() ? sum / double(m.size<1>()) : 0.0;
}

BoundingBox bounding_box(const SurfaceMesh& m) {
  BoundingBox b;
  m.for_each<0>([&](VertexId v) {
    b.lo = b.lo.cwiseMin(position(m, v));
    b.hi = b.hi.cwiseMax(position(m, v));
  });
  return b;
}

double signed_volume(const SurfaceMesh& m) {
  double v = 0;
  m.for_each<2>([&](FaceId f) {
    const auto p = corners(m, f);
    v += p[0].dot(p[1].cross(p[2]));
  });
  return v / 6.0;
}

double surface_area(const SurfaceMesh& m) {
  double a = 0;
  m.for_each<2>([&](FaceId f) { a += face_area(m, f); });
  return a;
}

}  // namespace gamer
