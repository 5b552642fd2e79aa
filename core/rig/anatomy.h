#pragma once
// Names the rig and the stiffness reports use to find anatomical parts in a
// model. The defaults are gait2354's; a model with other names fails with an
// InputError that names the missing part.
#include <string>
#include <vector>

namespace stancesweep::rig {

struct Anatomy {
  std::vector<std::string> knee_joints{"knee_r", "knee_l"};
  std::string back_joint = "back";
  std::vector<std::string> knee_coordinates{"knee_angle_r", "knee_angle_l"};
  std::string lumbar_extension = "lumbar_extension";
  // Flexion coordinates of the joints whose stiffness is reported (both legs).
  std::vector<std::string> hip_flexion{"hip_flexion_r", "hip_flexion_l"};
  std::vector<std::string> ankle_flexion{"ankle_angle_r", "ankle_angle_l"};
  // The hip's other two rotations (the posture optimisation, method.md 2.2).
  std::vector<std::string> hip_adduction{"hip_adduction_r", "hip_adduction_l"};
  std::vector<std::string> hip_rotation{"hip_rotation_r", "hip_rotation_l"};
  // The free root's coordinates the standing equilibrium solves or sets.
  std::string pelvis_height = "pelvis_ty";
  std::string pelvis_tilt = "pelvis_tilt";  // sagittal pitch
  std::string pelvis_list = "pelvis_list";  // frontal roll
  std::string pelvis_forward = "pelvis_tx";
  std::string pelvis_lateral = "pelvis_tz";
};

}  // namespace stancesweep::rig
