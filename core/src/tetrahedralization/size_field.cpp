// The size field of tetrahedralize: the sources' sizes, their grading on a background mesh, and the two
// TetGen passes (see size_field.h).
#include "tetrahedralization/size_field.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

namespace gamer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double capped(double size, const SizeField& field) {
  return field.max_size ? std::min(size, *field.max_size) : size;
}

// The field on the points of a tetrahedral mesh whose first sources.size() points are the PLC's vertices:
// size(v) = min(max_size, min over the sources s of size(s) + (gradation - 1) d(s, v)), with d the shortest
// path along the mesh's edges (Dijkstra). d is at least the straight distance, so the field grows no faster
// than asked.
std::vector<double> graded_sizes(const tetgenio& mesh, const std::vector<double>& sources, const SizeField& field) {
  const std::size_t n = std::size_t(mesh.numberofpoints);
  const int* cells = mesh.tetrahedronlist;
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  // Compressed adjacency: an edge once per cell that holds it (Dijkstra does not mind the repeats).
  std::vector<std::size_t> start(n + 1, 0);
  for (int c = 0; c < mesh.numberoftetrahedra; ++c)
    for (const auto& e : kEdges) {
      ++start[std::size_t(cells[4 * c + e[0]]) + 1];
      ++start[std::size_t(cells[4 * c + e[1]]) + 1];
    }
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<int> next(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (int c = 0; c < mesh.numberoftetrahedra; ++c)
    for (const auto& e : kEdges) {
      const int a = cells[4 * c + e[0]], b = cells[4 * c + e[1]];
      next[fill[a]++] = b;
      next[fill[b]++] = a;
    }
  const double slope = field.gradation - 1.0;
  std::vector<double> size(n, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t v = 0; v < std::min(sources.size(), n); ++v)
    if (sources[v] < kInf) {
      size[v] = sources[v];
      queue.emplace(sources[v], int(v));
    }
  while (!queue.empty()) {
    const auto [s, v] = queue.top();
    queue.pop();
    if (s > size[v]) continue;
    const REAL* p = mesh.pointlist + 3 * v;
    for (std::size_t i = start[v]; i < start[v + 1]; ++i) {
      const int w = next[i];
      const REAL* q = mesh.pointlist + 3 * w;
      const double t = s + slope * std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                             (p[2] - q[2]) * (p[2] - q[2]));
      if (t < size[w]) {
        size[w] = t;
        queue.emplace(t, w);
      }
    }
  }
  for (double& s : size) s = capped(s, field);
  return size;
}

// TetGen's sizes of the first `count` points: TetGen compares a size with circumradii, and a regular
// tetrahedron of edge h has circumradius h sqrt(6)/4. A point no edge reaches (none in a closed PLC) gets
// TetGen's "no size", 0.
REAL* tetgen_sizes(const std::vector<double>& size, std::size_t count) {
  static const double kCircumradiusPerEdge = std::sqrt(6.0) / 4.0;
  auto* list = new REAL[count];
  for (std::size_t v = 0; v < count; ++v) list[v] = size[v] < kInf ? size[v] * kCircumradiusPerEdge : 0.0;
  return list;
}

void run_switches(const std::string& switches, tetgenio& in, tetgenio& out) {
  tetgenbehavior b;
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  if (!b.parse_commandline(sw.data())) throw 10;
  ::tetrahedralize(&b, &in, &out);
}

}  // namespace

std::vector<double> size_field_sources(const Plc& plc, const TetOptions& opt) {
  if (!opt.size_field) return {};
  const SizeField& field = *opt.size_field;
  const bool any_marked = std::any_of(plc.markers.begin(), plc.markers.end(), [](int m) { return m != kUnmarked; });
  std::vector<double> length_sum(plc.vertices.size(), 0.0);
  std::vector<int> incidences(plc.vertices.size(), 0);
  std::vector<bool> source(plc.vertices.size(), false);
  for (std::size_t f = 0; f < plc.faces.size(); ++f) {
    const bool marked = !any_marked || plc.markers[f] != kUnmarked;
    for (int k = 0; k < 3; ++k) {
      const Index a = plc.faces[f][k], b = plc.faces[f][(k + 1) % 3];
      const double len = (plc.vertices[a] - plc.vertices[b]).norm();
      // Seen from both faces of an edge: the mean is over edge-face incidences.
      length_sum[a] += len;
      length_sum[b] += len;
      ++incidences[a];
      ++incidences[b];
      if (marked) source[a] = source[b] = true;
    }
  }
  std::vector<double> sizes(plc.vertices.size(), kInf);
  for (std::size_t v = 0; v < sizes.size(); ++v)
    if (source[v]) sizes[v] = capped(field.surface_size.value_or(length_sum[v] / incidences[v]), field);
  return sizes;
}

void run_tetgen(tetgenbehavior& b, tetgenio& in, tetgenio& out, const TetOptions& opt,
                const std::vector<double>& sources) {
  if (!opt.size_field) {
    ::tetrahedralize(&b, &in, &out);
    return;
  }
  // The background mesh only carries the sizes. Its points: the PLC refined to TetGen's default ratio 2
  // (interior points at a fraction of the final count), on the kept surface, without the optimisation pass;
  // with Y they start with the PLC's, in order, as the sources do.
  tetgenio refined, background;
  run_switches("pzYQq2O0T" + round_trip_real(opt.epsilon), in, refined);
  // TetGen finds the background tetrahedron of a point by walking from a neighbour's (scoutpoint): in a
  // mesh with holes and concave sides the walk can leave it, and a flat tetrahedron (four coplanar points,
  // as on the planes of a voxel surface) fails its assertion, an abort in TetGen 1.5 while it refines. So
  // the background mesh is the Delaunay tetrahedralization of those points, each moved by at most 1e-7 of
  // the bounding-box diagonal (no four exactly coplanar), and of the corners of a box around them: convex,
  // without holes, the points in the same order. The sizes move with the points; the shift is far below
  // any size.
  tetgenio points;
  const int n = refined.numberofpoints;
  points.numberofpoints = n + 8;
  points.pointlist = new REAL[3 * std::size_t(points.numberofpoints)];
  REAL lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = hi[k] = refined.pointlist[k];
    for (int v = 1; v < n; ++v) {
      lo[k] = std::min(lo[k], refined.pointlist[3 * v + k]);
      hi[k] = std::max(hi[k], refined.pointlist[3 * v + k]);
    }
  }
  const REAL diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
  std::uint64_t state = 0x9E3779B97F4A7C15ull;  // a fixed sequence: the same mesh on every run
  for (int i = 0; i < 3 * n; ++i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double unit = double(state >> 11) / double(1ull << 53) - 0.5;  // in [-0.5, 0.5)
    points.pointlist[i] = refined.pointlist[i] + 2e-7 * diagonal * unit / std::sqrt(3.0);
  }
  for (int c = 0; c < 8; ++c)
    for (int k = 0; k < 3; ++k)
      points.pointlist[3 * (n + c) + k] = (c >> k) & 1 ? hi[k] + 0.1 * diagonal : lo[k] - 0.1 * diagonal;
  run_switches("zQ", points, background);
  const std::vector<double> size = graded_sizes(background, sources, *opt.size_field);
  in.numberofpointmtrs = 1;
  in.pointmtrlist = tetgen_sizes(size, std::size_t(in.numberofpoints));
  background.numberofpointmtrs = 1;
  background.pointmtrlist = tetgen_sizes(size, size.size());
  ::tetrahedralize(&b, &in, &out, nullptr, &background);
}

}  // namespace gamer
