#pragma once
// The stance rig added to an imported model (method.md 2.1): a support platform
// whose anteroposterior (ground x) position is prescribed by the smooth step of
// method.md 6, contact spheres on the feet against a half-space on top of the
// platform, bushings at the knees and the back, and coordinate limit forces on
// the knees and lumbar extension.
//
// The platform displacement D of a task and the perturbation's duration live in
// the State (set_displacement, set_duration), so one built system serves every
// displacement and every duration.
#include <vector>

#include "core/common/simbody.h"
#include "core/forces/sphere_plane_contact.h"
#include "core/multibody/model_system.h"
#include "core/rig/anatomy.h"
#include "core/rig/rig_settings.h"

namespace stancesweep::rig {

// x(t) = D s((t + duration) / duration): the platform moves during [-duration, 0].
class PlatformMotion : public SimTK::Motion::Custom::Implementation {
 public:
  PlatformMotion(SimTK::SubsystemIndex matter, double duration_s) : subsystem_(matter), duration_s_(duration_s) {}
  SimTK::Motion::Level getLevel(const SimTK::State&) const override { return SimTK::Motion::Position; }
  void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override;
  void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qdot) const override;
  void calcPrescribedPositionDotDot(const SimTK::State& s, int nq, SimTK::Real* qdotdot) const override;
  void realizeTopology(SimTK::State& state) const override;

  double displacement(const SimTK::State& s) const;
  void set_displacement(SimTK::State& s, double displacement_m) const;
  // The duration the system was built with, unless set in the State.
  double duration(const SimTK::State& s) const;
  void set_duration(SimTK::State& s, double duration_s) const;
  // Platform position, velocity and acceleration at time t for displacement D.
  static SimTK::Vec3 profile(double displacement_m, double duration_s, double t);

 private:
  SimTK::SubsystemIndex subsystem_;
  double duration_s_;
  // Assigned once while the topology is realized, before any simulation starts.
  mutable SimTK::DiscreteVariableIndex displacement_;
  mutable SimTK::DiscreteVariableIndex duration_;
};

struct StanceRig {
  SimTK::MobilizedBodyIndex platform;
  const forces::SpherePlaneContact* contact = nullptr;  // owned by the force subsystem
  const PlatformMotion* motion = nullptr;               // owned by the platform's Motion
  void set_displacement(SimTK::State& s, double displacement_m) const { motion->set_displacement(s, displacement_m); }
  void set_duration(SimTK::State& s, double duration_s) const { motion->set_duration(s, duration_s); }
};

// Adds the rig to a ModelSystem whose topology is not realized yet. `posture`
// holds every model coordinate's initial value (bushings are neutral there).
StanceRig add_stance_rig(multibody::ModelSystem& ms, const RigSection& settings, const Anatomy& anatomy,
                         double perturbation_duration_s, const std::vector<double>& posture);

}  // namespace stancesweep::rig
