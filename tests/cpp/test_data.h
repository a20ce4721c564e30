#pragma once
// Where the shared test data is (../shared/data): $GAMER_DATA_DIR, else the directory CMake was
// configured with (GAMER_DATA_DIR).
#include <cstdlib>
#include <string>

namespace gamer::testing {

inline std::string data_dir() {
  const char* env = std::getenv("GAMER_DATA_DIR");
  return env ? env : GAMER_DATA_DIR;
}

// A file below the data directory, `rel` relative to it.
inline std::string data_path(const std::string& rel) { return data_dir() + "/" + rel; }

}  // namespace gamer::testing
