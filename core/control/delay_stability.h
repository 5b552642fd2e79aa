#pragma once
// The closed-form stability region of an inverted pendulum under delayed PD
// torque feedback, the reference the delay machinery is verified against.
//
// Plant (linearised about upright): I q'' = G q + T(t), with I the moment of
// inertia about the pin and G = m g l the gravitational stiffness; feedback
// T(t) = -Kp q(t - d) - Kd q'(t - d). Its characteristic equation is the
// quasi-polynomial
//     f(s) = I s^2 - G + (Kp + Kd s) e^(-s d) = 0.
// D-subdivision: roots cross the imaginary axis only where f(0) = 0 (Kp = G)
// or f(i w) = 0 for some w > 0, that is on the curve
//     Kp(w) = (I w^2 + G) cos(w d),   Kd(w) = (I w^2 + G) sin(w d) / w.
// The stable region is the one bounded by Kp = G and this curve from w = 0 to
// its first return to Kp = G; it exists only for d below sqrt(2 I / G)
// (G. Stepan, Retarded dynamical systems, 1989; the same plant is the usual
// model of standing sway under delayed feedback).
//
// Everything here is computed from f alone, independently of any simulation.
namespace stancesweep::control {

struct DelayedPdPlant {
  double inertia_kg_m2 = 0.0;         // I
  double gravity_stiffness_Nm = 0.0;  // G = m g l (N m per rad)
  double delay_s = 0.0;               // d
};

struct GainInterval {
  double lower = 0.0, upper = 0.0;  // open interval; empty when lower >= upper
  bool empty() const { return !(lower < upper); }
};

// The gains for which s = i w (w > 0) is a root.
struct BoundaryGains {
  double kp_Nm_per_rad = 0.0, kd_Nms_per_rad = 0.0;
};
BoundaryGains imaginary_root_gains(const DelayedPdPlant& plant, double w_rad_per_s);

// sqrt(2 I / G): no PD gains stabilise a longer delay.
double critical_delay_s(const DelayedPdPlant& plant);

// The derivative gains for which some proportional gain is stabilising:
// (G d, Kd(w1)), w1 the curve's first return to Kp = G. Empty beyond the
// critical delay.
GainInterval stabilising_derivative_gains(const DelayedPdPlant& plant);

// At a derivative gain, the stabilising proportional gains: (G, Kp on the
// curve where Kd(w) = kd). Empty if kd is outside stabilising_derivative_gains.
GainInterval stabilising_proportional_gains(const DelayedPdPlant& plant, double kd_Nms_per_rad);

// Number of roots of f in the open right half-plane, by the argument
// principle along the imaginary axis: for a retarded quasi-polynomial of
// degree 2 the argument of f(i w) changes by pi (1 - N) from w = 0 to infinity.
// An independent check of the D-subdivision (no root may lie on the axis).
int unstable_root_count(const DelayedPdPlant& plant, double kp_Nm_per_rad, double kd_Nms_per_rad);

}  // namespace stancesweep::control
