// Replays the inputs the fuzzers found (tests/fuzz/regressions/<reader>/<what>) through the readers:
// each must now end in success with a valid result or in FileError (the contract of
// tests/fuzz/checked_readers.h). One test per file, named by reader and file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "checked_readers.h"
#include "gamer/error.h"

namespace fs = std::filesystem;

namespace {

struct Regression {
  std::string reader, path;
};

// What gtest prints for a parameter (in ctest's test list): the file, not the struct's bytes.
void PrintTo(const Regression& r, std::ostream* os) { *os << r.reader << "/" << fs::path(r.path).filename().string(); }

std::vector<Regression> regressions() {
  std::vector<Regression> out;
  for (const auto& reader : gamer::fuzz::reader_names()) {
    const fs::path dir = fs::path(GAMER_FUZZ_REGRESSIONS_DIR) / reader;
    if (!fs::is_directory(dir)) continue;
    for (const auto& f : fs::directory_iterator(dir)) out.push_back({reader, f.path().string()});
  }
  std::sort(out.begin(), out.end(), [](const Regression& a, const Regression& b) { return a.path < b.path; });
  return out;
}

class FuzzRegression : public ::testing::TestWithParam<Regression> {};

TEST_P(FuzzRegression, SucceedsOrThrowsFileError) {
  try {
    gamer::fuzz::read_checked(GetParam().reader, GetParam().path);
  } catch (const gamer::FileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(GetParam().path + ":", 0), 0u) << e.what();
  }
  // anything else escapes: gtest reports the exception and fails the test
}

INSTANTIATE_TEST_SUITE_P(Readers, FuzzRegression, ::testing::ValuesIn(regressions()),
                         [](const ::testing::TestParamInfo<Regression>& info) {
                           std::string name = info.param.reader + "_" + fs::path(info.param.path).filename().string();
                           std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
                           return name;
                         });

// The replay must have something to replay: every reader the fuzzers found a crash in has files.
TEST(FuzzRegressions, EveryFixedReaderHasItsFiles) {
  for (const char* reader : {"mmcif", "mrc", "tiff", "raw"})
    EXPECT_TRUE(fs::is_directory(fs::path(GAMER_FUZZ_REGRESSIONS_DIR) / reader)) << reader;
  EXPECT_GE(regressions().size(), 5u);
}

}  // namespace
