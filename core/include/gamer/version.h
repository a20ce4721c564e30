#pragma once
#include <string>

namespace gamer {
// Semantic version of the library, e.g. "0.1.0" or "0.1.0+12.g1a2b3c4" (see cmake/GamerVersion.cmake).
const std::string& version();
}  // namespace gamer
