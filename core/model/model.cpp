#include "core/model/model.h"

#include <set>

namespace stancesweep::model {

namespace {
template <class T>
std::optional<int> find_named(const std::vector<T>& items, const std::string& name) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return int(i);
  return std::nullopt;
}
}  // namespace

std::string Model::frame_path(int frame) const {
  if (frame_is_body(frame)) return frame == 0 ? "/ground" : "/bodyset/" + bodies[frame].name;
  return offset_frame(frame).path;
}

int Model::frame_body(int frame) const {
  while (!frame_is_body(frame)) frame = offset_frame(frame).parent;
  return frame;
}

std::optional<int> Model::find_body(const std::string& name) const { return find_named(bodies, name); }
std::optional<int> Model::find_coordinate(const std::string& name) const { return find_named(coordinates, name); }
std::optional<int> Model::find_muscle(const std::string& name) const { return find_named(muscles, name); }
std::optional<int> Model::find_joint(const std::string& name) const { return find_named(joints, name); }

double Model::total_mass() const {
  double m = 0.0;
  for (const Body& b : bodies) m += b.mass;
  return m;
}

std::vector<int> coordinates_no_muscle_spans(const Model& model) {
  // The joints from a body up to ground, by the body each joint moves.
  std::vector<int> parent_joint(model.bodies.size(), -1);
  for (std::size_t j = 0; j < model.joints.size(); ++j) parent_joint.at(model.joints[j].child_body) = int(j);
  auto chain = [&](int body) {
    std::set<int> joints;
    for (int b = body; b > 0 && parent_joint[b] >= 0; b = model.joints[parent_joint[b]].parent_body)
      if (!joints.insert(parent_joint[b]).second) break;  // a loop: stop
    return joints;
  };
  std::set<int> spanned;
  for (const Muscle& muscle : model.muscles) {
    std::set<int> bodies;
    for (const PathPoint& p : muscle.path.points) bodies.insert(model.frame_body(p.frame));
    for (int a : bodies)
      for (int b : bodies) {
        if (a >= b) continue;
        const std::set<int> ca = chain(a), cb = chain(b);
        for (int j : ca) if (!cb.count(j)) spanned.insert(j);
        for (int j : cb) if (!ca.count(j)) spanned.insert(j);
      }
  }
  std::vector<int> out;
  for (std::size_t c = 0; c < model.coordinates.size(); ++c) {
    const int j = model.coordinates[c].joint;
    if (j < 0 || model.joints[j].parent_body == 0 || spanned.count(j)) continue;
    out.push_back(int(c));
  }
  return out;
}

}  // namespace stancesweep::model
