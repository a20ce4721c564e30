// SAS field by splatting spheres, and the SES field from an exact Euclidean distance transform of the
// probe-centre region (samples outside the SAS), made exact near the SES by a local search of the SAS
// boundary (sphere points, circles of two spheres, points of three spheres).
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "molecules/molecule_fields.h"
#include "volumes/grid_tools.h"

namespace gamer::detail {

void sas_field(ScalarGrid& g, const std::vector<Vec3>& c, const std::vector<double>& r, double probe,
               std::vector<std::int32_t>* owner) {
  const double h = g.spacing.x();
  const float background = float(-3.0 * h);
  g.values.assign(g.size(), background);
  if (owner) owner->assign(g.size(), -1);
  const std::size_t na = c.size();
  const int nz = g.dims[2];
  std::vector<std::array<int, 6>> range(na);
  for (std::size_t a = 0; a < na; ++a) {
    const double R = r[a] + probe + 2.0 * h;
    for (int q = 0; q < 3; ++q) {
      range[a][2 * q] = std::max(0, int(std::ceil((c[a][q] - R - g.origin[q]) / h)));
      range[a][2 * q + 1] = std::min(g.dims[q] - 1, int(std::floor((c[a][q] + R - g.origin[q]) / h)));
    }
  }
  // Each plane is done by one thread, atoms in input order: the field and the owners (first atom wins
  // ties) do not depend on the thread count.
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < nz; ++k) {
    for (std::size_t a = 0; a < na; ++a) {
      const auto& rg = range[a];
      if (k < rg[4] || k > rg[5]) continue;
      const double R = r[a] + probe;
      const double dz = g.origin.z() + k * h - c[a].z();
      for (int j = rg[2]; j <= rg[3]; ++j) {
        const double dy = g.origin.y() + j * h - c[a].y();
        const double dyz = dy * dy + dz * dz;
        const std::size_t row0 = g.index(0, j, k);
        float* row = &g.values[row0];
        for (int i = rg[0]; i <= rg[1]; ++i) {
          const double dx = g.origin.x() + i * h - c[a].x();
          const float v = float(R - std::sqrt(dx * dx + dyz));
          if (v > row[i]) {
            row[i] = v;
            if (owner) (*owner)[row0 + i] = std::int32_t(a);
          }
        }
      }
    }
  }
}

namespace {
// Uniform cell grid (CSR) of the SAS spheres, for "is this point inside any sphere" queries. The cell
// size is the largest radius, so a point's spheres lie in its own and the 26 adjacent cells.
struct CellList {
  double cell;
  Vec3 lo;
  int n[3];
  std::vector<std::int32_t> start, items;
  CellList(const std::vector<Vec3>& c, double cell_size) : cell(cell_size) {
    lo = c[0];
    Vec3 hi = c[0];
    for (const auto& p : c) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    for (int q = 0; q < 3; ++q) n[q] = int((hi[q] - lo[q]) / cell) + 1;
    const std::size_t ncell = std::size_t(n[0]) * n[1] * n[2];
    start.assign(ncell + 1, 0);
    std::vector<std::size_t> of(c.size());
    for (std::size_t a = 0; a < c.size(); ++a) {
      of[a] = index_of(c[a]);
      ++start[of[a] + 1];
    }
    for (std::size_t k = 0; k < ncell; ++k) start[k + 1] += start[k];
    items.resize(c.size());
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t a = 0; a < c.size(); ++a) items[fill[of[a]]++] = std::int32_t(a);
  }
  std::size_t index_of(const Vec3& p) const {
    int q[3];
    for (int k = 0; k < 3; ++k) q[k] = std::clamp(int((p[k] - lo[k]) / cell), 0, n[k] - 1);
    return std::size_t(q[0]) + std::size_t(n[0]) * (q[1] + std::size_t(n[1]) * q[2]);
  }
  // Is p strictly inside some sphere (by more than eps)?
  bool inside(const Vec3& p, const std::vector<Vec3>& c, const std::vector<double>& R, double eps) const {
    int q[3];
    for (int k = 0; k < 3; ++k) q[k] = int(std::floor((p[k] - lo[k]) / cell));
    for (int z = std::max(q[2] - 1, 0); z <= std::min(q[2] + 1, n[2] - 1); ++z)
      for (int y = std::max(q[1] - 1, 0); y <= std::min(q[1] + 1, n[1] - 1); ++y)
        for (int x = std::max(q[0] - 1, 0); x <= std::min(q[0] + 1, n[0] - 1); ++x) {
          const std::size_t k = std::size_t(x) + std::size_t(n[0]) * (y + std::size_t(n[1]) * z);
          for (std::int32_t t = start[k]; t < start[k + 1]; ++t) {
            const std::int32_t a = items[t];
            if ((p - c[a]).squaredNorm() < (R[a] - eps) * (R[a] - eps)) return true;
          }
        }
    return false;
  }
};

