// Exact Euclidean distance transform and cavity search on sample grids (see grid_tools.h).
#include "volumes/grid_tools.h"

#include <string>

#include "gamer/error.h"

#include <algorithm>
#include <deque>
#include <limits>

#include <Eigen/Geometry>

namespace gamer::detail {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// Lower envelope of parabolas (q - v)^2 + f(v) over one line (Felzenszwalb & Huttenlocher, Alg. 1).
void dt_line(int n, const float* f, const std::int64_t* src, float* d, std::int64_t* out, int* v, double* z) {
  int k = -1;
  // The envelope restarts with parabola q alone (the first finite one, or one below all kept).
  const auto start_at = [&](int q) {
    k = 0;
    v[0] = q;
    z[0] = -std::numeric_limits<double>::infinity();
    z[1] = std::numeric_limits<double>::infinity();
  };
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      start_at(q);
      continue;
    }
    double s;
    while (true) {
      const int p = v[k];
      s = ((double(f[q]) + double(q) * q) - (double(f[p]) + double(p) * p)) / (2.0 * q - 2.0 * p);
      if (s <= z[k]) {
        if (--k < 0) break;
      } else {
        break;
      }
    }
    if (k < 0) {
      start_at(q);
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) {
      d[q] = kInf;
      out[q] = -1;
    }
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = double(q) - v[j];
    d[q] = float(dq * dq + f[v[j]]);
    out[q] = src[v[j]];
  }
}
}  // namespace

void distance_transform(const std::array<int, 3>& dims, const std::vector<std::uint8_t>& source,
                        std::vector<float>& dist2, std::vector<std::int64_t>& nearest) {
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  const std::size_t n = std::size_t(nx * ny * nz);
  dist2.assign(n, kInf);
  nearest.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (source[i]) {
      dist2[i] = 0;
      nearest[i] = std::int64_t(i);
    }
  const std::int64_t strides[3] = {1, nx, nx * ny};
  for (int axis = 0; axis < 3; ++axis) {
    const std::int64_t len = dims[axis], stride = strides[axis];
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const std::int64_t n1 = dims[a1], n2 = dims[a2];
    const std::int64_t lines = n1 * n2;
#pragma omp parallel
    {
      std::vector<float> f(len), d(len);
      std::vector<std::int64_t> s(len), o(len);
      std::vector<int> v(len);
      std::vector<double> z(len + 1);
#pragma omp for schedule(static)
      for (std::int64_t l = 0; l < lines; ++l) {
        const std::int64_t i1 = l % n1, i2 = l / n1;
        const std::int64_t start = i1 * strides[a1] + i2 * strides[a2];
        for (std::int64_t q = 0; q < len; ++q) {
          f[q] = dist2[start + q * stride];
          s[q] = nearest[start + q * stride];
        }
        dt_line(int(len), f.data(), s.data(), d.data(), o.data(), v.data(), z.data());
        for (std::int64_t q = 0; q < len; ++q) {
          dist2[start + q * stride] = d[q];
          nearest[start + q * stride] = o[q];
        }
      }
    }
  }
}

