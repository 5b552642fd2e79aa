#include "core/stiffness/curve_curvature.h"

namespace stancesweep::stiffness {

namespace {
// Thelen 2003 eq. 4's toe shape factor k_toe, the constant core/muscle's tendon curve uses
// (the tests compare these curvatures with differences of core/muscle's slopes).
constexpr double kToeShape = 3.0;
}  // namespace

double active_force_length_curvature(const muscle::ThelenParameters& p, double norm_fiber_length) {
  const double stretch = norm_fiber_length - 1.0;
  const double value = muscle::active_force_length(p, norm_fiber_length).value;
  return value * (4.0 * stretch * stretch / (p.KshapeActive * p.KshapeActive) - 2.0 / p.KshapeActive);
}

double passive_force_length_curvature(const muscle::ThelenParameters& p, double norm_fiber_length) {
  // The exponential's slope grows at its own rate; below the optimal length the curve is 0.
  return p.KshapePassive / p.FmaxMuscleStrain * muscle::passive_force_length(p, norm_fiber_length).slope;
}

double tendon_force_strain_curvature(const muscle::ThelenParameters& p, double tendon_strain) {
  const muscle::TendonToe toe = muscle::tendon_toe(p.FmaxTendonStrain);
  if (tendon_strain > toe.strain) return 0.0;  // linear part
  // In the toe the slope is an exponential of rate k_toe / e_toe; slack gives slope 0.
  return kToeShape / toe.strain * muscle::tendon_force_strain(p, tendon_strain).slope;
}

}  // namespace stancesweep::stiffness
