// Stiffness queries share one ModelSystem and its paths across threads, each thread with
// its own State: the results equal the serial ones bit for bit. Run under ThreadSanitizer
// by the tsan preset (label concurrency).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <thread>

#include "core/stiffness/force_stiffness.h"
#include "core/stiffness/joint_stiffness.h"
#include "tests/core/stiffness/gait2354_stance.h"
#include "tests/core/stiffness/pin_with_bushing.h"

namespace stancesweep::stiffness {
namespace {

constexpr double kStanceKnee_rad = -16.0 * M_PI / 180.0;  // method.md 2.2

struct Query {
  bool analytical;
  std::string coordinate;
  double knee_rad;  // knee_angle_r of the query's state
  double activation;
  JointStiffnessOptions options;
};

std::vector<Query> queries() {
  std::vector<Query> out;
  for (bool analytical : {true, false})
    for (const char* c : {"knee_angle_r", "hip_flexion_r", "ankle_angle_r"})
      for (MuscleStiffness choice : {MuscleStiffness::Hill, MuscleStiffness::Srs})
        for (double a : {0.05, 0.3}) {
          JointStiffnessOptions o;
          o.muscle_stiffness = choice;
          out.push_back({analytical, c, kStanceKnee_rad, a, o});
        }
  // Within 1e-4 rad of the gracilis' conditional point: the switch is located by bisection.
  JointStiffnessOptions wide;
  wide.moment_arm_step = 1e-4;
  out.push_back({true, "knee_angle_r", -0.436332, 0.2, wide});
  return out;
}

// Every double of a result, as bits, so that NaN compares equal to NaN.
std::vector<std::uint64_t> bits(const JointStiffness& r) {
  std::vector<std::uint64_t> out{std::bit_cast<std::uint64_t>(r.stiffness_Nm_per_rad)};
  for (const MuscleContribution& c : r.muscles)
    for (double v : {c.activation, c.moment_arm_m, c.moment_arm_derivative_m_per_rad, c.tendon_force_N,
                     c.musculotendon_stiffness_N_per_m, c.contribution_Nm_per_rad})
      out.push_back(std::bit_cast<std::uint64_t>(v));
  for (const ConditionalSwitch& s : r.switches) out.push_back(std::bit_cast<std::uint64_t>(s.switch_at));
  return out;
}

std::vector<std::uint64_t> run(const Query& q) {
  const test::Gait2354Stance& g = test::gait2354_stance();
  const SimTK::State state = g.with("knee_angle_r", q.knee_rad);
  const int c = g.coordinate(q.coordinate);
  const std::vector<double> a = g.activations(q.activation);
  return bits(q.analytical ? analytical_joint_stiffness(*g.system, g.paths, state, c, a, q.options)
                           : numerical_joint_stiffness(*g.system, g.paths, state, c, a, q.options));
}

TEST(StiffnessConcurrency, ThreadsSharingOneSystemGiveTheSerialResultsBitForBit) {
  const std::vector<Query> all = queries();
  std::vector<std::vector<std::uint64_t>> serial;
  for (const Query& q : all) serial.push_back(run(q));

  constexpr int kThreads = 3, kRounds = 4;  // enough overlap for ThreadSanitizer to see
  std::vector<std::vector<std::vector<std::uint64_t>>> parallel(kThreads, std::vector<std::vector<std::uint64_t>>(all.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      // Each thread walks the queries from a different start, so different ones overlap.
      for (int round = 0; round < kRounds; ++round)
        for (std::size_t k = 0; k < all.size(); ++k) {
          const std::size_t i = (k + std::size_t(t) * all.size() / kThreads) % all.size();
          parallel[t][i] = run(all[i]);
        }
    });
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t)
    for (std::size_t i = 0; i < all.size(); ++i)
      EXPECT_EQ(parallel[t][i], serial[i]) << "thread " << t << " query " << i << " (" << all[i].coordinate << ")";
}

TEST(StiffnessConcurrency, ForceStiffnessOfOneSystemFromManyThreads) {
  const test::PinWithBushing pin(-4.0);
  auto once = [&] {
    return numerical_force_stiffness(pin.system, pin.forces, {pin.bushing.getForceIndex()}, pin.state, pin.q(), pin.u());
  };
  const double serial = once();
  std::vector<double> results(4, 0.0);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < results.size(); ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 50; ++k) results[t] = once();
    });
  for (std::thread& th : threads) th.join();
  for (double r : results) EXPECT_EQ(std::bit_cast<std::uint64_t>(r), std::bit_cast<std::uint64_t>(serial));
}

}  // namespace
}  // namespace stancesweep::stiffness
