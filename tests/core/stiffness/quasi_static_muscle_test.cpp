// The quasi-static muscle: its values are core/muscle's exactly, and its activation
// derivatives equal central differences of those values for every gait2354 muscle at the
// stance posture (and a flexed pose with passive fibre forces), with compliant and rigid
// tendons, over a range of activations.
#include "core/stiffness/quasi_static_muscle.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <iostream>

#include "tests/core/stiffness/gait2354_stance.h"

namespace stancesweep::stiffness {
namespace {

using muscle::CurvePoint;
using muscle::ThelenParameters;

const double kActivations[] = {0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 0.95};
const TendonMode kTendons[] = {TendonMode::Compliant, TendonMode::Rigid};

struct Muscle {
  const ThelenParameters* p;
  std::string name;
  double length_m;
};

// Every muscle at the stance posture and at method.md 5's knee-torque pose (knee 60 deg
// flexion, hip 90 deg, back 15 deg), where stretched fibres carry passive force.
std::vector<Muscle> posed_muscles() {
  const test::Gait2354Stance& g = test::gait2354_stance();
  SimTK::State flexed = g.state;
  for (const auto& [name, deg] : {std::pair{"knee_angle_r", -60.0}, std::pair{"knee_angle_l", -60.0},
                                  std::pair{"hip_flexion_r", 90.0}, std::pair{"hip_flexion_l", 90.0},
                                  std::pair{"lumbar_extension", -15.0}})
    g.system->set_q(flexed, g.coordinate(name), deg * M_PI / 180.0);
  g.system->system().realize(flexed, SimTK::Stage::Position);
  std::vector<Muscle> out;
  const std::array<const SimTK::State*, 2> states = {&g.state, &flexed};
  for (const SimTK::State* s : states)
    for (const path::MusclePath& path : g.paths) {
      const model::Muscle& m = g.system->model().muscles[path.muscle()];
      out.push_back({&m.thelen, m.name, path.length(*s)});
    }
  return out;
}

struct Quantity {
  const char* name;
  CurvePoint QuasiStaticMuscle::*member;
};
const Quantity kQuantities[] = {
    {"tendon force", &QuasiStaticMuscle::tendon_force_N},
    {"active fibre force", &QuasiStaticMuscle::active_fiber_force_N},
    {"tendon stiffness", &QuasiStaticMuscle::tendon_stiffness_N_per_m},
    {"Hill musculotendon stiffness", &QuasiStaticMuscle::hill_stiffness_N_per_m},
    {"SRS fibre stiffness", &QuasiStaticMuscle::srs_fiber_stiffness_N_per_m},
    {"SRS musculotendon stiffness", &QuasiStaticMuscle::srs_musculotendon_stiffness_N_per_m},
};

TEST(QuasiStaticMuscle, ValuesAreCoreMusclesOwn) {
  for (const Muscle& mu : posed_muscles())
    for (double a : {0.01, 0.2, 1.0}) {
      const ThelenParameters& p = *mu.p;
      const muscle::FiberEquilibrium eq = muscle::solve_fiber_equilibrium(p, a, mu.length_m, 0.0);
      const muscle::ThelenState compliant = muscle::compliant_tendon_state(p, a, mu.length_m, 0.0, eq.fiber_length_m);
      const muscle::ThelenState rigid = muscle::rigid_tendon_state(p, a, mu.length_m, 0.0);
      for (const auto& [mode, expected] : {std::pair{TendonMode::Compliant, compliant}, std::pair{TendonMode::Rigid, rigid}}) {
        const QuasiStaticMuscle m = quasi_static_muscle(p, a, mu.length_m, mode);
        EXPECT_EQ(m.state().fiber_length_m, expected.fiber_length_m) << mu.name;
        EXPECT_EQ(m.tendon_force_N.value, expected.tendon_force_N) << mu.name;
        EXPECT_EQ(m.active_fiber_force_N.value, expected.active_fiber_force_N) << mu.name;
        EXPECT_EQ(m.tendon_stiffness_N_per_m.value, expected.tendon_stiffness_N_per_m) << mu.name;
        EXPECT_EQ(m.hill_stiffness_N_per_m.value, expected.muscle_stiffness_N_per_m) << mu.name;
        EXPECT_EQ(m.srs_fiber_stiffness_N_per_m.value,
                  muscle::srs_fiber_stiffness_N_per_m(expected.active_fiber_force_N, p.optimal_fiber_length))
            << mu.name;
        EXPECT_EQ(m.srs_musculotendon_stiffness_N_per_m.value, muscle::srs_musculotendon_stiffness_N_per_m(p, expected))
            << mu.name;
      }
      EXPECT_EQ(quasi_static_muscle(p, a, mu.length_m, TendonMode::Compliant).equilibrium.status, eq.status);
    }
}

// Where a curve changes its formula (passive force switching on, the tendon's toe
// becoming linear or going slack, the fibre clamping) second derivatives jump and a
// difference across the jump measures nothing; such stencils are skipped and counted.
struct Regions {
  bool passive, toe_linear, tendon_taut, clamped;
  bool operator==(const Regions&) const = default;
};
Regions regions(const ThelenParameters& p, const muscle::ThelenState& s) {
  return {s.norm_fiber_length > 1.0, s.tendon_strain > muscle::tendon_toe(p.FmaxTendonStrain).strain,
          s.tendon_strain > 0.0, s.fiber_clamped};
}

// Richardson-extrapolated central differences in the activation, steps 5e-4 and 2.5e-4:
// truncation O(h^4) (2e-3 already errs by 1e-6 at activation 0.02, where the soleus'
// stiffness bends fast). The equilibrium's residual (<= 1e-9 N) enters divided by the
// step: ~1e-5 N per unit activation, below 1e-7 of the forces' slopes (100 to 5000 N).
// So the exact slope must agree within 1e-6 relative; the floor 1e-6 |value| covers
// slopes near zero, where only that noise remains.
constexpr double kStep = 5e-4;
constexpr double kRelativeTolerance = 1e-6;

double richardson(const std::function<double(double)>& f, double a) {
  auto central = [&](double h) { return (f(a + h) - f(a - h)) / (2.0 * h); };
  return (4.0 * central(kStep / 2.0) - central(kStep)) / 3.0;
}

TEST(QuasiStaticMuscle, ActivationDerivativesMatchCentralDifferencesForEveryGait2354Muscle) {
  int checked = 0, skipped = 0, passive = 0, toe = 0, linear = 0;
  double worst = 0.0;
  for (const Muscle& mu : posed_muscles())
    for (TendonMode mode : kTendons)
      for (double a : kActivations) {
        const ThelenParameters& p = *mu.p;
        auto at = [&](double activation) { return quasi_static_muscle(p, activation, mu.length_m, mode); };
        const QuasiStaticMuscle m = at(a);
        ASSERT_TRUE(m.equilibrium.converged()) << mu.name << ": " << m.equilibrium.message;
        if (!(regions(p, at(a - kStep).state()) == regions(p, m.state()) &&
              regions(p, at(a + kStep).state()) == regions(p, m.state()))) {
          ++skipped;
          continue;
        }
        const Regions here = regions(p, m.state());
        passive += here.passive;
        toe += mode == TendonMode::Compliant && here.tendon_taut && !here.toe_linear;
        linear += mode == TendonMode::Compliant && here.toe_linear;
        for (const Quantity& q : kQuantities) {
          const CurvePoint exact = m.*q.member;
          if (std::isinf(exact.value)) continue;  // the rigid tendon's stiffness
          const double difference = richardson([&](double x) { return (at(x).*q.member).value; }, a);
          const double scale = std::max(std::abs(exact.slope), std::abs(exact.value));
          EXPECT_NEAR(exact.slope, difference, kRelativeTolerance * scale)
              << q.name << " of " << mu.name << " at activation " << a
              << (mode == TendonMode::Rigid ? " (rigid)" : " (compliant)");
          if (scale > 0.0) worst = std::max(worst, std::abs(exact.slope - difference) / scale);
          ++checked;
        }
      }
  std::cout << checked << " derivatives checked, " << skipped << " stencils skipped across a region change, "
            << "worst difference " << worst << " relative; samples with passive fibre force " << passive
            << ", tendon in its toe " << toe << ", on its linear part " << linear << "\n";
  // Only a few (muscle, activation) pairs may sit next to a curve's kink. Six quantities
  // per compliant muscle, five per rigid one (its tendon stiffness is infinite).
  EXPECT_LE(skipped, 10);
  EXPECT_GE(checked + 6 * skipped, 2 * 54 * 8 * (6 + 5));
  // Every branch of the curvatures was exercised.
  EXPECT_GT(passive, 20);
  EXPECT_GT(toe, 20);
  EXPECT_GT(linear, 20);
}

TEST(QuasiStaticMuscle, SlopesVanishOutsideTheActivationRange) {
  const test::Gait2354Stance& g = test::gait2354_stance();
  const ThelenParameters& p = g.system->model().muscles[g.path_of("vas_int_r")].thelen;
  const double length_m = g.paths[g.path_of("vas_int_r")].length(g.state);
  for (double a : {0.5 * p.minimum_activation, 1.5}) {
    const QuasiStaticMuscle m = quasi_static_muscle(p, a, length_m, TendonMode::Compliant);
    const QuasiStaticMuscle clamped =
        quasi_static_muscle(p, std::clamp(a, p.minimum_activation, 1.0), length_m, TendonMode::Compliant);
    EXPECT_EQ(m.tendon_force_N.value, clamped.tendon_force_N.value);
    EXPECT_GT(clamped.tendon_force_N.slope, 0.0);  // inside, at the bound, force grows with activation
    for (const Quantity& q : kQuantities) EXPECT_EQ((m.*q.member).slope, 0.0) << q.name << " at " << a;
  }
}

TEST(QuasiStaticMuscle, ClampedFibreHasNoActivationSlopes) {
  // A path shorter than the tendon's slack length leaves the fibre at its minimum length.
  const ThelenParameters p;
  const QuasiStaticMuscle m = quasi_static_muscle(p, 0.5, 0.9 * p.tendon_slack_length, TendonMode::Compliant);
  ASSERT_EQ(m.equilibrium.status, muscle::EquilibriumStatus::FiberAtLowerBound);
  ASSERT_TRUE(m.state().fiber_clamped);
  for (const Quantity& q : kQuantities) EXPECT_EQ((m.*q.member).slope, 0.0) << q.name;
}

}  // namespace
}  // namespace stancesweep::stiffness
