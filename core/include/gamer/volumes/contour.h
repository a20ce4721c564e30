#pragma once
// Contouring of sampled 3D fields into closed, manifold, consistently oriented triangle surfaces.
//
// Method: marching tetrahedra on the Freudenthal (Kuhn) triangulation of the sample lattice: every
// cube of 8 samples is split into the 6 tetrahedra around its main diagonal (0,0,0)-(1,1,1). All cubes
// are split the same way, so neighbouring cubes agree on their shared face diagonals and the result is
// one triangulation of space (H. Freudenthal, Ann. Math. 43, 1942; A. Doi & A. Koide, IEICE Trans. E74,
// 1991 for marching tetrahedra). The level set of the piecewise-linear interpolant at a value no sample
// takes is a closed PL 2-manifold, so no ambiguity rule is needed.
//
// * A sample is "inside" when value >= isovalue (values equal to the isovalue count as inside, always).
//   The crossing point on an edge is linearly interpolated and kept at least 1e-3 of the edge length
//   away from both samples, so every output vertex lies strictly inside its own lattice edge: no two
//   vertices coincide and no vertex sits on a sample.
// * The grid is treated as surrounded by one layer of outside samples, so the surface never reaches the
//   border: an inside region touching the border is closed half a sample spacing beyond it.
// * Faces wind counter-clockwise seen from outside (normals point from inside to outside samples).
//
// Label images (multi-material): each sample carries an integer label (0 = background). Edges whose two
// samples carry different labels get a vertex at their midpoint. Tetrahedra with two labels are
// triangulated as above; tetrahedra with three or four labels get a vertex at the centroid of every
// face with three labels and one at the tetrahedron's centroid, and each face curve is coned to it
// (the barycentric partition used for non-manifold implicit surfaces, J. Bloomenthal & K. Ferguson,
// SIGGRAPH 1995). Every interface between two labels is emitted once and shared by both, with the same
// vertices, so a tetrahedralization of the labelled domains conforms to it.
//
// Results do not depend on the number of OpenMP threads.
#include <array>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/types.h"

namespace gamer {

// A regular grid of samples. Sample (i, j, k) sits at origin + (i*sx, j*sy, k*sz) and is stored at
// values[i + nx*(j + ny*k)] (x fastest, as in MRC maps and TIFF stacks).
template <class T>
struct Grid3 {
  std::array<int, 3> dims{0, 0, 0};  // nx, ny, nz
  Vec3 origin = Vec3::Zero();        // position of sample (0,0,0)
  Vec3 spacing = Vec3::Ones();       // sample spacing along x, y, z (all > 0)
  std::vector<T> values;             // nx*ny*nz samples

  std::size_t size() const { return std::size_t(dims[0]) * dims[1] * dims[2]; }
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims[0]) * (std::size_t(j) + std::size_t(dims[1]) * k);
  }
  Vec3 position(double i, double j, double k) const {
    return origin + Vec3(i * spacing.x(), j * spacing.y(), k * spacing.z());
  }
};
using ScalarGrid = Grid3<float>;
using LabelGrid = Grid3<std::int32_t>;

struct ContourOptions {
  double isovalue = 0.0;  // samples with value >= isovalue are inside
  // false: inside is value <= isovalue instead (e.g. for distance fields that are negative inside).
  bool inside_above = true;
  // Each vertex sits on a lattice edge at the interpolated crossing t in (0, 1), clamped to
  // [edge_margin, 1 - edge_margin]. A crossing near a sample gives the triangles around that
  // sample edges of a t-th of the spacing next to full-length ones: needles and caps down to
  // 0.03 degrees, and sub-voxel folds that conditioning cannot remove (docs/molecules-and-volumes.md).
  // A margin m moves no vertex by more than m spacings. Must be in [0, 0.5); 0 keeps the exact
  // crossing (down to 1e-3 from a sample, as before).
  double edge_margin = 0.0;
};

struct ContourStats {
  std::array<int, 3> dims{0, 0, 0};  // grid size used (without the virtual border layer)
  std::size_t inside_samples = 0;    // samples classified inside
  std::size_t vertices = 0;
  std::size_t faces = 0;
  int components = 0;  // connected components of the output surface
};

// Returns the closed, oriented isosurface of grid at options.isovalue (empty when no sample is inside;
// NaN samples are outside). Throws MeshError when the grid is malformed (a size < 1, a spacing <= 0 or
// not finite, values.size() != nx*ny*nz) or the surface would need more than 2^32-2 vertices.
SurfaceArrays contour_grid(const ScalarGrid& grid, const ContourOptions& options = {},
                           ContourStats* stats = nullptr);

// Same, for a binary mask: samples != 0 are inside. Vertices are edge midpoints.
SurfaceArrays contour_mask(const Grid3<std::uint8_t>& mask, ContourStats* stats = nullptr);

// Interfaces of a label image. face_labels[f] = {a, b} with a > b: face f separates label a from
// label b and its normal points from a into b (so against the background 0 it points outward).
struct LabelSurface {
  SurfaceArrays surface;                        // every interface face once; markers empty
  std::vector<std::array<int, 2>> face_labels;  // one per face, first > second
  std::vector<int> labels;                      // the distinct non-zero labels found, ascending
};
struct LabelContourStats {
  std::array<int, 3> dims{0, 0, 0};
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t junction_tets = 0;  // tetrahedra with three or more labels (triple lines)
};
LabelSurface contour_labels(const LabelGrid& labels, LabelContourStats* stats = nullptr);

// The closed surface of one label out of a LabelSurface: its faces, oriented outward of that label
// (flipped where the label is the second of the pair), vertices renumbered. markers[f] = the label on
// the other side of face f (0 = background).
SurfaceArrays label_surface(const LabelSurface& all, int label);

// Signed volume enclosed by a triangle surface (divergence theorem; positive for outward faces).
double signed_volume(const SurfaceArrays& surface);
// Connected components of faces (sharing a vertex). Returns the component of each face; *count set.
std::vector<int> face_components(const SurfaceArrays& surface, int* count);

}  // namespace gamer
