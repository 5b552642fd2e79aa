#include "core/forces/joint_torques.h"

#include <stdexcept>
#include <string>

namespace stancesweep::forces {

using namespace SimTK;

void JointTorques::realizeTopology(State& state) const {
  torques_ = state.allocateDiscreteVariable(subsystem_, Stage::Dynamics, new Value<Vector>(Vector(size(), 0.0)));
}

void JointTorques::set_torques(State& state, const std::vector<double>& torques) const {
  if (torques.size() != slots_.size())
    throw std::invalid_argument("JointTorques::set_torques: " + std::to_string(torques.size()) + " torques for " +
                                std::to_string(slots_.size()) + " joint actuators");
  Vector& t = Value<Vector>::updDowncast(state.updDiscreteVariable(subsystem_, torques_)).upd();
  for (int k = 0; k < size(); ++k) t[k] = torques[k];
}

std::vector<double> JointTorques::torques(const State& state) const {
  const Vector& t = Value<Vector>::downcast(state.getDiscreteVariable(subsystem_, torques_)).get();
  std::vector<double> out(std::size_t(t.size()));
  for (int k = 0; k < t.size(); ++k) out[std::size_t(k)] = t[k];
  return out;
}

void JointTorques::calcForce(const State& state, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobility_forces) const {
  const Vector& t = Value<Vector>::downcast(state.getDiscreteVariable(subsystem_, torques_)).get();
  for (int k = 0; k < size(); ++k)
    matter_.getMobilizedBody(slots_[k].mobod).applyOneMobilityForce(state, slots_[k].mobility, t[k], mobility_forces);
}

}  // namespace stancesweep::forces
