#pragma once
// OpenSim 4.6's Thelen2003Muscle as pure functions on plain structs: the curves, the
// fixed-width pennation model, first-order activation dynamics, the compliant- and
// rigid-tendon muscle state and the fibre-tendon equilibrium. No Simbody, no state
// kept between calls: safe from any thread. docs/muscle-models.md gives the formulas,
// their sources and every place where we chose between OpenSim and the paper.
//
// Units are SI (m, s, N, rad). Normalised quantities follow OpenSim: fibre length over
// optimal_fiber_length, tendon strain = tendon length / tendon_slack_length - 1, forces
// over max_isometric_force, fibre velocity over max_contraction_velocity *
// optimal_fiber_length (positive = lengthening).
#include <string>

#include "core/model/model.h"

namespace stancesweep::muscle {

using model::ThelenParameters;

// A curve's value and its first derivative with respect to the curve's argument.
struct CurvePoint {
  double value = 0.0;
  double slope = 0.0;
};

// ------------------------------------------------------------------ curves
// Gaussian active force-length multiplier f_AL(norm fibre length) (Thelen 2003 eq. 2).
CurvePoint active_force_length(const ThelenParameters& p, double norm_fiber_length);

// Exponential passive force-length multiplier f_PE (Thelen 2003 eq. 3); zero at and
// below the optimal length, as OpenSim has it (the paper's form is negative there).
CurvePoint passive_force_length(const ThelenParameters& p, double norm_fiber_length);

// Where the tendon curve's exponential toe meets its linear part, for FmaxTendonStrain.
struct TendonToe {
  double strain = 0.0;            // Thelen's 0.609 * FmaxTendonStrain, unrounded
  double linear_stiffness = 0.0;  // slope of the linear part: normalised force per unit strain
};
TendonToe tendon_toe(double fmax_tendon_strain);

// Normalised tendon force f_SE(tendon strain): zero when slack, exponential toe, then linear.
CurvePoint tendon_force_strain(const ThelenParameters& p, double tendon_strain);

// The strain at which the tendon carries `norm_tendon_force` (the inverse of
// tendon_force_strain); 0 (slack length) for a force <= 0.
double tendon_strain_at_force(const ThelenParameters& p, double norm_tendon_force);

// Thelen 2003 eqs. 6-7: normalised fibre velocity at force-velocity multiplier `fv` and
// (clamped) activation, linearly extrapolated for fv <= 0 and for
// fv >= fv_linear_extrap_threshold * Flen, as OpenSim does so that every force has a
// velocity. slope = d velocity / d fv.
CurvePoint fiber_velocity_at_multiplier(const ThelenParameters& p, double activation, double fv);

// The force-velocity multiplier f_V at a normalised fibre velocity: the exact inverse of
// fiber_velocity_at_multiplier, floored at 0 like OpenSim's. slope = d fv / d velocity.
CurvePoint force_velocity_multiplier(const ThelenParameters& p, double activation, double norm_fiber_velocity);

// --------------------------------------------------------------- pennation
// Fixed-width (constant-height) parallelogram: fibre length * sin(pennation) = height.
struct Pennation {
  double height_m = 0.0;            // optimal_fiber_length * sin(pennation_angle_at_optimal)
  double min_fiber_length_m = 0.0;  // fibre length at maximum_pennation_angle
  double max_angle_rad = 0.0;
  bool pennated = false;  // pennation at optimal above machine epsilon
};
Pennation pennation_model(const ThelenParameters& p);

// Pennation angle at a fibre length; maximum_pennation_angle at or below the minimum
// fibre length. slope = d angle / d fibre length (rad/m).
CurvePoint pennation_angle(const Pennation& pen, double fiber_length_m);

// Fibre length whose projection on the tendon is path length - tendon length; the
// minimum fibre length when that projection is shorter than the minimum's.
double fiber_length_from_geometry_m(const Pennation& pen, double path_length_m, double tendon_length_m);

// ------------------------------------------------------------- activation
// Activation as the muscle uses it: clamped to [minimum_activation, 1].
double clamp_activation(const ThelenParameters& p, double activation);

// First-order activation dynamics da/dt (1/s) for an excitation (Thelen 2003 eq. 1 with
// OpenSim's activation clamping); the excitation is used as given (callers apply control bounds).
double activation_rate_per_s(const ThelenParameters& p, double activation, double excitation);

// ----------------------------------------------------------- muscle state
// Everything OpenSim's MuscleLengthInfo, FiberVelocityInfo and MuscleDynamicsInfo hold
// for a Thelen2003Muscle. Forces are tensions (positive pulls); stiffnesses are
// d force / d length. While the fibre is clamped its forces and the stiffnesses are
// zero; the compliant tendon still reports tendon_force_N, and both variants report
// passive_fiber_force_N (and the rigid one its infinite tendon stiffness).
struct ThelenState {
  double activation = 0.0;      // clamped to [minimum_activation, 1]
  double fiber_length_m = 0.0;  // never below the minimum fibre length
  double norm_fiber_length = 0.0;
  double pennation_rad = 0.0;
  double fiber_length_along_tendon_m = 0.0;
  double tendon_length_m = 0.0;
  double tendon_strain = 0.0;
  double active_force_length = 0.0;   // f_AL
  double passive_force_length = 0.0;  // f_PE
  double force_velocity = 0.0;        // f_V (1 while clamped)

