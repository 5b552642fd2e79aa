// The delay machinery of delayed feedback (core/control/delay.h) verified on
// an inverted pendulum: one body on one pin joint, real gravity, and a PD
// torque from its own angle and speed delayed by d. The stability region comes
// from the characteristic equation alone (core/control/delay_stability.h);
// the simulation must be stable just inside it and unstable just outside, for
// three delays. A second test checks that a delayed response starts exactly
// d after its cause.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/common/simbody.h"
#include "core/control/delay.h"
#include "core/control/delay_stability.h"

namespace stancesweep::control {
namespace {

using namespace SimTK;

constexpr double kMass = 70.0, kHeight = 1.0, kG = 9.80665;

// The pendulum: a point-like mass (tiny central inertia) on a pin about z, its
// mass centre kHeight above the pin; q > 0 tilts it towards -x, where gravity
// pulls it further (I q'' = m g l sin q + T).
class DelayedPendulum {
 public:
  DelayedPendulum(double delay_s, double kp, double kd, double disturbance_Nm)
      : forces_(system_), matter_(system_), kp_(kp), kd_(kd), disturbance_Nm_(disturbance_Nm) {
    Force::UniformGravity(forces_, matter_, Vec3(0, -kG, 0));
    const Body::Rigid body(MassProperties(kMass, Vec3(0), UnitInertia(1e-6)));
    pin_ = MobilizedBody::Pin(matter_.Ground(), Transform(), body, Transform(Vec3(0, -kHeight, 0)));
    const MobilizedBody::Pin& pin = pin_;
    const Measure_<Vector> signal = state_signal(forces_, 2, Stage::Velocity, [pin](const State& s, Vector& v) {
      v[0] = pin.getOneQ(s, 0);
      v[1] = pin.getOneU(s, 0);
    });
    delayed_ = delayed(forces_, signal, delay_s);
    Force::Custom(forces_, new Torque(*this));
    system_.realizeTopology();
  }

  double inertia() const { return kMass * kHeight * kHeight + kMass * 1e-6; }
  double gravity_stiffness() const { return kMass * kG * kHeight; }

  // The feedback torque at a state realized to Time.
  double feedback_Nm(const State& s) const {
    const Vector& past = delayed_.getValue(s);
    return -kp_ * past[0] - kd_ * past[1];
  }

  State initial(double q0) const {
    State s = system_.getDefaultState();
    pin_.setOneQ(s, 0, q0);
    return s;
  }

  std::unique_ptr<Integrator> integrator(const State& initial, double delay_s) const {
    auto integ = std::make_unique<RungeKuttaMersonIntegrator>(system_);
    integ->setAccuracy(1e-8);
    integ->setMaximumStepSize(max_step_for_delay(0.01, delay_s));
    integ->setAllowInterpolation(false);  // every reported state is a step end
    integ->initialize(initial);
    return integ;
  }

  double q(const State& s) const { return pin_.getOneQ(s, 0); }
  const MultibodySystem& system() const { return system_; }

 private:
  class Torque : public Force::Custom::Implementation {
   public:
    explicit Torque(const DelayedPendulum& p) : p_(p) {}
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobility) const override {
      p_.pin_.applyOneMobilityForce(s, 0, p_.feedback_Nm(s) + p_.disturbance_Nm_, mobility);
    }
    Real calcPotentialEnergy(const State&) const override { return 0.0; }

   private:
    const DelayedPendulum& p_;
  };

