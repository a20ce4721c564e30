// Gaussian (blobby) density of atoms on a grid, separable per atom, parallel over z planes so each
// sample sums its atoms in input order (result independent of the thread count).
#include <cmath>

#include "molecules/molecule_fields.h"

namespace gamer::detail {

double gaussian_reach(double r, double B, double cutoff) {
  // exp(B (d^2 - r^2)) = cutoff  ->  d^2 = r^2 + ln(cutoff) / B
  return std::sqrt(std::max(0.0, r * r + std::log(cutoff) / B));
}

void gaussian_density(ScalarGrid& g, const std::vector<Vec3>& c, const std::vector<double>& r, double B,
                      double cutoff) {
  const int nx = g.dims[0], ny = g.dims[1], nz = g.dims[2];
  const double h = g.spacing.x();
  g.values.assign(g.size(), 0.0f);
  const std::size_t na = c.size();
  // Per atom: index ranges and the 1D factors exp(B dx^2), exp(B dy^2), exp(B dz^2) * exp(-B r^2).
  std::vector<std::array<int, 6>> range(na);
  std::vector<std::size_t> off(na + 1, 0);
  for (std::size_t a = 0; a < na; ++a) {
    const double R = gaussian_reach(r[a], B, cutoff);
    for (int q = 0; q < 3; ++q) {
      const double lo = (c[a][q] - R - g.origin[q]) / h, hi = (c[a][q] + R - g.origin[q]) / h;
      range[a][2 * q] = std::max(0, int(std::ceil(lo)));
      range[a][2 * q + 1] = std::min(g.dims[q] - 1, int(std::floor(hi)));
    }
    std::size_t len = 0;
    for (int q = 0; q < 3; ++q) len += std::max(0, range[a][2 * q + 1] - range[a][2 * q] + 1);
    off[a + 1] = off[a] + len;
  }
  std::vector<float> fac(off[na]);
#pragma omp parallel for schedule(static)
  for (long a = 0; a < long(na); ++a) {
    float* p = &fac[off[a]];
    const double amp = std::exp(-B * r[a] * r[a]);
    for (int q = 0; q < 3; ++q)
      for (int i = range[a][2 * q]; i <= range[a][2 * q + 1]; ++i) {
        const double d = g.origin[q] + i * h - c[a][q];
        *p++ = float(std::exp(B * d * d) * (q == 2 ? amp : 1.0));
      }
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < nz; ++k) {
    for (std::size_t a = 0; a < na; ++a) {
      const auto& rg = range[a];
      if (k < rg[4] || k > rg[5] || rg[1] < rg[0] || rg[3] < rg[2]) continue;
      const float* fx = &fac[off[a]];
      const float* fy = fx + (rg[1] - rg[0] + 1);
      const float* fz = fy + (rg[3] - rg[2] + 1);
      const float wz = fz[k - rg[4]];
      for (int j = rg[2]; j <= rg[3]; ++j) {
        const float wyz = wz * fy[j - rg[2]];
        float* row = &g.values[g.index(0, j, k)];
        for (int i = rg[0]; i <= rg[1]; ++i) row[i] += wyz * fx[i - rg[0]];
      }
    }
  }
  (void)nx;
  (void)ny;
}

}  // namespace gamer::detail
