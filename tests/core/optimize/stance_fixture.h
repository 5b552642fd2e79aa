#pragma once
// The gait2354 stance model as the product stands it, shared by the static
// optimisation tests: built once per test binary.
#include <memory>
#include <vector>

#include "core/optimize/standing_equilibrium.h"
#include "core/optimize/static_optimization.h"
#include "core/simulate/stance_model.h"

namespace stancesweep::optimize::fixture {

struct Stance {
  model::Model description;
  simulate::StanceModelSettings settings;
  std::unique_ptr<simulate::StanceModel> model;
  StandingEquilibrium equilibrium;
  StaticPosture posture;
};

const Stance& stance();
const model::Model& stance_muscles();
std::vector<int> knees();  // knee_angle_r, knee_angle_l

}  // namespace stancesweep::optimize::fixture
