#pragma once
// Shape measures of one tetrahedron, shared by the quality report (tet_quality.cpp) and the bounds check
// (tet_bounds.cpp) so that both measure the same thing. Definitions in gamer/tetrahedralization/tet_quality.h.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "gamer/types.h"

namespace gamer::detail {

struct CellShape {
  double volume = 0;        // signed, positive for the orientation convention
  double dihedral[6] = {};  // degrees, at the 6 edges
  double min_dihedral = 180, max_dihedral = 0;
  double radius_edge = 0;   // circumradius / shortest edge (infinite for a flat cell)
  double radius_ratio = 0;  // 3 inradius / circumradius
};

inline CellShape cell_shape(const Vec3 (&p)[4]) {
  constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // face opposite corner i
  CellShape s;
  const Vec3 a = p[1] - p[0], b = p[2] - p[0], d = p[3] - p[0];
  const double det = a.dot(b.cross(d));
  s.volume = det / 6.0;
  // Face normals pointing out of the cell (for either orientation) and face areas.
  Vec3 nrm[4];
  double area_sum = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3& q0 = p[kFaces[i][0]];
    Vec3 nn = (p[kFaces[i][1]] - q0).cross(p[kFaces[i][2]] - q0);
    if (nn.dot(q0 - p[i]) < 0) nn = -nn;
    area_sum += 0.5 * nn.norm();
    nrm[i] = nn.normalized();
  }
  int e = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      // The dihedral angle at the edge shared by faces i and j is pi minus the angle of their normals.
      const double ang = std::acos(std::clamp(-nrm[i].dot(nrm[j]), -1.0, 1.0)) * 180.0 / M_PI;
      s.dihedral[e++] = ang;
      s.min_dihedral = std::min(s.min_dihedral, ang);
      s.max_dihedral = std::max(s.max_dihedral, ang);
    }
  // Circumradius: |a|^2 (b x d) + |b|^2 (d x a) + |d|^2 (a x b) over 2 det.
  const Vec3 num = a.squaredNorm() * b.cross(d) + b.squaredNorm() * d.cross(a) + d.squaredNorm() * a.cross(b);
  const double R = std::fabs(det) > 0 ? num.norm() / (2.0 * std::fabs(det)) : INFINITY;
  double shortest = INFINITY;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) shortest = std::min(shortest, (p[i] - p[j]).norm());
  s.radius_edge = R / shortest;
  const double inradius = area_sum > 0 ? 3.0 * std::fabs(s.volume) / area_sum : 0.0;
  s.radius_ratio = std::isfinite(R) && R > 0 ? 3.0 * inradius / R : 0.0;
  return s;
}

}  // namespace gamer::detail