  MultibodySystem system_;
  GeneralForceSubsystem forces_;
  SimbodyMatterSubsystem matter_;
  MobilizedBody::Pin pin_;
  Measure_<Vector>::Delay delayed_;
  double kp_, kd_, disturbance_Nm_;
};

// Whether the pendulum released at q0 (history: at rest at q0) returns to
// upright. The decision is the trend of the angle's envelope: its largest
// magnitude over [30, 40] s against that over [20, 30] s, once the faster modes
// have died out and the slowest root alone remains (the dynamics are linear at
// these angles). Within 5 % of no change is undecided (a failure); a growth
// past a thousandfold ends the run early as unstable.
enum class Outcome { Stable, Unstable, Undecided };
Outcome simulate(double delay_s, double kp, double kd) {
  const double q0 = 1e-4;  // small: sin q = q to 2e-6 relative up to 1000 q0, so the linear analysis holds
  DelayedPendulum p(delay_s, kp, kd, 0.0);
  std::unique_ptr<Integrator> integ = p.integrator(p.initial(q0), delay_s);
  integ->setReturnEveryInternalStep(true);
  double early = 0.0, late = 0.0;
  while (integ->getTime() < 40.0) {
    integ->stepTo(40.0);
    const double t = integ->getTime(), q = std::abs(p.q(integ->getState()));
    if (q > 1000 * q0) return Outcome::Unstable;
    if (t > 20.0) (t <= 30.0 ? early : late) = std::max(t <= 30.0 ? early : late, q);
  }
  const double ratio = late / early;
  return ratio < 0.95 ? Outcome::Stable : ratio > 1.05 ? Outcome::Unstable : Outcome::Undecided;
}

// Steps to exactly t (every return is a step end: no interpolation).
void advance_to(Integrator& integ, double t) {
  while (integ.getTime() < t) integ.stepTo(t);
}

const char* name(Outcome o) { return o == Outcome::Stable ? "stable" : o == Outcome::Unstable ? "unstable" : "undecided"; }

class DelayedPdStability : public ::testing::TestWithParam<double> {};

// Probes 4 % inside and outside each boundary of the proportional gain, at the
// middle of the stabilising derivative gains. 4 %: near enough to test the
// boundary's position, far enough that the slowest root's real part (down to
// about 0.025 1/s near Kp = G) changes the envelope by more than the 5 %
// margin over 10 s.
TEST_P(DelayedPdStability, StableExactlyInsideTheDSubdivisionRegion) {
  const double d = GetParam();
  const DelayedPendulum reference(d, 0, 0, 0);
  const DelayedPdPlant plant{reference.inertia(), reference.gravity_stiffness(), d};
  const GainInterval kds = stabilising_derivative_gains(plant);
  ASSERT_FALSE(kds.empty());
  const double kd = 0.5 * (kds.lower + kds.upper);
  const GainInterval kps = stabilising_proportional_gains(plant, kd);
  ASSERT_FALSE(kps.empty());
  struct Probe {
    double kp;
    bool inside;
  };
  const double e = 0.04;
  for (const Probe& probe : {Probe{kps.lower * (1 + e), true}, Probe{kps.lower * (1 - e), false},
                             Probe{kps.upper * (1 - e), true}, Probe{kps.upper * (1 + e), false}}) {
    // The argument principle agrees with the D-subdivision at the probe.
    EXPECT_EQ(unstable_root_count(plant, probe.kp, kd) == 0, probe.inside) << "Kp " << probe.kp << ", Kd " << kd;
    const Outcome o = simulate(d, probe.kp, kd);
    EXPECT_EQ(o, probe.inside ? Outcome::Stable : Outcome::Unstable)
        << "delay " << d << " s, Kp " << probe.kp << " (stable range " << kps.lower << " .. " << kps.upper << "), Kd "
        << kd << ": " << name(o);
  }
}

INSTANTIATE_TEST_SUITE_P(ThreeDelays, DelayedPdStability, ::testing::Values(0.05, 0.1, 0.15));

// A torque step at t = 0 on the pendulum at rest upright: the feedback torque
// is exactly zero until t = d and nonzero just after, so the delay is exact to
// the probe's 1e-6 s (every reported state is a step end, reached exactly).
TEST(DelayedFeedback, ResponseStartsExactlyAfterTheDelay) {
  for (double d : {0.05, 0.1, 0.15}) {
    // Speed feedback only: the delayed speed is linear in time near the onset,
    // so the linear interpolation between step ends is exact there (a delayed
    // angle, quadratic in time, would carry the interpolation's O(h^2) error).
    DelayedPendulum p(d, 0.0, 300.0, 10.0);
    std::unique_ptr<Integrator> integ = p.integrator(p.initial(0.0), d);
    advance_to(*integ, d - 1e-6);
    ASSERT_EQ(integ->getTime(), d - 1e-6);
    p.system().realize(integ->getState(), Stage::Dynamics);
    EXPECT_GT(p.q(integ->getState()), 0.0);  // the cause is under way
    EXPECT_EQ(p.feedback_Nm(integ->getState()), 0.0) << "delay " << d;
    advance_to(*integ, d + 1e-6);
    p.system().realize(integ->getState(), Stage::Dynamics);
    // 1e-6 s after the onset the delayed speed is 10/I * 1e-6 rad/s; its torque
    // -Kd times that; 1 %: gravity's share of the acceleration (G q / 10 N m,
    // below 1e-3 over the first step) and the integration error.
    const double expected = -300.0 * 10.0 / p.inertia() * 1e-6;
    EXPECT_NEAR(p.feedback_Nm(integ->getState()), expected, 0.01 * std::abs(expected)) << "delay " << d;
  }
}

}  // namespace
}  // namespace stancesweep::control
