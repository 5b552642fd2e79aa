#include <gtest/gtest.h>

#include "tests/support/test_paths.h"

namespace stancesweep {
namespace {

TEST(Cli, VersionNamesEveryLibrary) {
  auto r = test::run_stancesweep("--version");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* lib : {"stancesweep", "Simbody", "Ipopt", "oneTBB", "HDF5"}) EXPECT_NE(r.out.find(lib), std::string::npos) << lib;
  EXPECT_NE(r.out.find("HDF5    1.10"), std::string::npos);
}

TEST(Cli, UnknownSubcommandIsBadInput) {
  auto r = test::run_stancesweep("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(Cli, RejectsAnUnknownLogLevel) {
  auto r = test::run_stancesweep("--log-level loud --version");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("log-level"), std::string::npos);
}

}  // namespace
}  // namespace stancesweep
