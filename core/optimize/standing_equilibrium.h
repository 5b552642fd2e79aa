#pragma once
// Standing equilibrium on the platform (method.md 2.2, issue 4 item 1). With the
// joint angles of the posture fixed, the model rests on its foot spheres like
// one rigid body: its free root must carry no net force or moment. Muscles,
// bushings and limits are internal and apply none, so gravity and contact alone
// decide it. We solve the root's height (vertical force balance) and its tilt
// and list (the two tipping moments: the centre of pressure moves under the COM);
// tilt and list change by small amounts, reported. The horizontal position
// places the base of support's centroid at the platform's centre.
#include <string>
#include <vector>

#include "core/simulate/stance_model.h"

namespace stancesweep::optimize {

struct EquilibriumOptions {
  double tolerance = 1e-10;  // N on the height, N m on tilt and list (weight ~740 N: 1e-13 relative)
  int max_iterations = 60;
};

struct StandingEquilibrium {
  bool converged = false;
  std::string message;
  int iterations = 0;
  std::vector<double> q;            // the posture with the solved root coordinates
  double residual = 0.0;            // largest root generalized force left, N or N m
  double tilt_change_rad = 0.0;     // solved minus nominal
  double list_change_rad = 0.0;
  SimTK::Vec3 com_m{0.0};
  SimTK::Vec3 cop_m{0.0};           // centre of pressure on the platform
  simulate::Point2 bos_centroid_m{0.0, 0.0};
  double total_normal_force_N = 0.0;  // carries the body weight
};

StandingEquilibrium solve_standing_equilibrium(const simulate::StanceModel& model, const std::vector<double>& nominal_q,
                                               const EquilibriumOptions& options = {});

// Generalized forces of gravity and foot contact alone at a state (Velocity stage),
// indexed by u.
SimTK::Vector gravity_and_contact_forces(const simulate::StanceModel& model, const SimTK::State& state);

}  // namespace stancesweep::optimize
