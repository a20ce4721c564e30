#pragma once
// Per-vertex curvature of a triangle surface by two estimators.
//
// * MDSB: Meyer, Desbrun, Schroeder, Barr, "Discrete differential-geometry operators for
//   triangulated 2-manifolds", VisMath 2002 (published 2003). Mean curvature from the cotangent
//   Laplacian K(x_i) = 1/(2 A_mixed) sum_j (cot a_ij + cot b_ij)(x_i - x_j) = 2 H n, Gaussian
//   curvature from the angle defect (2 pi - sum theta_j) / A_mixed, A_mixed the mixed Voronoi area
//   (Voronoi area for non-obtuse faces, A/2 or A/4 for obtuse ones), k1,2 = H +- sqrt(max(H^2 - K, 0)).
//   The formulas hold for interior vertices only; a boundary vertex (one with an edge in a single
//   face) gets the average of its interior neighbours (grown outwards for up to 3 rings) and is
//   flagged in `boundary`.
// * Osculating jets: Cazals, Pouget, "Estimating differential quantities using polynomial fitting
//   of osculating jets", CAGD 22, 2005. In a local frame whose z axis is the PCA normal of the
//   neighbourhood (oriented along the vertex normal), a bivariate polynomial z = sum a_ij x^i y^j of
//   degree d (2, 3 or 4; (d+1)(d+2)/2 unknowns) is fitted by least squares (normal equations
//   solved by LDLT; monomials scaled by the neighbourhood radius, so the system is well conditioned) to the vertices within `jet_rings` edge
//   rings; the neighbourhood is grown until it has at least 1.5x as many points as unknowns. The
//   shape operator of the fitted graph at the vertex, S = I^-1 II, gives k1, k2 and the principal
//   directions.
//
// Sign convention: with outward normals (counter-clockwise faces seen from outside) a convex
// surface has positive curvature; a sphere of radius r has H = k1 = k2 = 1/r, K = 1/r^2. k1 >= k2.
// H = (k1 + k2)/2, K = k1 k2 (jets), deviatoric D = (k1 - k2)/2 >= 0.
// Values are per vertex row of the arrays (for a SurfaceMesh: rows of to_arrays(mesh), handles in
// `vertex_ids`). Parallel (OpenMP) with per-vertex results, independent of the thread count.
#include <cstdint>
#include <string>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/mesh/surface_mesh.h"

namespace gamer {

enum class CurvatureMethod { mdsb, jet };

struct CurvatureOptions {
  CurvatureMethod method = CurvatureMethod::mdsb;
  int jet_degree = 2;        // 2, 3 or 4 (jets only)
  int jet_rings = 2;         // edge rings of the fitting neighbourhood before growing (jets only)
  int smoothing_passes = 0;  // Jacobi passes averaging k1 and k2 over the 1-ring; H, K, D follow
};

struct CurvatureField {
  std::vector<double> mean, gaussian, k1, k2, deviatoric;
  std::vector<Vec3> direction1, direction2;  // unit principal directions of k1 and k2 (jets; empty for MDSB)
  std::vector<Vec3> normals;                  // unit normal used (angle-weighted vertex normal)
  std::vector<std::uint8_t> boundary;         // 1 for boundary vertices
  std::vector<Index> vertex_ids;              // SurfaceMesh overload: handle of each row
  std::size_t isolated_vertices = 0;          // in no face: all values 0
  std::size_t underdetermined_fits = 0;       // jets: too few points even after growing: values 0
};

// Throws MeshError for a face index out of range or invalid options (naming the option).
CurvatureField curvature(const SurfaceArrays& arrays, const CurvatureOptions& options = {});
CurvatureField curvature(const SurfaceMesh& mesh, const CurvatureOptions& options = {});

// "mdsb" / "jet" <-> CurvatureMethod; throws MeshError for an unknown name.
CurvatureMethod curvature_method_from_string(const std::string& name);
const char* to_string(CurvatureMethod m);

}  // namespace gamer
