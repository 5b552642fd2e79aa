#include "core/forces/coordinate_limit.h"

#include "core/common/smooth_step.h"

namespace stancesweep::forces {

double coordinate_limit_force(const CoordinateLimitParameters& p, double q, double qdot) {
  // Stiffness rises from 0 to K over [upper, upper + transition] (and mirrored below
  // the lower limit); the same ramps, normalised, switch the damping on.
  const double up = smooth_step((q - p.upper_limit) / p.transition).s;
  const double low = 1.0 - smooth_step((q - (p.lower_limit - p.transition)) / p.transition).s;
  const double spring = -p.upper_stiffness * up * (q - p.upper_limit) + p.lower_stiffness * low * (p.lower_limit - q);
  return spring - p.damping * (up + low) * qdot;
}

void CoordinateLimit::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                                SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const {
  const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(mobod_);
  mb.applyOneMobilityForce(state, mobility_, coordinate_limit_force(p_, mb.getOneQ(state, mobility_), mb.getOneU(state, mobility_)),
                           mobility_forces);
}

}  // namespace stancesweep::forces
