#include "core/multibody/body_snapshot.h"

namespace stancesweep::multibody {

BodySnapshot::BodySnapshot(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state, bool velocities) {
  const int n = matter.getNumBodies();
  X_GB.reserve(n);
  for (SimTK::MobilizedBodyIndex b(0); b < n; ++b) X_GB.push_back(matter.getMobilizedBody(b).getBodyTransform(state));
  if (!velocities) return;
  V_GB.reserve(n);
  for (SimTK::MobilizedBodyIndex b(0); b < n; ++b) V_GB.push_back(matter.getMobilizedBody(b).getBodyVelocity(state));
}

}  // namespace stancesweep::multibody
