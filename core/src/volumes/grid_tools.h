#pragma once
// Internal grid helpers of the molecule and volume surfaces (not installed).
#include <cstdint>
#include <vector>

#include "gamer/volumes/contour.h"

namespace gamer::detail {

// Squared Euclidean distance (in samples) from every sample to the nearest sample with source[i] != 0,
// and that sample's index (-1 if there is none). Exact (Felzenszwalb & Huttenlocher 2012), separable,
// parallel over lines; independent of the thread count.
void distance_transform(const std::array<int, 3>& dims, const std::vector<std::uint8_t>& source,
                        std::vector<float>& dist2, std::vector<std::int64_t>& nearest);

// Components of the outside region (samples with inside[i] == 0) that do not reach the grid border,
// connected through the 14 lattice edges of the Freudenthal split (the connectivity marching tetrahedra
// give the outside). Returns their sample counts, largest first; with fill = true sets inside[i] = 1 on
// them. On return cavity[i] = 1 marks cavity samples when cavity is not null.
std::vector<std::size_t> find_cavities(const std::array<int, 3>& dims, std::vector<std::uint8_t>& inside,
                                       bool fill, std::vector<std::uint8_t>* cavity = nullptr);

// |signed volume| of every closed component with negative signed volume (inward-facing: the boundary
// of a cavity), largest first.
std::vector<double> inward_component_volumes(const SurfaceArrays& s);

// Surface area of a triangle surface.
double surface_area(const SurfaceArrays& s);

}  // namespace gamer::detail
