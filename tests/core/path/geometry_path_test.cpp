// Path lengths, lengthening speeds and moment arms of gait2354 against OpenSim,
// and against our own definitions (r = -dl/dq, power balance).
#include "core/path/geometry_path.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "core/model/osim_reader.h"
#include "tests/support/reference_csv.h"
#include "tests/support/test_paths.h"

namespace stancesweep::path {
namespace {

class Gait2354Paths : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    system_ = new multibody::ModelSystem(model::read_osim_file(test::reference_model("gait2354_simbody.osim")));
    system_->realize_topology();
    paths_ = new std::vector<MusclePath>(compile_paths(*system_));
    test::CsvTable poses = test::read_csv(test::reference_values("gait2354_poses.csv"));
    for (std::size_t r = 0; r < poses.rows.size(); ++r) {
      int pose = int(poses.number(r, "pose_id"));
      int c = *system_->model().find_coordinate(poses.text(r, "coordinate"));
      (*q_)[pose][c] = poses.number(r, "value");
      (*u_)[pose][c] = poses.number(r, "speed");
    }
  }
  static void TearDownTestSuite() {
    delete paths_;
    delete system_;
  }
  static SimTK::State pose_state(int pose) {
    SimTK::State s = system_->default_state();
    for (const auto& [c, v] : q_->at(pose)) system_->set_q(s, c, v);
    for (const auto& [c, v] : u_->at(pose)) system_->set_u(s, c, v);
    system_->system().realize(s, SimTK::Stage::Velocity);
    return s;
  }
  static const MusclePath& path(const std::string& muscle) { return (*paths_)[*system_->model().find_muscle(muscle)]; }

  static multibody::ModelSystem* system_;
  static std::vector<MusclePath>* paths_;
  static std::map<int, std::map<int, double>>* q_;
  static std::map<int, std::map<int, double>>* u_;
};
multibody::ModelSystem* Gait2354Paths::system_ = nullptr;
std::vector<MusclePath>* Gait2354Paths::paths_ = nullptr;
std::map<int, std::map<int, double>>* Gait2354Paths::q_ = new std::map<int, std::map<int, double>>;
std::map<int, std::map<int, double>>* Gait2354Paths::u_ = new std::map<int, std::map<int, double>>;

TEST_F(Gait2354Paths, LengthsAndSpeedsMatchOpenSim) {
  test::CsvTable ref = test::read_csv(test::reference_values("gait2354_paths.csv"));
  ASSERT_EQ(ref.rows.size(), 30u * 54u);
  double worst_length = 0, worst_speed = 0;
  for (std::size_t r = 0; r < ref.rows.size(); ++r) {
    SimTK::State s = pose_state(int(ref.number(r, "pose_id")));
    const MusclePath& p = path(ref.text(r, "muscle"));
    WrappedPath g = p.geometry(s);
    double dl = std::abs(g.length_m - ref.number(r, "length_m"));
    double ds = std::abs(p.lengthening_speed(s, g) - ref.number(r, "lengthening_speed_m_per_s"));
    // The reference README's tolerances: 1e-9 m and 1e-9 m/s.
    EXPECT_LT(dl, 1e-9) << ref.text(r, "muscle") << " pose " << ref.text(r, "pose_id");
    EXPECT_LT(ds, 1e-9) << ref.text(r, "muscle") << " pose " << ref.text(r, "pose_id");
    worst_length = std::max(worst_length, dl);
    worst_speed = std::max(worst_speed, ds);
  }
  std::cout << "worst path length difference " << worst_length << " m, speed " << worst_speed << " m/s\n";
}

