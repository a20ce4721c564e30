#include <gtest/gtest.h>

#include <regex>

#include "gamer/version.h"

// The version is semantic: MAJOR.MINOR.PATCH with optional +build metadata from git describe.
TEST(Version, IsSemantic) {
  EXPECT_TRUE(std::regex_match(gamer::version(), std::regex(R"(\d+\.\d+\.\d+(\+[0-9A-Za-z.]+)?)")))
      << gamer::version();
}
