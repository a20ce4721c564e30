#pragma once
// Mesh quality and topology summaries: what the Mesh Quality panel and pygamer.report() show.
//
// Definitions (docs/analysis.md has the user-facing version):
//   * angles: interior angles of every face, in degrees;
//   * aspect ratio of a face: longest edge / (2 sqrt(3) inradius), inradius = 2 area / perimeter.
//     It is 1 for an equilateral triangle and grows without bound as a face degenerates (+inf for a
//     zero-area face). (The "edge ratio over inradius" measure of Knupp/Verdict, normalised to 1.)
//   * valence of a vertex: number of edges at it; a "wagon wheel" has valence >= wagon_wheel_valence;
//   * degenerate edge: length <= tolerance * mean edge length; degenerate face: smallest altitude
//     (2 area / longest edge) <= tolerance * mean edge length (tolerance relative to the mesh scale).
//   * Betti numbers of each connected component (numbers over the rationals), from the Euler
//     characteristic chi = V - E + F by Euler-Poincare, chi = b0 - b1 + b2, with b0 = 1 and
//     b2 = 1 for a closed orientable component, 0 otherwise (exact for manifold components; a
//     non-manifold component can have a larger b2, e.g. three discs glued along a circle);
//     b1 = b0 + b2 - chi. Genus of an orientable manifold component with L boundary loops:
//     g = (2 - chi - L) / 2 (closed: b1 = 2g). Boundary loops are counted as connected components
//     of the boundary-edge graph.
// Index conventions: the SurfaceArrays overloads report vertex/face rows and edges as (row, row);
// the SurfaceMesh overloads report handles.
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "gamer/mesh/geometry.h"
#include "gamer/mesh/mesh_arrays.h"
#include "gamer/mesh/surface_mesh.h"

namespace gamer {

struct QualityOptions {
  double min_angle_deg = 15.0;         // angles below this are counted; faces having one are listed
  double max_angle_deg = 150.0;        // angles above this are counted; faces having one are listed
  int wagon_wheel_valence = 8;         // vertices with at least this many edges are listed
  double degeneracy_tolerance = 1e-4;  // x mean edge length, for degenerate edges and faces
  double angle_bin_deg = 5.0;          // width of the angle histogram bins over [0, 180]
  int histogram_bins = 20;             // bins of the edge-length, area and aspect-ratio histograms
  double aspect_ratio_histogram_max = 10.0;  // aspect-ratio histogram spans [1, this]; more goes to `above`
};

// Equal-width bins over [lo, hi]; values outside are counted in below / above (NaN is ignored).
struct Histogram {
  double lo = 0, hi = 1;
  std::vector<std::size_t> counts;
  std::size_t below = 0, above = 0;
  double bin_width() const { return counts.empty() ? 0.0 : (hi - lo) / double(counts.size()); }
};
Histogram make_histogram(const std::vector<double>& values, double lo, double hi, int bins);

struct Summary {
  double min = 0, max = 0, mean = 0;
  std::size_t count = 0;
};
// Min, max, mean over the finite values.
Summary summarize(const std::vector<double>& values);

struct QualityReport {
  std::size_t vertices = 0, edges = 0, faces = 0;
  // Per face (rows/handles in `face_ids` order): the three angles (degrees), area, aspect ratio.
  std::vector<Index> face_ids;
  std::vector<std::array<double, 3>> angles_deg;
  std::vector<double> areas, aspect_ratios;
  // Per edge: its two vertices and its length.
  std::vector<std::array<Index, 2>> edge_list;
  std::vector<double> edge_lengths;
  Summary angle, area, aspect_ratio, edge_length;
  Histogram angle_histogram, area_histogram, aspect_ratio_histogram, edge_length_histogram;
  std::size_t angles_below_min = 0, angles_above_max = 0;
  std::vector<Index> faces_below_min_angle, faces_above_max_angle;
  // valence_counts[k] = number of vertices with k edges (isolated vertices have 0).
  std::vector<std::size_t> valence_counts;
  std::vector<Index> wagon_wheels;
  std::vector<Index> degenerate_faces;
  std::vector<std::array<Index, 2>> degenerate_edges;
  double degeneracy_length = 0;  // the absolute threshold used: tolerance * mean edge length
  // Geometry.
  double surface_area = 0, volume = 0;  // signed volume (divergence theorem)
  Vec3 area_centroid = Vec3::Zero();    // area-weighted centroid of the faces
  Vec3 volume_centroid = Vec3::Zero();  // centroid of the enclosed solid (meaningful when closed)
  BoundingBox bounding_box;
};

// Throws MeshError naming the face for an index out of range.
QualityReport mesh_quality(const SurfaceArrays& arrays, const QualityOptions& options = {});
QualityReport mesh_quality(const SurfaceMesh& mesh, const QualityOptions& options = {});

struct ComponentTopology {
  std::size_t vertices = 0, edges = 0, faces = 0;
  long long euler_characteristic = 0;
  std::size_t boundary_loops = 0;
  bool closed = true, orientable = true, manifold = true;
  std::array<long long, 3> betti{0, 0, 0};
  long long genus = -1;  // -1 when undefined (non-orientable or non-manifold component)
};

// The solid check (topology() from surface_mesh.h) plus components, Betti numbers and genus.
struct TopologySummary {
  TopologyReport solid;  // boundary / non-manifold / inconsistent edges, non-manifold vertices
  std::vector<ComponentTopology> components;
  std::vector<Index> component_of_face;  // per live face handle (kInvalidIndex for dead slots)
  std::array<long long, 3> betti{0, 0, 0};  // sums over components
  long long genus = 0;                      // sum over the components where defined
  std::size_t boundary_loops = 0;
  bool is_solid() const { return solid.closed() && solid.manifold() && solid.consistently_oriented(); }
};
TopologySummary topology_summary(const SurfaceMesh& mesh);

}  // namespace gamer
