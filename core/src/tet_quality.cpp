// Tet quality report (see gamer/tet_quality.h).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "gamer/error.h"
#include "gamer/tet_quality.h"

namespace gamer {

TetQualityReport tet_quality(const TetArrays& m, const TetQualityOptions& opt) {
  TetQualityReport r;
  const std::size_t n = m.cells.size();
  r.num_cells = n;
  if (opt.volume_bins < 1) throw InvalidArgument("tet_quality: volume_bins must be >= 1, got " + std::to_string(opt.volume_bins));
  std::vector<double> vol(n), mind(n), maxd(n), re(n), rr(n);
  r.dihedral_histogram.assign(18, 0);
  constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // face opposite corner i
  for (std::size_t c = 0; c < n; ++c) {
    Vec3 p[4];
    for (int k = 0; k < 4; ++k) {
      const Index v = m.cells[c][k];
      if (v >= m.vertices.size())
        throw MeshError("tet_quality: cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) +
                        " of " + std::to_string(m.vertices.size()));
      p[k] = m.vertices[v];
    }
    const Vec3 a = p[1] - p[0], b = p[2] - p[0], d = p[3] - p[0];
    const double det = a.dot(b.cross(d));
    vol[c] = det / 6.0;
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
    double lo = 180, hi = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        // The dihedral angle at the edge shared by faces i and j is pi minus the angle of their normals.
        const double cosang = std::clamp(-nrm[i].dot(nrm[j]), -1.0, 1.0);
        const double ang = std::acos(cosang) * 180.0 / M_PI;
        lo = std::min(lo, ang);
        hi = std::max(hi, ang);
        r.dihedral_histogram[std::min<std::size_t>(17, std::size_t(ang / 10.0))]++;
      }
    mind[c] = lo;
    maxd[c] = hi;
    // Circumradius: |a|^2 (b x d) + |b|^2 (d x a) + |d|^2 (a x b) over 2 det.
    const Vec3 num = a.squaredNorm() * b.cross(d) + b.squaredNorm() * d.cross(a) + d.squaredNorm() * a.cross(b);
    const double R = std::fabs(det) > 0 ? num.norm() / (2.0 * std::fabs(det)) : INFINITY;
    double shortest = INFINITY;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) shortest = std::min(shortest, (p[i] - p[j]).norm());
    re[c] = R / shortest;
    const double inradius = area_sum > 0 ? 3.0 * std::fabs(vol[c]) / area_sum : 0.0;
    rr[c] = std::isfinite(R) && R > 0 ? 3.0 * inradius / R : 0.0;
    if (vol[c] <= 0) ++r.num_inverted;
    if (lo < opt.sliver_min_dihedral && re[c] <= opt.sliver_max_radius_edge) ++r.num_slivers;
  }
  if (n) {
    r.min_dihedral = *std::min_element(mind.begin(), mind.end());
    r.max_dihedral = *std::max_element(maxd.begin(), maxd.end());
    r.min_radius_edge = *std::min_element(re.begin(), re.end());
    r.max_radius_edge = *std::max_element(re.begin(), re.end());
    r.min_radius_ratio = *std::min_element(rr.begin(), rr.end());
    r.min_volume = *std::min_element(vol.begin(), vol.end());
    r.max_volume = *std::max_element(vol.begin(), vol.end());
    for (std::size_t c = 0; c < n; ++c) {
      r.mean_radius_edge += re[c] / double(n);
      r.mean_radius_ratio += rr[c] / double(n);
      r.total_volume += vol[c];
    }
  }
  const int bins = opt.volume_bins;
  r.volume_bin_edges.resize(std::size_t(bins) + 1);
  const double width = (r.max_volume - r.min_volume) / bins;
  for (int i = 0; i <= bins; ++i) r.volume_bin_edges[std::size_t(i)] = r.min_volume + width * i;
  if (n) r.volume_bin_edges.back() = r.max_volume;
  r.volume_histogram.assign(std::size_t(bins), 0);
  for (std::size_t c = 0; c < n; ++c) {
    int b = width > 0 ? int((vol[c] - r.min_volume) / width) : 0;
    r.volume_histogram[std::size_t(std::clamp(b, 0, bins - 1))]++;
  }
  if (opt.per_cell) {
    r.cell_min_dihedral = std::move(mind);
    r.cell_max_dihedral = std::move(maxd);
    r.cell_radius_edge = std::move(re);
    r.cell_radius_ratio = std::move(rr);
    r.cell_volume = std::move(vol);
  }
  return r;
}

}  // namespace gamer
