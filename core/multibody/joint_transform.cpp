#include "core/multibody/joint_transform.h"

#include <stdexcept>

#include "core/model/functions.h"

namespace stancesweep::multibody {

using namespace SimTK;

namespace {
double axis_value(const model::TransformAxis& axis, const std::vector<double>& q) {
  return model::ScalarFunction(axis.function).value(axis.coordinates.empty() ? 0.0 : q.at(axis.coordinates[0]));
}
UnitVec3 unit(const model::Vec3& v) { return UnitVec3(Vec3(v[0], v[1], v[2])); }
}  // namespace

Transform mobilizer_transform(const model::Joint& joint, const std::vector<double>& q) {
  switch (joint.type) {
    case model::JointType::Weld: return Transform();
    case model::JointType::Pin: return Transform(Rotation(q.at(0), ZAxis));
    case model::JointType::Slider: return Transform(Vec3(q.at(0), 0, 0));
    case model::JointType::Ball: return Transform(Rotation(BodyRotationSequence, q.at(0), XAxis, q.at(1), YAxis, q.at(2), ZAxis));
    case model::JointType::Free:
      return Transform(Rotation(BodyRotationSequence, q.at(0), XAxis, q.at(1), YAxis, q.at(2), ZAxis),
                       Vec3(q.at(3), q.at(4), q.at(5)));
    case model::JointType::Custom: break;
  }
  const auto& st = joint.spatial_transform;
  Rotation R = Rotation(axis_value(st[0], q), unit(st[0].axis)) * Rotation(axis_value(st[1], q), unit(st[1].axis)) *
               Rotation(axis_value(st[2], q), unit(st[2].axis));
  Vec3 p = axis_value(st[3], q) * Vec3(unit(st[3].axis)) + axis_value(st[4], q) * Vec3(unit(st[4].axis)) +
           axis_value(st[5], q) * Vec3(unit(st[5].axis));
  return Transform(R, p);
}

Transform offset_transform(const model::Vec3& translation, const model::Vec3& xyz) {
  return Transform(Rotation(BodyRotationSequence, xyz[0], XAxis, xyz[1], YAxis, xyz[2], ZAxis),
                   Vec3(translation[0], translation[1], translation[2]));
}

Transform frame_in_body(const model::Model& m, int frame) {
  if (m.frame_is_body(frame)) return Transform();
  const model::OffsetFrame& f = m.offset_frame(frame);
  return frame_in_body(m, f.parent) * offset_transform(f.translation, f.orientation);
}

std::vector<Transform> body_poses(const model::Model& model, const std::vector<double>& q) {
  std::vector<Transform> X_GB(model.bodies.size());
  std::vector<bool> known(model.bodies.size(), false);
  known[0] = true;
  for (std::size_t placed = 1; placed < model.bodies.size();) {
    for (const model::Joint& j : model.joints) {
      if (!known[j.parent_body] || known[j.child_body]) continue;
      std::vector<double> qj;
      for (int c : j.coordinates) qj.push_back(q.at(c));
      X_GB[j.child_body] = X_GB[j.parent_body] * frame_in_body(model, j.parent_frame) * mobilizer_transform(j, qj) *
                           ~frame_in_body(model, j.child_frame);
      known[j.child_body] = true;
      ++placed;
    }
  }
  return X_GB;
}

}  // namespace stancesweep::multibody