TEST_F(Gait2354Paths, MomentArmsMatchOpenSim) {
  test::CsvTable ref = test::read_csv(test::reference_values("gait2354_moment_arms.csv"));
  // OpenSim lists only moment arms above 1e-12 m; index them to check the zeros too.
  std::map<std::tuple<int, std::string, std::string>, double> listed;
  for (std::size_t r = 0; r < ref.rows.size(); ++r)
    listed[{int(ref.number(r, "pose_id")), ref.text(r, "muscle"), ref.text(r, "coordinate")}] = ref.number(r, "moment_arm_m");
  double worst = 0;
  for (int pose = 0; pose < 30; ++pose) {
    SimTK::State s = pose_state(pose);
    for (const MusclePath& p : *paths_) {
      SimTK::Vector r = p.moment_arms(s, p.geometry(s));
      const std::string& muscle = system_->model().muscles[p.muscle()].name;
      for (std::size_t c = 0; c < system_->model().coordinates.size(); ++c) {
        const std::string& coord = system_->model().coordinates[c].name;
        auto it = listed.find({pose, muscle, coord});
        double expected = it == listed.end() ? 0.0 : it->second;
        double ours = r[system_->u_index(s, int(c))];
        EXPECT_NEAR(ours, expected, 1e-8) << muscle << " about " << coord << " at pose " << pose;  // README: 1e-8 m
        worst = std::max(worst, std::abs(ours - expected));
      }
    }
  }
  std::cout << "worst moment arm difference " << worst << " m\n";
}

TEST_F(Gait2354Paths, MomentArmIsMinusLengthDerivative) {
  const double h = 1e-6;  // central difference error ~h^2 * l''' ~ 1e-12 m; rounding ~1e-16/h ~ 1e-10 m
  double worst = 0;
  for (int pose = 0; pose < 30; ++pose) {
    SimTK::State s = pose_state(pose);
    for (const MusclePath& p : *paths_) {
      if (p.near_conditional_switch(s, 10 * h)) continue;  // the length has a kink there
      SimTK::Vector r = p.moment_arms(s, p.geometry(s));
      for (std::size_t c = 0; c < system_->model().coordinates.size(); ++c) {
        SimTK::State plus = s, minus = s;
        system_->set_q(plus, int(c), system_->q(s, int(c)) + h);
        system_->set_q(minus, int(c), system_->q(s, int(c)) - h);
        system_->system().realize(plus, SimTK::Stage::Position);
        system_->system().realize(minus, SimTK::Stage::Position);
        double fd = -(p.length(plus) - p.length(minus)) / (2 * h);
        double ours = r[system_->u_index(s, int(c))];
        EXPECT_NEAR(ours, fd, 1e-7) << system_->model().muscles[p.muscle()].name << " / "
                                    << system_->model().coordinates[c].name << " pose " << pose;  // issue: 1e-7 m
        worst = std::max(worst, std::abs(ours - fd));
      }
    }
  }
  std::cout << "worst |r + dl/dq| " << worst << " m\n";
}

TEST_F(Gait2354Paths, PathPowerBalancesAppliedPowerIncludingMovingPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  for (const char* name : {"rect_fem_r", "vas_int_r", "rect_fem_l", "vas_int_l", "soleus_r"}) {
    for (int pose = 0; pose < 30; ++pose) {
      SimTK::State s = pose_state(pose);
      for (int i = 0; i < s.getNU(); ++i) s.updU()[i] = speed(rng);
      system_->system().realize(s, SimTK::Stage::Velocity);
      const MusclePath& p = path(name);
      WrappedPath g = p.geometry(s);
      double ldot = p.lengthening_speed(s, g);
      // Power of a unit tension, r . u, must equal the path power -ldot.
      double applied = ~p.moment_arms(s, g) * s.getU();
      EXPECT_NEAR(applied, -ldot, 1e-9 * std::max(1.0, std::abs(ldot))) << name << " pose " << pose;  // issue: 1e-9 relative
    }
  }
}

TEST_F(Gait2354Paths, ConditionalSwitchIsDetected) {
  // grac_r-P2 is active for knee_angle_r in [-0.436332, 0.174533], widened by
  // OpenSim's 1e-5 rad: the switch is at -0.436342.
  SimTK::State s = pose_state(0);
  system_->set_q(s, *system_->model().find_coordinate("knee_angle_r"), -0.436342);
  system_->system().realize(s, SimTK::Stage::Position);
  EXPECT_TRUE(path("grac_r").near_conditional_switch(s, 1e-6));
  system_->set_q(s, *system_->model().find_coordinate("knee_angle_r"), -0.3);
  system_->system().realize(s, SimTK::Stage::Position);
  EXPECT_FALSE(path("grac_r").near_conditional_switch(s, 1e-6));
}

}  // namespace
}  // namespace stancesweep::path
