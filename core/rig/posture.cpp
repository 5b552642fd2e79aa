#include "core/rig/posture.h"

#include <fmt/format.h>

#include <cmath>

#include "core/common/input_error.h"

namespace stancesweep::rig {

namespace {

// method.md 2.2, in degrees, for gait2354's coordinate names (both legs).
const std::map<std::string, double>& stance_degrees() {
  static const std::map<std::string, double> values = {
      {"pelvis_tilt", -1.2},       {"pelvis_list", 0.0},       {"pelvis_rotation", 0.0},    {"knee_angle_r", -16.0},
      {"knee_angle_l", -16.0},     {"hip_flexion_r", 6.8},     {"hip_flexion_l", 6.8},      {"hip_adduction_r", -3.0},
      {"hip_adduction_l", -3.0},   {"hip_rotation_r", -2.0},   {"hip_rotation_l", -2.0},    {"ankle_angle_r", 9.31},
      {"ankle_angle_l", 9.31},     {"subtalar_angle_r", 9.58}, {"subtalar_angle_l", 9.58}};
  return values;
}

double to_internal(const model::Coordinate& c, double value) {
  return c.motion == model::MotionType::Translational ? value : value * M_PI / 180.0;
}

void apply(const model::Model& model, std::vector<double>& q, const std::map<std::string, double>& values,
           const std::string& source) {
  for (const auto& [name, value] : values) {
    auto c = model.find_coordinate(name);
    if (!c) throw InputError({source, 0, name}, fmt::format("the model {} has no coordinate {}", model.name, name));
    q[*c] = to_internal(model.coordinates[*c], value);
  }
}

}  // namespace

std::vector<double> initial_posture(const model::Model& model, const std::string& preset,
                                    const std::map<std::string, double>& overrides, const std::string& source) {
  std::vector<double> q;
  for (const model::Coordinate& c : model.coordinates) q.push_back(c.default_value);
  if (preset == "stance") {
    for (std::size_t i = 0; i < q.size(); ++i)
      if (!model.coordinates[i].locked) q[i] = 0.0;
    apply(model, q, stance_degrees(), source + " = \"stance\" (method.md 2.2)");
  } else if (preset != "model-default") {
    throw InputError({source, 0, "posture"}, fmt::format("unknown posture \"{}\"; expected stance or model-default", preset));
  }
  apply(model, q, overrides, source);
  return q;
}

}  // namespace stancesweep::rig
