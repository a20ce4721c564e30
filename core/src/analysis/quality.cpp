// Mesh quality metrics (quality.h). Everything is computed on arrays with per-face/per-edge parallel
// loops whose results are written to their own slots, then reduced in a fixed order, so results do
// not depend on the number of threads.
#include "gamer/analysis/quality.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <parallel/algorithm>
#include <string>

#include "gamer/error.h"

namespace gamer {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

void check_faces(const SurfaceArrays& a, const char* who) {
  for (std::size_t f = 0; f < a.faces.size(); ++f)
    for (Index v : a.faces[f])
      if (v >= a.vertices.size())
        throw MeshError(std::string(who) + ": face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                        " but there are only " + std::to_string(a.vertices.size()) + " vertices");
}
}  // namespace

Histogram make_histogram(const std::vector<double>& values, double lo, double hi, int bins) {
  Histogram h;
  h.lo = lo;
  h.hi = hi > lo ? hi : lo + 1.0;
  h.counts.assign(static_cast<std::size_t>(std::max(1, bins)), 0);
  const double scale = double(h.counts.size()) / (h.hi - h.lo);
  for (double x : values) {
    if (std::isnan(x)) continue;
    if (x < h.lo) {
      ++h.below;
    } else if (x > h.hi) {
      ++h.above;
    } else {
      auto k = static_cast<std::size_t>((x - h.lo) * scale);
      if (k >= h.counts.size()) k = h.counts.size() - 1;  // x == hi goes to the last bin
      ++h.counts[k];
    }
  }
  return h;
}

Summary summarize(const std::vector<double>& values) {
  Summary s;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -std::numeric_limits<double>::infinity();
  double total = 0;
  for (double x : values) {
    if (!std::isfinite(x)) continue;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
    total += x;
    ++s.count;
  }
  if (s.count == 0) return Summary{};
  s.mean = total / double(s.count);
  return s;
}

QualityReport mesh_quality(const SurfaceArrays& arrays, const QualityOptions& o) {
  check_faces(arrays, "mesh_quality");
  if (!(o.degeneracy_tolerance >= 0)) throw InvalidArgument("mesh_quality: degeneracy_tolerance must be >= 0, got " + std::to_string(o.degeneracy_tolerance));
  if (o.wagon_wheel_valence < 1) throw InvalidArgument("mesh_quality: wagon_wheel_valence must be >= 1, got " + std::to_string(o.wagon_wheel_valence));
  if (!(o.angle_bin_deg > 0 && o.angle_bin_deg <= 180)) throw InvalidArgument("mesh_quality: angle_bin_deg must be in (0, 180], got " + std::to_string(o.angle_bin_deg));
  const auto& V = arrays.vertices;
  const auto& F = arrays.faces;
  const std::ptrdiff_t nf = static_cast<std::ptrdiff_t>(F.size());
  QualityReport r;
  r.vertices = V.size();
  r.faces = F.size();
  r.face_ids.resize(F.size());
  std::iota(r.face_ids.begin(), r.face_ids.end(), Index(0));
  r.angles_deg.resize(F.size());
  r.areas.resize(F.size());
  r.aspect_ratios.resize(F.size());
  std::vector<double> longest(F.size());
  // Geometry sums per fixed chunk of faces, added in chunk order: the result does not depend on the
  // number of threads (and no per-face moment arrays are needed).
  constexpr std::ptrdiff_t kChunk = 8192;
  const std::ptrdiff_t n_chunks = (nf + kChunk - 1) / kChunk;
  std::vector<Vec3> chunk_am(static_cast<std::size_t>(n_chunks), Vec3::Zero()),
      chunk_vm(static_cast<std::size_t>(n_chunks), Vec3::Zero());
  std::vector<double> chunk_area(static_cast<std::size_t>(n_chunks), 0.0), chunk_v6(static_cast<std::size_t>(n_chunks), 0.0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ch = 0; ch < n_chunks; ++ch)
  for (std::ptrdiff_t f = ch * kChunk; f < std::min(nf, (ch + 1) * kChunk); ++f) {
    const Vec3 &a = V[F[f][0]], &b = V[F[f][1]], &c = V[F[f][2]];
    r.angles_deg[f] = {corner_angle(a, b, c) * kDeg, corner_angle(b, c, a) * kDeg, corner_angle(c, a, b) * kDeg};
    const double area = 0.5 * area_vector(a, b, c).norm();
    const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
    const double lmax = std::max({la, lb, lc}), perimeter = la + lb + lc;
    r.areas[f] = area;
    longest[f] = lmax;
    // inradius = 2A / perimeter; aspect = lmax / (2 sqrt(3) inradius) = lmax * perimeter / (4 sqrt(3) A).
    r.aspect_ratios[f] = area > 0 ? lmax * perimeter / (4.0 * std::sqrt(3.0) * area)
                                  : std::numeric_limits<double>::infinity();
    const double v6 = a.dot(b.cross(c));
    chunk_area[ch] += area;
    chunk_am[ch] += area * (a + b + c) / 3.0;
    chunk_v6[ch] += v6;
    chunk_vm[ch] += v6 * (a + b + c) / 4.0;
  }

  // Unique edges by sorting the 3 m edge keys (integers: the order is unique, the parallel sort
  // is deterministic).
  std::vector<std::uint64_t> keys(3 * F.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      Index u = F[f][k], w = F[f][(k + 1) % 3];
      if (u > w) std::swap(u, w);
      keys[3 * f + k] = (std::uint64_t(u) << 32) | w;
    }
  __gnu_parallel::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  r.edges = keys.size();
  r.edge_list.resize(keys.size());
  r.edge_lengths.resize(keys.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t e = 0; e < static_cast<std::ptrdiff_t>(keys.size()); ++e) {
    const Index u = static_cast<Index>(keys[e] >> 32), w = static_cast<Index>(keys[e] & 0xffffffffu);
    r.edge_list[e] = {u, w};
    r.edge_lengths[e] = (V[u] - V[w]).norm();
  }

  // Summaries and histograms.
  // The angles as one flat array (std::array<double, 3> is three contiguous doubles).
  static_assert(sizeof(std::array<double, 3>) == 3 * sizeof(double));
  const std::vector<double> angles(r.angles_deg.empty() ? nullptr : r.angles_deg.front().data(),
                                   r.angles_deg.empty() ? nullptr : r.angles_deg.front().data() + 3 * F.size());
  r.angle = summarize(angles);
  r.area = summarize(r.areas);
  r.aspect_ratio = summarize(r.aspect_ratios);
  r.edge_length = summarize(r.edge_lengths);
  r.angle_histogram = make_histogram(angles, 0.0, 180.0, static_cast<int>(std::lround(180.0 / o.angle_bin_deg)));
  r.area_histogram = make_histogram(r.areas, r.area.min, r.area.max, o.histogram_bins);
  r.edge_length_histogram = make_histogram(r.edge_lengths, r.edge_length.min, r.edge_length.max, o.histogram_bins);
  r.aspect_ratio_histogram = make_histogram(r.aspect_ratios, 1.0, o.aspect_ratio_histogram_max, o.histogram_bins);

  for (std::size_t f = 0; f < F.size(); ++f) {
    bool small = false, large = false;
    for (double a : r.angles_deg[f]) {
      if (a < o.min_angle_deg) {
        ++r.angles_below_min;
        small = true;
      }
      if (a > o.max_angle_deg) {
        ++r.angles_above_max;
        large = true;
      }
    }
    if (small) r.faces_below_min_angle.push_back(static_cast<Index>(f));
    if (large) r.faces_above_max_angle.push_back(static_cast<Index>(f));
  }

  // Valence.
  std::vector<Index> valence(V.size(), 0);
  for (const auto& e : r.edge_list) {
    ++valence[e[0]];
    ++valence[e[1]];
  }
  Index vmax = 0;
  for (Index k : valence) vmax = std::max(vmax, k);
  r.valence_counts.assign(vmax + 1, 0);
  for (std::size_t v = 0; v < V.size(); ++v) {
    ++r.valence_counts[valence[v]];
    if (valence[v] >= static_cast<Index>(o.wagon_wheel_valence)) r.wagon_wheels.push_back(static_cast<Index>(v));
  }

  // Degeneracy relative to the mean edge length.
  r.degeneracy_length = o.degeneracy_tolerance * r.edge_length.mean;
  for (std::size_t e = 0; e < r.edge_list.size(); ++e)
    if (r.edge_lengths[e] <= r.degeneracy_length) r.degenerate_edges.push_back(r.edge_list[e]);
  for (std::size_t f = 0; f < F.size(); ++f) {
    const double altitude = longest[f] > 0 ? 2.0 * r.areas[f] / longest[f] : 0.0;
    if (altitude <= r.degeneracy_length) r.degenerate_faces.push_back(static_cast<Index>(f));
  }

  // Geometry (fixed-order sums).
  double v6 = 0;
  Vec3 am = Vec3::Zero(), vm = Vec3::Zero();
  for (std::ptrdiff_t ch = 0; ch < n_chunks; ++ch) {
    r.surface_area += chunk_area[ch];
    am += chunk_am[ch];
    v6 += chunk_v6[ch];
    vm += chunk_vm[ch];
  }
  r.volume = v6 / 6.0;
  if (r.surface_area > 0) r.area_centroid = am / r.surface_area;
  if (v6 != 0) r.volume_centroid = vm / v6;
  for (const auto& t : F)
    for (Index v : t) {
      r.bounding_box.lo = r.bounding_box.lo.cwiseMin(V[v]);
      r.bounding_box.hi = r.bounding_box.hi.cwiseMax(V[v]);
    }
  return r;
}

QualityReport mesh_quality(const SurfaceMesh& mesh, const QualityOptions& options) {
  std::vector<Index> vertex_of_row;
  QualityReport r = mesh_quality(to_arrays(mesh, &vertex_of_row), options);
  std::vector<Index> face_of_row;
  face_of_row.reserve(mesh.size<2>());
  mesh.for_each<2>([&](FaceId f) { face_of_row.push_back(f.index); });
  auto map_faces = [&](std::vector<Index>& v) {
    for (Index& f : v) f = face_of_row[f];
  };
  auto map_edges = [&](std::vector<std::array<Index, 2>>& v) {
    for (auto& e : v) {
      e = {vertex_of_row[e[0]], vertex_of_row[e[1]]};
      if (e[0] > e[1]) std::swap(e[0], e[1]);
    }
  };
  map_faces(r.face_ids);
  map_faces(r.faces_below_min_angle);
  map_faces(r.faces_above_max_angle);
  map_faces(r.degenerate_faces);
  map_edges(r.edge_list);
  map_edges(r.degenerate_edges);
  for (Index& v : r.wagon_wheels) v = vertex_of_row[v];
  return r;
}

}  // namespace gamer
