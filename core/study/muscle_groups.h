#pragma once
// Flexor and extensor groups of the hip, knee and ankle, from the model's own
// geometry: a muscle belongs to a joint's flexors when, at a posture, its
// moment arm r = -dl/dq about that joint's coordinate (either leg) has the
// sign of flexion and is larger than a threshold; to the extensors when it has
// the opposite sign. Bi-articular muscles belong to a group at each joint they
// cross (the gastrocnemii are knee flexors and ankle extensors). The compiled
// study finds them at each variant's standing posture (Study::muscle_groups),
// and the store keeps them, so the report never poses the model.
//
// gait2354's sign conventions (rig::Anatomy names the coordinates):
//   hip_flexion   positive = flexion
//   knee_angle    positive = extension (flexed knees are negative: -16 deg at stance)
//   ankle_angle   positive = dorsiflexion, counted as ankle flexion; plantarflexors
//                 (soleus, gastrocnemii) are the ankle extensors
#include <string>
#include <vector>

#include "core/model/model.h"

namespace stancesweep::study {

// A joint's flexion coordinates (both legs) and the sign flexion has on them.
struct JointConvention {
  std::string joint;  // "hip", "knee", "ankle"
  std::vector<std::string> coordinates;
  double flexion_sign = 1.0;  // +1: positive q is flexion; -1: positive q is extension
};

// hip_flexion +1, knee_angle -1, ankle_angle +1, both legs (gait2354).
std::vector<JointConvention> gait2354_conventions();

// Moment arms below this (m) are treated as "does not act on the joint", so a
// path passing within millimetres of a joint centre is not counted.
inline constexpr double kMinGroupMomentArm_m = 1e-3;

struct MuscleGroup {
  std::string joint;                 // "hip", "knee", "ankle"
  std::string action;                // "flexors" or "extensors"
  std::vector<std::string> muscles;  // model order

  std::string key() const { return joint + "_" + action; }  // "knee_extensors"
  bool operator==(const MuscleGroup&) const = default;
};

// Six groups: hip, knee, ankle, each flexors then extensors. `posture_q` holds
// one value per model coordinate (rad or m), e.g. a variant's standing posture.
// A convention coordinate the model lacks is an InputError naming it.
std::vector<MuscleGroup> muscle_groups(const model::Model& model, const std::vector<double>& posture_q,
                                       const std::vector<JointConvention>& conventions = gait2354_conventions(),
                                       double min_moment_arm_m = kMinGroupMomentArm_m);

}  // namespace stancesweep::study
