#pragma once
// Verification model (a) of method.md 4: one body on a 1-DOF pin (about ground z) held by
// a Simbody Force::LinearBushing. Simbody refuses negative spring constants, so a set
// stiffness k < 0 comes from the bushing's geometry instead: its frames sit `offset_m`
// off the pin axis and the body is turned a quarter turn (q0 = pi/2), where a lateral
// (frame y) translational stiffness k_y gives the pin -k_y offset^2 exactly
// (E = k_y offset^2 sin^2(q) / 2). With torsional stiffness k_z about the pin the pin's
// stiffness at q0 is k_z - k_y offset^2.
#include <algorithm>

#include "core/common/simbody.h"

namespace stancesweep::test {

struct PinWithBushing {
  static constexpr double kOffset_m = 0.5;
  static constexpr double kQuarterTurn_rad = 1.5707963267948966;

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Force::Gravity gravity{forces, matter, SimTK::Vec3(0, -9.80665, 0)};
  SimTK::MobilizedBody::Pin body;
  SimTK::Force::LinearBushing bushing;
  SimTK::State state;

  // 1 kg, centre of mass 0.2 m along the body's x axis.
  static SimTK::Body::Rigid rod() {
    return SimTK::Body::Rigid(SimTK::MassProperties(1.0, SimTK::Vec3(0.2, 0, 0), SimTK::UnitInertia(0.1)));
  }

  explicit PinWithBushing(double set_stiffness_Nm_per_rad, double q0_rad = kQuarterTurn_rad)
      : body(matter.Ground(), SimTK::Transform(), rod(), SimTK::Transform()),
        bushing(forces, matter.Ground(), SimTK::Transform(SimTK::Vec3(kOffset_m, 0, 0)), body,
                SimTK::Transform(SimTK::Vec3(kOffset_m, 0, 0)),
                bushing_stiffness(set_stiffness_Nm_per_rad), SimTK::Vec6(0)) {
    state = system.realizeTopology();
    body.setOneQ(state, 0, q0_rad);
  }

  // Torsion about z for k >= 0, lateral translation for k < 0 (see above).
  static SimTK::Vec6 bushing_stiffness(double k_Nm_per_rad) {
    return SimTK::Vec6(0, 0, std::max(k_Nm_per_rad, 0.0), 0, std::max(-k_Nm_per_rad, 0.0) / (kOffset_m * kOffset_m), 0);
  }
  SimTK::QIndex q() const { return body.getFirstQIndex(state); }
  SimTK::UIndex u() const { return body.getFirstUIndex(state); }
};

}  // namespace stancesweep::test
