#include "core/model/model.h"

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

}  // namespace stancesweep::model
