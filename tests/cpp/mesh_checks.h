#pragma once
// Helpers shared by the C++ tests: invariants every mesh operation must keep.
#include <gtest/gtest.h>

#include "gamer/geometry.h"
#include "gamer/surface_mesh.h"

namespace gamer::testing {

inline double enclosed_volume(const SurfaceMesh& mesh) { return signed_volume(mesh); }

}  // namespace gamer::testing
