// Flexor and extensor groups from the bundled gait2354 at the stance posture
// (core/study/muscle_groups.h): the anatomy a reader expects, both legs
// alike, and the coordinate sign conventions the rule relies on.
#include "core/study/muscle_groups.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/common/input_error.h"
#include "core/model/osim_reader.h"
#include "core/path/geometry_path.h"
#include "core/rig/posture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::study {
namespace {

struct Gait2354 {
  model::Model model = model::read_osim_file(test::source_path("models/gait2354.osim"));
  std::vector<double> stance = rig::initial_posture(model, "stance", {});
};

const Gait2354& gait2354() {
  static const Gait2354 g;
  return g;
}

const std::vector<MuscleGroup>& stance_groups() {
  static const std::vector<MuscleGroup> groups = muscle_groups(gait2354().model, gait2354().stance);
  return groups;
}

const MuscleGroup& group(const std::string& key) {
  static const MuscleGroup none;
  for (const MuscleGroup& g : stance_groups())
    if (g.key() == key) return g;
  ADD_FAILURE() << "no group " << key;
  return none;
}

bool in(const std::string& key, const std::string& muscle) {
  const std::vector<std::string>& m = group(key).muscles;
  return std::find(m.begin(), m.end(), muscle) != m.end();
}

// r = -dl/dq of one muscle about one coordinate at the stance posture.
double moment_arm_m(const std::string& muscle, const std::string& coordinate) {
  multibody::ModelSystem system(gait2354().model);
  system.realize_topology();
  SimTK::State state = system.default_state();
  for (std::size_t c = 0; c < gait2354().stance.size(); ++c) system.set_q(state, static_cast<int>(c), gait2354().stance[c]);
  system.system().realize(state, SimTK::Stage::Position);
  const std::vector<model::Muscle>& muscles = gait2354().model.muscles;
  int index = static_cast<int>(std::find_if(muscles.begin(), muscles.end(), [&](const model::Muscle& m) { return m.name == muscle; }) -
                               muscles.begin());
  path::MusclePath p(system, index);
  return p.moment_arms(state, p.geometry(state))[system.u_index(state, *gait2354().model.find_coordinate(coordinate))];
}

TEST(MuscleGroups, AreSixInJointOrder) {
  std::vector<std::string> keys;
  for (const MuscleGroup& g : stance_groups()) keys.push_back(g.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"hip_flexors", "hip_extensors", "knee_flexors", "knee_extensors", "ankle_flexors",
                                            "ankle_extensors"}));
}

TEST(MuscleGroups, FollowTheAnatomy) {
  for (const std::string side : {"_r", "_l"}) {
    for (const char* m : {"iliacus", "psoas", "rect_fem", "sar", "tfl"}) EXPECT_TRUE(in("hip_flexors", m + side)) << m << side;
    for (const char* m : {"glut_max1", "glut_max2", "glut_max3", "bifemlh", "add_mag2"})
      EXPECT_TRUE(in("hip_extensors", m + side)) << m << side;
    for (const char* m : {"bifemlh", "bifemsh", "med_gas"}) EXPECT_TRUE(in("knee_flexors", m + side)) << m << side;
    for (const char* m : {"vas_int", "rect_fem"}) EXPECT_TRUE(in("knee_extensors", m + side)) << m << side;
    EXPECT_TRUE(in("ankle_flexors", "tib_ant" + side)) << "dorsiflexors are the ankle flexors";
    for (const char* m : {"soleus", "med_gas", "tib_post"}) EXPECT_TRUE(in("ankle_extensors", m + side)) << m << side;
    // One-joint muscles stay out of the joints they do not cross.
    EXPECT_FALSE(in("hip_flexors", "bifemsh" + side) || in("hip_extensors", "bifemsh" + side));
    EXPECT_FALSE(in("knee_flexors", "soleus" + side) || in("knee_extensors", "soleus" + side));
    EXPECT_FALSE(in("ankle_flexors", "vas_int" + side) || in("ankle_extensors", "vas_int" + side));
  }
  for (const MuscleGroup& g : stance_groups())
    for (const std::string& m : g.muscles)
      EXPECT_FALSE(in(g.joint + (g.action == "flexors" ? "_extensors" : "_flexors"), m)) << m << " both flexes and extends the " << g.joint;
}

TEST(MuscleGroups, AreTheSameForBothLegs) {
  for (const MuscleGroup& g : stance_groups()) {
    std::vector<std::string> right, left;
    for (const std::string& m : g.muscles) (m.ends_with("_r") ? right : left).push_back(m.substr(0, m.size() - 2));
    EXPECT_EQ(right, left) << g.key();
    EXPECT_FALSE(right.empty()) << g.key();
  }
}

// The signs docs/report.md states for gait2354's coordinates.
TEST(MuscleGroups, RestOnGait2354sSignConventions) {
  EXPECT_GT(moment_arm_m("iliacus_r", "hip_flexion_r"), 0.01) << "hip_flexion positive = flexion";
  EXPECT_LT(moment_arm_m("glut_max2_r", "hip_flexion_r"), -0.01);
  EXPECT_GT(moment_arm_m("vas_int_r", "knee_angle_r"), 0.01) << "knee_angle positive = extension";
  EXPECT_LT(moment_arm_m("bifemsh_r", "knee_angle_r"), -0.01);
  EXPECT_GT(moment_arm_m("tib_ant_r", "ankle_angle_r"), 0.01) << "ankle_angle positive = dorsiflexion";
  EXPECT_LT(moment_arm_m("soleus_r", "ankle_angle_r"), -0.01);
  EXPECT_LT(gait2354().stance[*gait2354().model.find_coordinate("knee_angle_r")], 0.0) << "a flexed knee is negative";
}

TEST(MuscleGroups, ALargerThresholdLeavesOutSmallMomentArms) {
  std::vector<MuscleGroup> none = muscle_groups(gait2354().model, gait2354().stance, gait2354_conventions(), 1.0);
  for (const MuscleGroup& g : none) EXPECT_TRUE(g.muscles.empty()) << g.key() << ": no moment arm is a metre";
}

TEST(MuscleGroups, AConventionCoordinateTheModelLacksIsBadInput) {
  std::vector<JointConvention> conventions{{"elbow", {"elbow_flexion"}, 1.0}};
  EXPECT_THROW(muscle_groups(gait2354().model, gait2354().stance, conventions), InputError);
}

}  // namespace
}  // namespace stancesweep::study
