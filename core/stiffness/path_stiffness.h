#pragma once
// The path side of joint stiffness (method.md 4) for any tension element along a muscle
// path: lengths and moment arms at a coordinate q and at q -+ a step with every other
// coordinate held, the conditional path points that switch within that step, and each
// path's contribution to k = -d tau / d q, analytically or by a central difference.
// Everything works on copies of the given State: the system and the paths are shared
// read-only, so any number of threads may call these at once, each with its own State.
#include <string>
#include <vector>

#include "core/common/simbody.h"
#include "core/multibody/model_system.h"
#include "core/path/geometry_path.h"

namespace stancesweep::stiffness {

// One path at one value of the coordinate.
struct PathKinematics {
  double length_m = 0.0;
  double moment_arm_m = 0.0;       // r = -dl/dq (m, or dimensionless for a translational q)
  std::vector<int> active_points;  // GeometryPath::points indices of the active path points, in path order
};

// Every path (in the order of `paths`) at q - step, q and q + step.
struct PathsAroundCoordinate {
  int coordinate = -1;
  double q = 0.0;     // rad or m
  double step = 0.0;  // rad or m
  std::vector<PathKinematics> below, at, above;

  // dr/dq by the central difference over the step (m/rad).
  double moment_arm_derivative(int path) const;
};

// The speeds of `state` play no part: only positions are realized (on copies).
PathsAroundCoordinate sample_paths_around(const multibody::ModelSystem& system,
                                          const std::vector<path::MusclePath>& paths, const SimTK::State& state,
                                          int coordinate, double step);

// A conditional path point that turns on or off between q - step and q + step: path
// length has a kink there and no derivative in q means anything.
struct ConditionalSwitch {
  int path = -1;          // index into `paths`
  int muscle = -1;        // model muscle index
  int point = -1;         // GeometryPath::points index
  double switch_at = 0.0; // coordinate value where the point's activity changes (to rounding)
  std::string message;    // names the muscle, the point, the coordinate and the values
};

std::vector<ConditionalSwitch> conditional_switches(const multibody::ModelSystem& system,
                                                    const std::vector<path::MusclePath>& paths,
                                                    const SimTK::State& state, const PathsAroundCoordinate& around);

// Analytical: r^2 k - (dr/dq) T for tension T (N) and element stiffness k = dT/dl (N/m).
double analytical_path_contribution_Nm_per_rad(double moment_arm_m, double moment_arm_derivative_m_per_rad,
                                               double tension_N, double stiffness_N_per_m);

// Numerical: -(T(q + step) r(q + step) - T(q - step) r(q - step)) / (2 step), the tensions
// those of the element at the two perturbed path lengths.
double numerical_path_contribution_Nm_per_rad(const PathsAroundCoordinate& around, int path, double tension_below_N,
                                              double tension_above_N);

}  // namespace stancesweep::stiffness
