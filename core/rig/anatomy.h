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
  // Bodies that must not be below the platform: the pelvis is the free root.
  std::string root_body = "pelvis";
};

}  // namespace stancesweep::rig
