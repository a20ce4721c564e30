#pragma once
// Helpers of the io tests: temp paths, bit-exact comparison of surface arrays, the shared data dir.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gamer/io/io.h"
#include "test_data.h"

namespace gamer::io_test {

using gamer::testing::data_dir;

// A file in this process's own temporary directory, removed when the test program exits.
inline std::string temp_path(const std::string& leaf) {
  struct Dir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("gamer_io_test_" + std::to_string(::getpid()));
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static Dir dir;
  std::filesystem::create_directories(dir.path);
  return (dir.path / leaf).string();
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void spit(const std::string& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
}

// Bit-exact equality of coordinates (so -0.0 != 0.0 and every last bit counts).
inline bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0; }

inline ::testing::AssertionResult identical(const SurfaceArrays& a, const SurfaceArrays& b) {
  if (a.vertices.size() != b.vertices.size())
    return ::testing::AssertionFailure() << "vertex counts " << a.vertices.size() << " vs " << b.vertices.size();
  for (std::size_t i = 0; i < a.vertices.size(); ++i)
    if (!same_bits(a.vertices[i], b.vertices[i]))
      return ::testing::AssertionFailure() << "vertex " << i << " differs: (" << a.vertices[i].transpose() << ") vs ("
                                           << b.vertices[i].transpose() << ")";
  if (a.faces.size() != b.faces.size())
    return ::testing::AssertionFailure() << "face counts " << a.faces.size() << " vs " << b.faces.size();
  for (std::size_t f = 0; f < a.faces.size(); ++f)
    if (a.faces[f] != b.faces[f]) return ::testing::AssertionFailure() << "face " << f << " differs";
  if (a.markers != b.markers)
    return ::testing::AssertionFailure() << "markers differ (sizes " << a.markers.size() << ", " << b.markers.size() << ")";
  return ::testing::AssertionSuccess();
}

// Expects a FileError whose message contains `needle` (and the file name).
template <class F>
::testing::AssertionResult throws_file_error(F&& f, const std::string& needle, std::uint64_t* line = nullptr) {
  try {
    f();
  } catch (const FileError& e) {
    if (line) *line = e.line();
    if (std::string(e.what()).find(needle) == std::string::npos)
      return ::testing::AssertionFailure() << "FileError without '" << needle << "': " << e.what();
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "wrong exception type: " << e.what();
  }
  return ::testing::AssertionFailure() << "no exception (expected FileError with '" << needle << "')";
}

}  // namespace gamer::io_test
