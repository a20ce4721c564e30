#pragma once
// Scalar and index types shared by every part of the core.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products on Vec3
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

namespace gamer {

using Vec3 = Eigen::Vector3d;  // 24 bytes, no alignment requirement: safe in std::vector, memcpy-able to (n,3)
using Index = std::uint32_t;   // vertex names and simplex handles; 4e9 simplices per level is plenty
inline constexpr Index kInvalidIndex = std::numeric_limits<Index>::max();
using Triangle = std::array<Index, 3>;
using Tetrahedron = std::array<Index, 4>;

// Marker of a face that belongs to no boundary. Exporters write it as is.
inline constexpr int kUnmarked = 0;

// Progress callback of long operations: fraction in [0,1] and a short message. Returning false asks
// the operation to stop; it then throws gamer::Cancelled and leaves its input unchanged.
using ProgressCallback = std::function<bool(double fraction, const std::string& message)>;

}  // namespace gamer
