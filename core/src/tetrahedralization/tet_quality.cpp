// Tet quality report (see gamer/tetrahedralization/tet_quality.h).
#include <algorithm>
#include <string>

#include "gamer/error.h"
#include "gamer/tetrahedralization/tet_quality.h"
#include "tetrahedralization/tet_cell_shape.h"

namespace gamer {

TetQualityReport tet_quality(const TetArrays& m, const TetQualityOptions& opt) {
  TetQualityReport r;
  const std::size_t n = m.cells.size();
  r.num_cells = n;
  if (opt.volume_bins < 1) throw InvalidArgument("tet_quality: volume_bins must be >= 1, got " + std::to_string(opt.volume_bins));
  std::vector<double> vol(n), mind(n), maxd(n), re(n), rr(n);
  r.dihedral_histogram.assign(18, 0);
  for (std::size_t c = 0; c < n; ++c) {
    Vec3 p[4];
    for (int k = 0; k < 4; ++k) {
      const Index v = m.cells[c][k];
      if (v >= m.vertices.size())
        throw MeshError("tet_quality: cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) +
                        " of " + std::to_string(m.vertices.size()));
      p[k] = m.vertices[v];
    }
    const detail::CellShape s = detail::cell_shape(p);
    for (const double ang : s.dihedral) r.dihedral_histogram[std::min<std::size_t>(17, std::size_t(ang / 10.0))]++;
    vol[c] = s.volume;
    mind[c] = s.min_dihedral;
    maxd[c] = s.max_dihedral;
    re[c] = s.radius_edge;
    rr[c] = s.radius_ratio;
    if (vol[c] <= 0) ++r.num_inverted;
    if (s.min_dihedral < opt.sliver_min_dihedral && re[c] <= opt.sliver_max_radius_edge) ++r.num_slivers;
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
