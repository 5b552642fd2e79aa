#include "runner/spec/did_you_mean.h"

#include <gtest/gtest.h>

namespace stancesweep::spec {
namespace {

const std::vector<std::string> kSimulationKeys{"t_end_s", "integrator", "accuracy", "max_step_s", "output_rate_Hz", "wall_clock_limit_s"};

TEST(DidYouMean, AKeyWithoutItsUnitFindsTheKey) {
  EXPECT_EQ(closest_match("t_end", kSimulationKeys), "t_end_s");
  EXPECT_EQ(closest_match("max_step", kSimulationKeys), "max_step_s");
  EXPECT_EQ(closest_match("output_rate", kSimulationKeys), "output_rate_Hz");
}

TEST(DidYouMean, ATypoFindsTheKey) {
  EXPECT_EQ(closest_match("integrater", kSimulationKeys), "integrator");
  EXPECT_EQ(closest_match("acuracy", kSimulationKeys), "accuracy");
  EXPECT_EQ(closest_match("simulaton", {"model", "simulation", "output"}), "simulation");
}

TEST(DidYouMean, SomethingElseFindsNothing) {
  EXPECT_FALSE(closest_match("colour", kSimulationKeys));
  EXPECT_FALSE(closest_match("x", {"model", "rig"}));
}

}  // namespace
}  // namespace stancesweep::spec
