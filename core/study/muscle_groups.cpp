#include "core/study/muscle_groups.h"

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/path/geometry_path.h"
#include "core/rig/anatomy.h"

namespace stancesweep::study {

std::vector<JointConvention> gait2354_conventions() {
  rig::Anatomy names;
  return {{"hip", names.hip_flexion, 1.0}, {"knee", names.knee_coordinates, -1.0}, {"ankle", names.ankle_flexion, 1.0}};
}

namespace {

// The assembled model at the posture, realized to Stage::Position.
struct PosedModel {
  multibody::ModelSystem system;
  std::vector<path::MusclePath> paths;
  SimTK::State state;

  PosedModel(const model::Model& model, const std::vector<double>& posture_q) : system(model) {
    system.realize_topology();
    paths = path::compile_paths(system);
    state = system.default_state();
    for (std::size_t c = 0; c < posture_q.size(); ++c) system.set_q(state, static_cast<int>(c), posture_q[c]);
    system.system().realize(state, SimTK::Stage::Position);
  }
};

std::vector<SimTK::UIndex> convention_speeds(const PosedModel& posed, const JointConvention& convention) {
  std::vector<SimTK::UIndex> speeds;
  for (const std::string& name : convention.coordinates) {
    auto c = posed.system.model().find_coordinate(name);
    if (!c)
      throw InputError({posed.system.model().source_file, 0, name},
                       fmt::format("the model has no coordinate {} for the {} flexor/extensor groups", name, convention.joint));
    speeds.push_back(posed.system.u_index(posed.state, *c));
  }
  return speeds;
}

// +1 flexor, -1 extensor, 0 not acting on the joint.
int action_of(const SimTK::Vector& moment_arms_m, const std::vector<SimTK::UIndex>& speeds, double flexion_sign, double min_arm_m) {
  for (SimTK::UIndex u : speeds) {
    double flexing_arm_m = flexion_sign * moment_arms_m[u];
    if (flexing_arm_m > min_arm_m) return 1;
    if (flexing_arm_m < -min_arm_m) return -1;
  }
  return 0;
}

}  // namespace

std::vector<MuscleGroup> muscle_groups(const model::Model& model, const std::vector<double>& posture_q,
                                       const std::vector<JointConvention>& conventions, double min_moment_arm_m) {
  PosedModel posed(model, posture_q);
  std::vector<MuscleGroup> groups;
  for (const JointConvention& convention : conventions) {
    std::vector<SimTK::UIndex> speeds = convention_speeds(posed, convention);
    MuscleGroup flexors{convention.joint, "flexors", {}}, extensors{convention.joint, "extensors", {}};
    for (const path::MusclePath& p : posed.paths) {
      SimTK::Vector arms = p.moment_arms(posed.state, p.geometry(posed.state));
      int action = action_of(arms, speeds, convention.flexion_sign, min_moment_arm_m);
      if (action != 0) (action > 0 ? flexors : extensors).muscles.push_back(model.muscles[p.muscle()].name);
    }
    groups.push_back(std::move(flexors));
    groups.push_back(std::move(extensors));
  }
  return groups;
}

}  // namespace stancesweep::study
