#pragma once
// Internal: the scalar fields behind the molecular surfaces (see gamer/molecules/molecular_surface.h).
#include <cstdint>
#include <vector>

#include "gamer/volumes/contour.h"

namespace gamer::detail {

// Gaussian density sum_i exp(B (|x-c|^2 - r^2)) on grid (dims/origin/spacing set), truncated where an
// atom contributes less than `cutoff` (absolute density).
void gaussian_density(ScalarGrid& grid, const std::vector<Vec3>& c, const std::vector<double>& r, double B,
                      double cutoff);
// Radius beyond which exp(B (d^2 - r^2)) < cutoff.
double gaussian_reach(double r, double B, double cutoff);

// SAS field max_i (r_i + p - |x - c_i|), exact within 2 spacings of the SAS; -3 spacings elsewhere.
// owner (if not null) receives the atom giving the maximum (-1 where no atom reaches).
void sas_field(ScalarGrid& grid, const std::vector<Vec3>& c, const std::vector<double>& r, double probe,
               std::vector<std::int32_t>* owner = nullptr);

// Turns a SAS field (from sas_field) into the SES field: (distance to the probe-centre region) - probe
// inside the SAS, SAS value - probe outside. Contour at 0, inside above.
// Near the SES the distance is made exact: the nearest point of the SAS boundary is searched among the
// sphere points, sphere-sphere circles and sphere triple points of the atoms owning the nearby sources.
void ses_from_sas(ScalarGrid& grid, double probe, const std::vector<Vec3>& c, const std::vector<double>& r,
                  const std::vector<std::int32_t>& owner);

}  // namespace gamer::detail
