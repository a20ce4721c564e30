#pragma once
// Where the shared test data is (../shared/data): $GAMER_DATA_DIR, else the directory CMake was
// configured with (GAMER_DATA_DIR).
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <type_traits>

namespace gamer::testing {

inline std::string data_dir() {
  const char* env = std::getenv("GAMER_DATA_DIR");
  return env ? env : GAMER_DATA_DIR;
}

// A file below the data directory, `rel` relative to it.
inline std::string data_path(const std::string& rel) { return data_dir() + "/" + rel; }

// The name of a parameterised test case run on a data file: the file name with every character
// that gtest does not allow in a name turned into '_' ("cell_meshes/d001_dendrite.obj" ->
// "d001_dendrite_obj"), so `--gtest_filter=*d001*` picks it and a failure names its file.
inline std::string file_test_name(const std::string& path) {
  std::string s = std::filesystem::path(path).filename().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

// The name generator for INSTANTIATE_TEST_SUITE_P over parameters that are a path or have one.
struct FileTestName {
  template <class Info>
  std::string operator()(const Info& info) const {
    if constexpr (std::is_convertible_v<decltype(info.param), std::string>)
      return file_test_name(info.param);
    else
      return file_test_name(info.param.path);
  }
};

}  // namespace gamer::testing
