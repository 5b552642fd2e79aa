#pragma once
// The quintic smooth step s(u) = 10u^3 - 15u^4 + 6u^5 on [0, 1], constant outside:
// zero slope and curvature at both ends. Used for the platform displacement
// profile (method.md 6) and for OpenSim's CoordinateLimitForce stiffness ramp
// (SimTK::Function::Step has the same shape).
namespace stancesweep {

struct SmoothStep {
  double s = 0.0;    // s(u)
  double ds = 0.0;   // ds/du
  double dds = 0.0;  // d2s/du2
};

inline SmoothStep smooth_step(double u) {
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  double u2 = u * u;
  return {u2 * u * (10.0 + u * (-15.0 + 6.0 * u)), 30.0 * u2 * (1.0 - u) * (1.0 - u), 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)};
}

}  // namespace stancesweep
