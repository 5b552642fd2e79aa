// The stretch reflex on the quick example's gait2354 Hill muscles (real
// physics): excitations equal the optimised activations exactly until the
// delay has passed, the reflex then excites stretched muscles, and the
// simulation repeats bit for bit, alone or beside another thread.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "core/simulate/perturbation.h"
#include "tests/runner/execute/quick_physics.h"

namespace stancesweep::test {
namespace {

using study::StancePhysics;

constexpr double kDelay = 0.05;
// An excitation within this of its activation is no response: the integrator's
// initial projection of the state onto its constraints moves fibres by up to
// its accuracy, which the gains amplify (measured: below 1e-9).
constexpr double kSilent = 1e-7;

struct Reflex {
  spec::SweepSpec spec = spec::read_spec_file(
      source_path("examples/quick.toml"),
      {"control.kind=\"stretch-reflex\"", "control.delay_s=0.05", "control.length_gain=20", "control.velocity_gain=2",
       "muscles.models=[\"hill\"]", "coactivation.levels_Nm_per_rad=[300]", "coactivation.include_base=false"});
  plan::Plan plan = plan::make_plan(spec);
  StancePhysics physics{runner::variant_settings(spec), runner::study_model(spec), runner::muscle_models_used(plan)};
  study::LevelOutcome level = physics.optimise(plan.levels.at(0));
};

const Reflex& reflex() {
  static const Reflex* r = new Reflex;
  return *r;
}

// A backward platform displacement (the body sways forward, stretching the
// plantarflexors) followed step by step for 0.3 s after the platform starts.
struct ReflexRun {
  double latest_silent_s = -1e9;      // the last step end with every excitation at its set activation
  double first_response_s = 1e9;      // the first step end with some excitation above it
  double max_response_before_delay = 0.0;
  std::vector<double> final_y;
};

ReflexRun follow(const Reflex& r) {
  const simulate::StanceModel& model = *r.physics.stance_model(spec::MuscleModel::Hill);
  const SimTK::State initial = r.physics.initial_state(spec::MuscleModel::Hill, r.level.activations, -0.1);
  const double t0 = initial.getTime();
  SimTK::RungeKuttaMersonIntegrator integ(model.system().system());
  integ.setAccuracy(r.spec.simulation.accuracy);
  integ.setMaximumStepSize(r.physics.integration_settings().max_step_s);
  integ.setReturnEveryInternalStep(true);
  integ.initialize(initial);
  ReflexRun run;
  while (integ.getTime() < t0 + 0.3) {
    integ.stepTo(t0 + 0.3);
    const SimTK::State& s = integ.getState();
    bool silent = true;
    for (int m = 0; m < model.muscles().muscle_count(); ++m) {
      const double response = model.muscles().excitation(s, m) - r.level.activations[m];
      run.max_response_before_delay = std::max(run.max_response_before_delay, s.getTime() - t0 < kDelay ? response : 0.0);
      if (response > kSilent) silent = false;
    }
    if (silent && run.first_response_s > 1e8) run.latest_silent_s = s.getTime() - t0;
    if (!silent) run.first_response_s = std::min(run.first_response_s, s.getTime() - t0);
  }
  const SimTK::Vector& y = integ.getState().getY();
  run.final_y.assign(&y[0], &y[0] + y.size());
  return run;
}

TEST(StretchReflex, ExcitationsAreTheActivationsUntilTheDelayThenRespond) {
  ASSERT_TRUE(reflex().level.ok) << reflex().level.error;
  EXPECT_LE(reflex().physics.integration_settings().max_step_s, kDelay);  // every delayed value is an interpolation
  const ReflexRun run = follow(reflex());
  // Nothing can respond before the delay: the history before the start is the start.
  EXPECT_GE(run.first_response_s, kDelay);
  EXPECT_LT(run.max_response_before_delay, kSilent);
  EXPECT_GE(run.latest_silent_s, kDelay - reflex().physics.integration_settings().max_step_s);
  EXPECT_LT(run.first_response_s, 0.3) << "no muscle was excited by its stretch";
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(StretchReflex, RepeatsBitForBitAloneAndBesideAnotherThread) {
  const ReflexRun alone = follow(reflex());
  ReflexRun first, second;
  std::thread a([&] { first = follow(reflex()); });
  std::thread b([&] { second = follow(reflex()); });
  a.join();
  b.join();
  EXPECT_TRUE(same_bits(first.final_y, alone.final_y));
  EXPECT_TRUE(same_bits(second.final_y, alone.final_y));
}

}  // namespace
}  // namespace stancesweep::test

// COM feedback on the same muscles: the ankle muscles' sway groups, the
// response's delay and direction, its metrics, and the inertness of [control]
// when it is off.
namespace stancesweep::test {
namespace {

using study::StancePhysics;

struct Physics : QuickPhysics {
  explicit Physics(std::vector<std::string> overrides)
      : QuickPhysics(followed_by(std::move(overrides), {"muscles.models=[\"hill\"]", "coactivation.levels_Nm_per_rad=[300]",
                                                          "coactivation.include_base=false", "simulation.t_end_s=0.6"})),
        level(physics.optimise(plan.levels.at(0))) {}
  study::LevelOutcome level;