// Points where three spheres meet (0 or 2).
int triple_points(const Vec3& c1, double r1, const Vec3& c2, double r2, const Vec3& c3, double r3, Vec3 out[2]) {
  const Vec3 ex0 = c2 - c1;
  const double d = ex0.norm();
  if (d < 1e-12) return 0;
  const Vec3 ex = ex0 / d;
  const double i = ex.dot(c3 - c1);
  Vec3 ey0 = c3 - c1 - i * ex;
  const double ny = ey0.norm();
  if (ny < 1e-12) return 0;
  const Vec3 ey = ey0 / ny;
  const Vec3 ez = ex.cross(ey);
  const double j = ey.dot(c3 - c1);
  const double x = (r1 * r1 - r2 * r2 + d * d) / (2 * d);
  const double y = (r1 * r1 - r3 * r3 + i * i + j * j) / (2 * j) - i * x / j;
  const double z2 = r1 * r1 - x * x - y * y;
  if (z2 < 0) return 0;
  const double z = std::sqrt(z2);
  out[0] = c1 + x * ex + y * ey + z * ez;
  out[1] = c1 + x * ex + y * ey - z * ez;
  return 2;
}
}  // namespace

void ses_from_sas(ScalarGrid& g, double probe, const std::vector<Vec3>& c, const std::vector<double>& r,
                  const std::vector<std::int32_t>& owner) {
  const double h = g.spacing.x();
  const std::size_t n = g.size();
  std::vector<std::uint8_t> outside(n);
  for (std::size_t i = 0; i < n; ++i) outside[i] = !(g.values[i] > 0.0f);
  std::vector<float> d2;
  std::vector<std::int64_t> src;
  distance_transform(g.dims, outside, d2, src);
  const std::int64_t nx = g.dims[0], ny = g.dims[1], nz = g.dims[2];
  std::vector<double> R(r.size());
  double rmax = 0;
  for (std::size_t a = 0; a < r.size(); ++a) {
    R[a] = r[a] + probe;
    rmax = std::max(rmax, R[a]);
  }
  const CellList cells(c, rmax);
  const double eps = 1e-9 * (1 + rmax);
  std::vector<float> out(n);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t z = 0; z < nz; ++z)
    for (std::int64_t y = 0; y < ny; ++y)
      for (std::int64_t x = 0; x < nx; ++x) {
        const std::int64_t i = x + nx * (y + ny * z);
        if (outside[i]) {
          out[i] = float(g.values[i] - probe);
          continue;
        }
        const Vec3 p = g.position(double(x), double(y), double(z));
        // Sources of the 26-neighbourhood: their owners' sphere points are points of the SAS boundary
        // (up to the sampling), hence upper bounds of the distance.
        double est = std::numeric_limits<double>::infinity();
        auto source_bound = [&](std::int64_t s) {
          const std::int32_t a = owner[s];
          if (a < 0) return;
          const std::int64_t sx = s % nx, sy = (s / nx) % ny, sz = s / (nx * ny);
          const Vec3 ps = g.position(double(sx), double(sy), double(sz));
          const Vec3 v = ps - c[a];
          const double vn = v.norm();
          const Vec3 b = vn > 0 ? Vec3(c[a] + R[a] * v / vn) : ps;
          est = std::min(est, (p - b).norm());
        };
        // Far from the SES (by the rough distance to the own source, minus that source's own distance
        // outside the SAS) the rough value is enough: only the sign matters there.
        if (src[i] < 0) {
          out[i] = float(h * (nx + ny + nz));
          continue;
        }
        const double rough = std::sqrt(double(d2[i])) * h - std::min(std::sqrt(3.0) * h, -double(g.values[src[i]]));
        if (rough < probe - 3.0 * h || rough > probe + 3.5 * h) {
          out[i] = float(rough - probe);
          continue;
        }
        std::int64_t seen_src[27];
        int nsrc = 0;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const std::int64_t X = x + dx, Y = y + dy, Z = z + dz;
              if (X < 0 || Y < 0 || Z < 0 || X >= nx || Y >= ny || Z >= nz) continue;
              const std::int64_t s = src[X + nx * (Y + ny * Z)];
              if (s < 0) continue;
              bool dup = false;
              for (int k = 0; k < nsrc; ++k) dup |= seen_src[k] == s;
              if (dup) continue;
              seen_src[nsrc++] = s;
              source_bound(s);
            }
        // Near the SES: candidate atoms = owners of the sources of the 5x5x5 neighbourhood.
        std::int32_t atoms[16], all[32];
        int na = 0, nall = 0;
        if (std::isfinite(est) && est > probe - 2.0 * h && est < probe + 2.5 * h) {
          for (int dz = -2; dz <= 2; ++dz)
            for (int dy = -2; dy <= 2; ++dy)
              for (int dx = -2; dx <= 2; ++dx) {
                const std::int64_t X = x + dx, Y = y + dy, Z = z + dz;
                if (X < 0 || Y < 0 || Z < 0 || X >= nx || Y >= ny || Z >= nz) continue;
                const std::int64_t s = src[X + nx * (Y + ny * Z)];
                if (s < 0 || owner[s] < 0) continue;
                const std::int32_t a = owner[s];
                bool seen = false;
                for (int k = 0; k < nall; ++k) seen |= all[k] == a;
                if (!seen && nall < 32) all[nall++] = a;
              }
        }
        // Every point of sphere a is at least |R_a - |p - c_a|| from p: keep only spheres that can
        // hold a point nearer than the current bound.
        for (int k = 0; k < nall; ++k) {
          const std::int32_t a = all[k];
          if (std::abs(R[a] - (p - c[a]).norm()) < est && na < 16) atoms[na++] = a;
        }
        if (!std::isfinite(est)) {  // no probe position anywhere near: deep inside
          out[i] = float(std::sqrt(double(d2[i])) * h - probe);
          if (!std::isfinite(out[i])) out[i] = float(h * (nx + ny + nz));
          continue;
        }
        if (na > 0) {
          double best = est;
          auto consider = [&](const Vec3& q) {
            const double d = (p - q).norm();
            if (d < best && !cells.inside(q, c, R, eps)) best = d;
          };
          // depth[k]: lower bound of the distance from p to any point of sphere k.
          double depth[16];
          for (int k = 0; k < na; ++k) {
            const Vec3 v = p - c[atoms[k]];
            const double vn = v.norm();
            depth[k] = std::abs(R[atoms[k]] - vn);
            if (vn > 0) consider(c[atoms[k]] + R[atoms[k]] * v / vn);
          }
          for (int k = 0; k < na; ++k) {
            if (depth[k] >= best) continue;
            for (int l = k + 1; l < na; ++l) {
              if (depth[l] >= best) continue;
              const Vec3& c1 = c[atoms[k]];
              const Vec3& c2 = c[atoms[l]];
              const double r1 = R[atoms[k]], r2 = R[atoms[l]];
              const Vec3 u0 = c2 - c1;
              const double d = u0.norm();
              if (d >= r1 + r2 || d <= std::abs(r1 - r2) || d == 0) continue;
              const Vec3 u = u0 / d;
              const double a = (d * d + r1 * r1 - r2 * r2) / (2 * d);
              const double rho = std::sqrt(std::max(0.0, r1 * r1 - a * a));
              const Vec3 m = c1 + a * u;
              Vec3 w = (p - m) - (p - m).dot(u) * u;
              const double wn = w.norm();
              if (wn > 1e-12) consider(m + rho * w / wn);
              for (int q = l + 1; q < na; ++q) {
                if (depth[q] >= best) continue;
                Vec3 t[2];
                const int nt = triple_points(c1, r1, c2, r2, c[atoms[q]], R[atoms[q]], t);
                for (int e = 0; e < nt; ++e) consider(t[e]);
              }
            }
          }
          est = best;
        }
        out[i] = float(est - probe);
      }
  g.values.swap(out);
}

}  // namespace gamer::detail
