// Surfaces of volumes: grey level at an isovalue, binary masks, label images; Gaussian pre-smoothing.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "gamer/error.h"
#include "gamer/volumes/volume.h"
#include "volumes/grid_tools.h"

namespace gamer {

void gaussian_smooth(ScalarGrid& g, double sigma) {
  if (!(sigma >= 0) || !std::isfinite(sigma)) throw MeshError("gaussian_smooth: sigma must be >= 0");
  if (sigma == 0) return;
  const std::int64_t dims[3] = {g.dims[0], g.dims[1], g.dims[2]};
  const std::int64_t strides[3] = {1, dims[0], dims[0] * dims[1]};
  for (int axis = 0; axis < 3; ++axis) {
    const double s = sigma / g.spacing[axis];
    const int radius = int(std::ceil(3 * s));
    if (radius < 1) continue;
    std::vector<double> w(2 * radius + 1);
    double sum = 0;
    for (int k = -radius; k <= radius; ++k) sum += w[k + radius] = std::exp(-0.5 * k * k / (s * s));
    for (auto& x : w) x /= sum;
    const std::int64_t len = dims[axis], stride = strides[axis];
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const std::int64_t lines = dims[a1] * dims[a2];
#pragma omp parallel
    {
      std::vector<float> in(len);
#pragma omp for schedule(static)
      for (std::int64_t l = 0; l < lines; ++l) {
        const std::int64_t start = (l % dims[a1]) * strides[a1] + (l / dims[a1]) * strides[a2];
        for (std::int64_t q = 0; q < len; ++q) in[q] = g.values[start + q * stride];
        for (std::int64_t q = 0; q < len; ++q) {
          double acc = 0;
          for (int k = -radius; k <= radius; ++k) {
            const std::int64_t t = std::clamp<std::int64_t>(q + k, 0, len - 1);
            acc += w[k + radius] * in[t];
          }
          g.values[start + q * stride] = float(acc);
        }
      }
    }
  }
}

namespace {
void check(const ScalarGrid& g) {
  for (int a = 0; a < 3; ++a)
    if (g.dims[a] < 1 || !(g.spacing[a] > 0))
      throw MeshError("volume_surface: grid needs positive size and spacing along every axis");
  if (g.values.size() != g.size())
    throw MeshError("volume_surface: grid has " + std::to_string(g.values.size()) + " values, expected " +
                    std::to_string(g.size()));
}

std::string dims_text(const std::array<int, 3>& d) {
  return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]);
}

std::string join_labels(const std::vector<int>& labels) {
  std::string s;
  for (int l : labels) s += (s.empty() ? "" : ", ") + std::to_string(l);
  return s;
}

// The non-zero labels of `input` (values rounded), for an error message only.
std::vector<int> labels_present(const ScalarGrid& input) {
  std::set<int> present;
  for (float v : input.values)
    if (std::isfinite(v) && std::lround(v) != 0) present.insert(int(std::lround(v)));
  return {present.begin(), present.end()};
}

// A label image with no labelled voxel, or with one, is readable but gives nothing worth meshing
// (an empty result, or a 24-triangle blob of half a voxel): say so, and what to check, instead of
// returning it. `l` holds the labels kept (the `requested` ones), `inside` of its voxels non-zero;
// the grid is scanned again only to word an error.
void check_labelled_voxels(const ScalarGrid& input, const LabelGrid& l, const std::vector<int>& requested,
                           std::size_t inside) {
  if (inside > 1) return;
  const std::string where = "the " + dims_text(l.dims) + " volume";
  if (inside == 0 && !requested.empty()) {
    const std::vector<int> present = labels_present(input);
    throw MeshError("volume_label_surfaces: none of the labels " + join_labels(requested) + " occurs in " + where +
                    (present.empty() ? std::string(" (it has no label at all)")
                                     : " (its labels: " + join_labels(present) + ")") +
                    "; ask for labels that occur, or for none to mesh them all");
  }
  if (inside == 0)
    throw MeshError("volume_label_surfaces: no voxel of " + where +
                    " carries a label (every value rounds to 0): nothing to mesh; check that this is the "
                    "label image, or mesh a grey-level image with mode \"isovalue\" or \"threshold\"");
  const std::size_t first = std::size_t(std::find_if(l.values.begin(), l.values.end(), [](int v) { return v != 0; }) -
                                        l.values.begin());
  const std::size_t nx = std::size_t(l.dims[0]), ny = std::size_t(l.dims[1]);
  throw MeshError("volume_label_surfaces: only one voxel of " + where + " carries a label (label " +
                  std::to_string(l.values[first]) + " at voxel (" + std::to_string(first % nx) + ", " +
                  std::to_string(first / nx % ny) + ", " + std::to_string(first / (nx * ny)) +
                  ")): its surface would be a 24-triangle blob of half a voxel, too coarse to mesh; check "
                  "the volume's dimensions (raw files: dims) and labels, or resample it finer");
}
}  // namespace