  // The fibre-length state derivative is fiber_velocity_m_per_s.
  double fiber_velocity_m_per_s = 0.0;
  double norm_fiber_velocity = 0.0;
  double fiber_velocity_along_tendon_m_per_s = 0.0;
  double pennation_angular_velocity_rad_per_s = 0.0;
  double tendon_velocity_m_per_s = 0.0;
  // At the minimum fibre length and not lengthening: OpenSim's unilateral constraint
  // holds the fibre, its velocity is zero and it transmits no force.
  bool fiber_clamped = false;

  double tendon_force_N = 0.0;
  double fiber_force_N = 0.0;  // active + passive, along the fibre
  double fiber_force_along_tendon_N = 0.0;
  double active_fiber_force_N = 0.0;   // a f_AL f_V F_max, along the fibre
  double passive_fiber_force_N = 0.0;  // f_PE F_max, along the fibre

  double fiber_stiffness_N_per_m = 0.0;               // d fibre force / d fibre length at constant f_V
  double fiber_stiffness_along_tendon_N_per_m = 0.0;  // d (force along tendon) / d (length along tendon)
  double tendon_stiffness_N_per_m = 0.0;              // infinite for the rigid tendon
  double muscle_stiffness_N_per_m = 0.0;              // fibre along tendon in series with tendon
};

// Compliant tendon, fibre length a state. The fibre velocity is the one at which the
// fibre force along the tendon equals the tendon force (the force-velocity curve run
// backwards), as OpenSim's compliant Thelen2003Muscle computes it.
ThelenState compliant_tendon_state(const ThelenParameters& p, double activation, double path_length_m,
                                   double path_lengthening_speed_m_per_s, double fiber_length_m);

// Rigid tendon at its slack length; fibre length and velocity follow from the path
// (f_V = 1 at zero speed). Zero force when the fibre would be at its minimum length.
ThelenState rigid_tendon_state(const ThelenParameters& p, double activation, double path_length_m,
                               double path_lengthening_speed_m_per_s);

// Springs in series. An infinite stiffness leaves the other one; a zero one gives zero.
double series_stiffness_N_per_m(double first_N_per_m, double second_N_per_m);

// ------------------------------------------------------------ equilibrium
enum class EquilibriumStatus {
  Converged,          // |residual| below the tolerance
  FiberAtLowerBound,  // the fibre pulls harder than the tendon even at its minimum length
  NotConverged,       // no fibre length met the tolerance; `message` says why
};

struct EquilibriumOptions {
  double tolerance_N = 1e-9;
  int max_iterations = 200;
};

struct FiberEquilibrium {
  EquilibriumStatus status = EquilibriumStatus::NotConverged;
  double fiber_length_m = 0.0;
  double residual_N = 0.0;  // fibre force along tendon minus tendon force there
  int iterations = 0;
  std::string message;  // empty when converged
};

// The fibre length at which the fibre force along the tendon equals the tendon force
// (OpenSim's computeInitialFiberEquilibrium): the path speed is shared between tendon
// and fibre in proportion to their stiffnesses, which sets f_V. Bracketed Newton from
// OpenSim's starting guess (tendon 1 % stretched); never more than max_iterations steps.
FiberEquilibrium solve_fiber_equilibrium(const ThelenParameters& p, double activation, double path_length_m,
                                         double path_lengthening_speed_m_per_s, const EquilibriumOptions& options = {});

}  // namespace stancesweep::muscle