  const simulate::StanceModel& model() const { return *physics.stance_model(spec::MuscleModel::Hill); }
  SimTK::State initial(double displacement_m) const {
    return physics.initial_state(spec::MuscleModel::Hill, level.activations, displacement_m);
  }
  simulate::PerturbationOutcome simulate(double displacement_m) const {
    std::atomic<bool> cancel{false};
    return simulate::simulate_perturbation(model(), initial(displacement_m), physics.integration_settings(), cancel);
  }
  int muscle(const std::string& name) const {
    const auto& muscles = model().system().model().muscles;
    for (std::size_t m = 0; m < muscles.size(); ++m)
      if (muscles[m].name == name) return int(m);
    throw std::invalid_argument("no muscle " + name);
  }
};

const Physics& com_feedback() {
  static const Physics* p = new Physics({"control.kind=\"com-feedback\"", "control.delay_s=0.05", "control.position_gain=10",
                                         "control.velocity_gain=2", "control.acceleration_gain=0.01"});
  return *p;
}

TEST(ComFeedback, AnkleMusclesAnswerTheSwayTheyOppose) {
  const Physics& p = com_feedback();
  ASSERT_TRUE(p.level.ok) << p.level.error;
  const SimTK::State s = p.initial(-0.1);
  const auto group = [&](const char* name) { return p.model().muscles().sway_group(s, p.muscle(name)); };
  for (const char* side : {"_r", "_l"}) {
    const std::string sd(side);
    EXPECT_EQ(group(("soleus" + sd).c_str()), control::SwayGroup::Plantarflexor) << side;
    EXPECT_EQ(group(("med_gas" + sd).c_str()), control::SwayGroup::Plantarflexor) << side;
    EXPECT_EQ(group(("tib_ant" + sd).c_str()), control::SwayGroup::Dorsiflexor) << side;
    EXPECT_EQ(group(("rect_fem" + sd).c_str()), control::SwayGroup::None) << side;  // does not span the ankle
    EXPECT_EQ(group(("glut_max1" + sd).c_str()), control::SwayGroup::None) << side;
  }
}

// A backward platform displacement moves the COM forward over the feet: after
// exactly the delay the plantarflexors, and only they, are the first to respond.
TEST(ComFeedback, PlantarflexorsRespondFirstAfterTheDelay) {
  const Physics& p = com_feedback();
  ASSERT_TRUE(p.level.ok) << p.level.error;
  const double delay = p.spec.control.delay_s;
  EXPECT_LE(p.physics.integration_settings().max_step_s, delay);
  const simulate::StanceModel& model = p.model();
  const SimTK::State initial = p.initial(-0.1);
  const double t0 = initial.getTime();
  SimTK::RungeKuttaMersonIntegrator integ(model.system().system());
  integ.setAccuracy(p.spec.simulation.accuracy);
  integ.setMaximumStepSize(p.physics.integration_settings().max_step_s);
  integ.setReturnEveryInternalStep(true);
  integ.initialize(initial);
  double first_response_s = 1e9, max_before_delay = 0.0;
  bool first_are_plantarflexors = true;
  while (integ.getTime() < t0 + 0.3 && first_response_s > 1e8) {
    integ.stepTo(t0 + 0.3);
    const SimTK::State& s = integ.getState();
    for (int m = 0; m < model.muscles().muscle_count(); ++m) {
      const double response = model.muscles().excitation(s, m) - p.level.activations[m];
      if (s.getTime() - t0 < delay) max_before_delay = std::max(max_before_delay, std::abs(response));
      if (response > kSilent) {
        first_response_s = s.getTime() - t0;
        if (model.muscles().sway_group(s, m) != control::SwayGroup::Plantarflexor) first_are_plantarflexors = false;
      }
    }
  }
  EXPECT_LT(max_before_delay, kSilent);
  EXPECT_GE(first_response_s, delay);
  EXPECT_LT(first_response_s, 0.3) << "no muscle answered the sway";
  EXPECT_TRUE(first_are_plantarflexors);
}

TEST(ComFeedback, OnsetAndPeakExcitationAreMeasured) {
  const Physics& p = com_feedback();
  ASSERT_TRUE(p.level.ok) << p.level.error;
  const simulate::PerturbationOutcome out = p.simulate(-0.1);
  ASSERT_TRUE(out.ok) << out.error;
  // The onset is a latency from the platform's start: never before the delay.
  EXPECT_GE(out.feedback_onset_s, p.spec.control.delay_s);
  EXPECT_LT(out.feedback_onset_s, 0.3);
  const double highest_activation = *std::max_element(p.level.activations.begin(), p.level.activations.end());
  EXPECT_GT(out.peak_excitation, highest_activation + simulate::kFeedbackOnsetThreshold);
  EXPECT_LE(out.peak_excitation, 1.0);
}

// With kind = "none" the gains and the delay are inert: the same steps and the
// same bits as without a [control] section, and no feedback metrics.
TEST(ComFeedback, OffIsBitForBitTheStudyWithoutControl) {
  const Physics plain({});
  const Physics off({"control.kind=\"none\"", "control.delay_s=0.05", "control.position_gain=10", "control.velocity_gain=2"});
  ASSERT_TRUE(plain.level.ok && off.level.ok);
  EXPECT_EQ(off.physics.integration_settings().max_step_s, plain.physics.integration_settings().max_step_s);
  const simulate::PerturbationOutcome a = plain.simulate(-0.1), b = off.simulate(-0.1);
  ASSERT_TRUE(a.ok && b.ok) << a.error << b.error;
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_TRUE(same_bits({a.time_to_fall_s, a.com_excursion_max_m}, {b.time_to_fall_s, b.com_excursion_max_m}));
  EXPECT_TRUE(same_bits(a.trajectory.q, b.trajectory.q));
  EXPECT_TRUE(std::isnan(a.feedback_onset_s) && std::isnan(b.feedback_onset_s));
  EXPECT_TRUE(std::isnan(a.peak_excitation) && std::isnan(b.peak_excitation));
}

}  // namespace
}  // namespace stancesweep::test
