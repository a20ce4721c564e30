#pragma once
// Molecular surfaces of a set of atoms (spheres), as closed, manifold, outward-oriented triangle meshes.
//
// * Gaussian ("blobby") surface (J. F. Blinn, ACM TOG 1, 1982; as in GAMer 2): density
//   rho(x) = sum_i exp(B (|x - c_i|^2 - r_i^2)), B = blobbyness < 0, contoured at rho = isovalue. An atom
//   alone gives its van der Waals sphere at isovalue 1. Each atom contributes only within
//   sqrt(r^2 + ln(1e-4 * isovalue)/B) of its centre (less than 1e-4 of the isovalue beyond).
// * SAS (solvent-accessible surface, Lee & Richards, J. Mol. Biol. 55, 1971): boundary of the union of
//   spheres of radius r_i + probe_radius; the field max_i (r_i + p - |x - c_i|) is contoured at 0.
// * SES (solvent-excluded / Connolly surface, M. L. Connolly, J. Appl. Cryst. 16, 1983): points farther
//   than the probe radius from every probe centre that does not overlap an atom. Computed on the grid
//   as the exact Euclidean distance transform (P. Felzenszwalb & D. Huttenlocher, Theory of Computing 8,
//   2012) from the samples outside the SAS, with the nearest sample's own distance to the SAS subtracted
//   (sub-sample accuracy), and contoured at distance = probe radius.
//
// Grids use exactly the requested spacing (Angstrom, isotropic). The field is contoured by marching
// tetrahedra (gamer/volumes/contour.h), so the surface is closed, manifold and outward-oriented for any input.
// Cavities: components of the outside region that do not reach the grid border. keep_cavities = false
// fills them before contouring (one surface per connected molecule); true keeps their inward-facing
// surfaces. Their volumes are reported either way: kept, the |signed volume| of each inward-facing
// cavity surface; filled, the number of filled samples x spacing^3.
#include <string>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/molecules/molecule.h"
#include "gamer/types.h"

namespace gamer {

enum class SurfaceMethod { kGaussian, kSAS, kSES };

struct MolecularSurfaceOptions {
  SurfaceMethod method = SurfaceMethod::kSES;
  double spacing = 0.5;       // grid spacing in Angstrom, used exactly
  double probe_radius = 1.4;  // SAS/SES probe radius in Angstrom (water)
  double blobbyness = -0.2;   // Gaussian decay B (< 0)
  double isovalue = 1.0;      // Gaussian contour level (> 0)
  bool keep_cavities = false; // keep internal cavity surfaces (true) or fill the cavities (false)
  // Vertices no nearer than this fraction of the spacing to a grid sample (ContourOptions::edge_margin):
  // on 2JHO at 1 A the raw SES's smallest angle goes from 0.03 to 8 degrees and its sub-voxel folds,
  // which kept conditioning at 1 degree, are gone; the surface moves by at most a quarter spacing.
  double edge_margin = 0.25;
  int marker = kUnmarked;     // marker written on every face
  ProgressCallback progress;  // optional; returning false cancels (throws gamer::Cancelled)
};

struct MolecularSurfaceStats {
  std::array<int, 3> grid_dims{0, 0, 0};  // samples along x, y, z
  double spacing = 0.0;                   // spacing used (= the requested one)
  Vec3 grid_origin = Vec3::Zero();
  std::size_t atoms = 0;
  std::size_t vertices = 0;
  std::size_t faces = 0;
  int components = 0;                  // connected components of the surface (cavity surfaces included)
  std::vector<double> cavity_volumes;  // A^3 per internal cavity, largest first (see above)
  bool cavities_kept = false;
  double volume = 0.0;                 // signed volume enclosed by the output surface, A^3
  double area = 0.0;                   // surface area, A^2
  double seconds = 0.0;                // wall time
};

// Surface of spheres (centres and radii in Angstrom). Throws MeshError for no atoms, a non-positive
// radius or spacing, a negative probe, blobbyness >= 0, isovalue <= 0, or a grid of more than 2^31
// samples (use a coarser spacing).
SurfaceArrays molecular_surface(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                                const MolecularSurfaceOptions& options = {},
                                MolecularSurfaceStats* stats = nullptr);
// Same, from a molecule read with read_molecule (radii must be assigned: see assign_radii).
SurfaceArrays molecular_surface(const Molecule& molecule, const MolecularSurfaceOptions& options = {},
                                MolecularSurfaceStats* stats = nullptr);

// "gaussian", "sas", "ses" (case-insensitive) -> method; throws MeshError otherwise.
SurfaceMethod parse_surface_method(const std::string& name);

}  // namespace gamer
