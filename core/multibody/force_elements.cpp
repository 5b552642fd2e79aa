#include "core/multibody/force_elements.h"

namespace stancesweep::multibody {

using namespace SimTK;

namespace {

using Elements = std::vector<std::shared_ptr<Force::Custom::Implementation>>;

class ForceElementsGuts : public ForceSubsystem::Guts {
 public:
  ForceElementsGuts() : ForceSubsystem::Guts("StanceSweep force elements", "1") {}

  // Copies share the (immutable) elements.
  Subsystem::Guts* cloneImpl() const override { return new ForceElementsGuts(*this); }

  Elements elements;

  int realizeSubsystemTopologyImpl(State& s) const override {
    for (const auto& e : elements) e->realizeTopology(s);
    return 0;
  }
  int realizeSubsystemModelImpl(State& s) const override {
    for (const auto& e : elements) e->realizeModel(s);
    return 0;
  }
  int realizeSubsystemInstanceImpl(const State& s) const override {
    for (const auto& e : elements) e->realizeInstance(s);
    return 0;
  }
  int realizeSubsystemTimeImpl(const State& s) const override {
    for (const auto& e : elements) e->realizeTime(s);
    return 0;
  }
  int realizeSubsystemPositionImpl(const State& s) const override {
    for (const auto& e : elements) e->realizePosition(s);
    return 0;
  }
  int realizeSubsystemVelocityImpl(const State& s) const override {
    for (const auto& e : elements) e->realizeVelocity(s);
    return 0;
  }
  // The system zeroed its force arrays before the force subsystems run.
  int realizeSubsystemDynamicsImpl(const State& s) const override {
    const MultibodySystem& mbs = getMultibodySystem();
    Vector_<SpatialVec>& body = mbs.updRigidBodyForces(s, Stage::Dynamics);
    Vector_<Vec3>& particles = mbs.updParticleForces(s, Stage::Dynamics);
    Vector& mobility = mbs.updMobilityForces(s, Stage::Dynamics);
    for (const auto& e : elements) e->calcForce(s, body, particles, mobility);
    for (const auto& e : elements) e->realizeDynamics(s);
    return 0;
  }
  int realizeSubsystemAccelerationImpl(const State& s) const override {
    for (const auto& e : elements) e->realizeAcceleration(s);
    return 0;
  }
  int realizeSubsystemReportImpl(const State& s) const override {
    for (const auto& e : elements) e->realizeReport(s);
    return 0;
  }
  Real calcPotentialEnergy(const State& s) const override {
    Real energy = 0;
    for (const auto& e : elements) energy += e->calcPotentialEnergy(s);
    return energy;
  }
};

ForceElementsGuts& elements_of(ForceElements& f) { return static_cast<ForceElementsGuts&>(f.updRep()); }
const ForceElementsGuts& elements_of(const ForceElements& f) { return static_cast<const ForceElementsGuts&>(f.getRep()); }

}  // namespace

ForceElements::ForceElements(MultibodySystem& system) {
  adoptSubsystemGuts(new ForceElementsGuts());
  system.addForceSubsystem(*this);  // the system owns the guts from here on
}

void ForceElements::add_element(std::shared_ptr<Force::Custom::Implementation> element) {
  elements_of(*this).elements.push_back(std::move(element));
  elements_of(*this).invalidateSubsystemTopologyCache();
}

int ForceElements::size() const { return int(elements_of(*this).elements.size()); }

const Force::Custom::Implementation& ForceElements::element(int i) const { return *elements_of(*this).elements.at(i); }

void ForceElements::add_forces(const State& state, const std::vector<int>& which, Vector_<SpatialVec>& body_forces,
                               Vector& mobility_forces) const {
  Vector_<Vec3> particles;
  for (int i : which) elements_of(*this).elements.at(i)->calcForce(state, body_forces, particles, mobility_forces);
}

void GravityForce::calcForce(const State& state, Vector_<SpatialVec>& body_forces, Vector_<Vec3>&, Vector&) const {
  for (MobilizedBodyIndex b(1); b < matter_.getNumBodies(); ++b) {
    const MobilizedBody& mb = matter_.getMobilizedBody(b);
    const MassProperties& mp = mb.getBodyMassProperties(state);
    const Vec3 force = mp.getMass() * gravity_;
    body_forces[b] += SpatialVec((mb.getBodyRotation(state) * mp.getMassCenter()) % force, force);
  }
}

Real GravityForce::calcPotentialEnergy(const State& state) const {
  Real energy = 0;
  for (MobilizedBodyIndex b(1); b < matter_.getNumBodies(); ++b) {
    const MobilizedBody& mb = matter_.getMobilizedBody(b);
    const MassProperties& mp = mb.getBodyMassProperties(state);
    energy -= mp.getMass() * ~gravity_ * mb.findStationLocationInGround(state, mp.getMassCenter());
  }
  return energy;
}

}  // namespace stancesweep::multibody