SurfaceArrays volume_surface(const ScalarGrid& input, const VolumeSurfaceOptions& o, VolumeSurfaceStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](double f, const char* msg) {
    if (o.progress && !o.progress(f, msg)) throw Cancelled();
  };
  check(input);
  if (o.mode == VolumeMode::kLabels)
    throw MeshError("volume_surface: label images give one surface per label; use volume_label_surfaces");
  if (!(o.smooth_sigma >= 0)) throw MeshError("volume_surface: smooth_sigma must be >= 0");
  if (o.mode == VolumeMode::kIsovalue && !std::isfinite(o.isovalue))
    throw MeshError("volume_surface: isovalue must be finite");
  report(0.0, "classifying");
  const std::size_t n = input.size();
  SurfaceArrays s;
  ContourStats cs;
  std::vector<double> cavities;
  const double voxel = input.spacing.prod();
  std::size_t inside_count = 0;
  if (o.mode == VolumeMode::kMask && o.smooth_sigma == 0) {
    Grid3<std::uint8_t> m;
    m.dims = input.dims;
    m.spacing = input.spacing;
    m.origin = input.origin;
    m.values.resize(n);
    for (std::size_t i = 0; i < n; ++i) m.values[i] = input.values[i] != 0;
    if (!o.keep_cavities) {
      report(0.2, "cavities");
      const auto counts = detail::find_cavities(m.dims, m.values, true);
      for (auto c : counts) cavities.push_back(double(c) * voxel);
    }
    report(0.4, "contouring");
    s = contour_mask(m, &cs);
  } else {
    // Grey level (or a smoothed mask at 0.5).
    const ScalarGrid* g = &input;
    ScalarGrid work;
    double iso = o.isovalue;
    bool above = o.inside_above;
    if (o.mode == VolumeMode::kMask || o.smooth_sigma > 0) {
      work = input;
      if (o.mode == VolumeMode::kMask) {
        for (auto& v : work.values) v = v != 0 ? 1.0f : 0.0f;
        iso = 0.5;
        above = true;
      }
      report(0.1, "smoothing");
      gaussian_smooth(work, o.smooth_sigma);
      g = &work;
    }
    const float fiso = float(iso);
    if (!o.keep_cavities) {
      std::vector<std::uint8_t> inside(n);
      for (std::size_t i = 0; i < n; ++i) inside[i] = above ? g->values[i] >= fiso : g->values[i] <= fiso;
      report(0.3, "cavities");
      std::vector<std::uint8_t> cav;
      const auto counts = detail::find_cavities(g->dims, inside, false, &cav);
      for (auto c : counts) cavities.push_back(double(c) * voxel);
      if (!counts.empty()) {
        if (g == &input) {
          work = input;
          g = &work;
        }
        for (std::size_t i = 0; i < n; ++i)
          if (cav[i]) work.values[i] = fiso;
      }
    }
    report(0.4, "contouring");
    s = contour_grid(*g, ContourOptions{iso, above}, &cs);
  }
  inside_count = cs.inside_samples;
  // Kept cavities: their surfaces are the inward-facing components; their volumes are exact.
  if (o.keep_cavities) cavities = detail::inward_component_volumes(s);
  if (o.marker != kUnmarked) s.markers.assign(s.faces.size(), o.marker);
  if (stats) {
    stats->dims = input.dims;
    stats->spacing = input.spacing;
    stats->inside_voxels = inside_count;
    stats->voxel_volume = double(inside_count) * voxel;
    stats->vertices = s.vertices.size();
    stats->faces = s.faces.size();
    stats->components = cs.components;
    stats->cavity_volumes = cavities;
    stats->volume = signed_volume(s);
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  report(1.0, "done");
  return s;
}

LabelSurface volume_label_surfaces(const ScalarGrid& input, const VolumeSurfaceOptions& o, VolumeSurfaceStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  check(input);
  if (o.smooth_sigma != 0) throw MeshError("volume_label_surfaces: smoothing does not apply to label images");
  if (o.progress && !o.progress(0.0, "labels")) throw Cancelled();
  LabelGrid l;
  l.dims = input.dims;
  l.spacing = input.spacing;
  l.origin = input.origin;
  l.values.resize(input.size());
  std::size_t inside = 0;
  for (std::size_t i = 0; i < input.size(); ++i) {
    const float v = input.values[i];
    std::int32_t lab = std::isfinite(v) ? std::int32_t(std::lround(v)) : 0;
    if (!o.labels.empty() && std::find(o.labels.begin(), o.labels.end(), lab) == o.labels.end()) lab = 0;
    l.values[i] = lab;
    inside += lab != 0;
  }
  check_labelled_voxels(input, l, o.labels, inside);
  if (o.progress && !o.progress(0.2, "contouring")) throw Cancelled();
  LabelContourStats ls;
  LabelSurface out = contour_labels(l, &ls);
  if (stats) {
    stats->dims = input.dims;
    stats->spacing = input.spacing;
    stats->inside_voxels = inside;
    stats->voxel_volume = double(inside) * input.spacing.prod();
    stats->vertices = out.surface.vertices.size();
    stats->faces = out.surface.faces.size();
    stats->components = 0;
    face_components(out.surface, &stats->components);
    stats->cavity_volumes.clear();
    stats->volume = 0;
    for (int lab : out.labels) stats->volume += signed_volume(label_surface(out, lab));
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  if (o.progress && !o.progress(1.0, "done")) throw Cancelled();
  return out;
}

}  // namespace gamer
