#pragma once
// Initial postures (method.md 2.2). "stance": knee flexed 16 deg, pelvis tilt
// -1.2 deg, hip flexion 6.8, adduction -3, rotation -2, ankle 9.31, subtalar 9.58
// (degrees, both legs), everything else at 0 -- gait2354's coordinate names.
// "model-default": every coordinate at its default value. Overrides are in
// degrees for rotational coordinates and metres for translational ones.
#include <map>
#include <string>
#include <vector>

#include "core/model/model.h"

namespace stancesweep::rig {

// One value per model coordinate (rad or m). Unknown preset or coordinate names
// are InputErrors naming `source` and the key.
std::vector<double> initial_posture(const model::Model& model, const std::string& preset,
                                    const std::map<std::string, double>& overrides_deg_or_m,
                                    const std::string& source = "[model] posture");

}  // namespace stancesweep::rig