std::vector<std::size_t> find_cavities(const std::array<int, 3>& dims, std::vector<std::uint8_t>& inside,
                                       bool fill, std::vector<std::uint8_t>* cavity_mask) {
  // Padded copy (one layer of "exterior" around the grid): 0 = unvisited outside, 1 = inside or
  // reached from the exterior, 2 = cavity. Neighbour offsets need no bounds checks.
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  const std::int64_t px = nx + 2, py = ny + 2, pz = nz + 2;
  const std::size_t n = std::size_t(nx * ny * nz);
  if (px * py * pz >= (std::int64_t(1) << 32))
    throw MeshError("cavity search: grid of " + std::to_string(n) + " samples is too large (limit 2^32 with padding)");
  std::vector<std::uint8_t> mark(std::size_t(px * py * pz), 1);
#pragma omp parallel for schedule(static)
  for (std::int64_t z = 0; z < nz; ++z)
    for (std::int64_t y = 0; y < ny; ++y) {
      const std::uint8_t* src = &inside[std::size_t(nx * (y + ny * z))];
      std::uint8_t* dst = &mark[std::size_t(1 + px * (y + 1 + py * (z + 1)))];
      for (std::int64_t x = 0; x < nx; ++x) dst[x] = src[x] ? 1 : 0;
    }
  const std::int64_t off[14] = {1, -1, px, -px, px * py, -px * py, 1 + px, -1 - px, 1 + px * py, -1 - px * py,
                                px + px * py, -px - px * py, 1 + px + px * py, -1 - px - px * py};
  std::vector<std::uint32_t> stack;
  auto flood = [&](std::int64_t seed, std::uint8_t value) {
    std::size_t count = 0;
    stack.clear();
    stack.push_back(std::uint32_t(seed));
    mark[seed] = value;
    while (!stack.empty()) {
      const std::int64_t i = stack.back();
      stack.pop_back();
      ++count;
      for (std::int64_t d : off) {
        const std::int64_t j = i + d;
        if (mark[j] == 0) {
          mark[j] = value;
          stack.push_back(std::uint32_t(j));
        }
      }
    }
    return count;
  };
  // Exterior: unvisited samples next to the padding layer, i.e. on the grid border.
  auto padded = [&](std::int64_t x, std::int64_t y, std::int64_t z) { return (x + 1) + px * ((y + 1) + py * (z + 1)); };
  for (std::int64_t z = 0; z < nz; ++z)
    for (std::int64_t y = 0; y < ny; ++y) {
      const bool face = z == 0 || z == nz - 1 || y == 0 || y == ny - 1;
      for (std::int64_t x = 0; x < nx; x += (face || x == nx - 1) ? 1 : nx - 1) {
        const std::int64_t i = padded(x, y, z);
        if (mark[i] == 0) flood(i, 1);
      }
    }
  std::vector<std::size_t> counts;
  for (std::int64_t z = 0; z < nz; ++z)
    for (std::int64_t y = 0; y < ny; ++y)
      for (std::int64_t x = 0; x < nx; ++x) {
        const std::int64_t i = padded(x, y, z);
        if (mark[i] == 0) counts.push_back(flood(i, 2));
      }
  if (cavity_mask || fill) {
    if (cavity_mask) cavity_mask->assign(n, 0);
    for (std::int64_t z = 0; z < nz; ++z)
      for (std::int64_t y = 0; y < ny; ++y)
        for (std::int64_t x = 0; x < nx; ++x) {
          if (mark[padded(x, y, z)] != 2) continue;
          const std::size_t i = std::size_t(x + nx * (y + ny * z));
          if (cavity_mask) (*cavity_mask)[i] = 1;
          if (fill) inside[i] = 1;
        }
  }
  std::sort(counts.rbegin(), counts.rend());
  return counts;
}

std::vector<double> inward_component_volumes(const SurfaceArrays& s) {
  int n = 0;
  const auto comp = face_components(s, &n);
  std::vector<double> vol(n, 0.0);
  for (std::size_t f = 0; f < s.faces.size(); ++f)
    vol[comp[f]] += s.vertices[s.faces[f][0]].dot(s.vertices[s.faces[f][1]].cross(s.vertices[s.faces[f][2]])) / 6.0;
  std::vector<double> out;
  for (double v : vol)
    if (v < 0) out.push_back(-v);
  std::sort(out.rbegin(), out.rend());
  return out;
}

double surface_area(const SurfaceArrays& s) {
  double a = 0;
  for (const auto& f : s.faces)
    a += 0.5 * (s.vertices[f[1]] - s.vertices[f[0]]).cross(s.vertices[f[2]] - s.vertices[f[0]]).norm();
  return a;
}

}  // namespace gamer::detail
