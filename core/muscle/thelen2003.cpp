#include "core/muscle/thelen2003.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/muscle/bracketed_newton.h"

namespace stancesweep::muscle {

namespace {

const double kEps = std::numeric_limits<double>::epsilon();
// SimTK::SignificantReal (eps^(7/8)): OpenSim's threshold for "effectively zero".
const double kSignificantReal = std::pow(kEps, 0.875);

// Thelen 2003 tendon toe: exponential shape factor and the normalised force where the toe ends.
constexpr double kToeShape = 3.0;
constexpr double kToeForce = 0.33;

// OpenSim's equilibrium starts from a tendon stretched by 1 % of its slack length.
constexpr double kStartTendonStretch = 1.01;

double norm_velocity_scale_m_per_s(const ThelenParameters& p) {
  return p.max_contraction_velocity * p.optimal_fiber_length;
}

// Thelen 2003 eq. 6 gives velocity = (0.25 + 0.75 a) (F - a f_AL) / b; with F = a f_AL f_V
// the a f_AL cancels, leaving these terms of fv alone.
struct ForceVelocityShape {
  double rate = 0.0;            // 0.25 + 0.75 a
  double eccentric = 0.0;       // (2 + 2/Af) / (Flen - 1), eq. 7's lengthening denominator factor
  double fv_extrapolate = 0.0;  // fv_linear_extrap_threshold * Flen
};

ForceVelocityShape force_velocity_shape(const ThelenParameters& p, double activation) {
  const double a = clamp_activation(p, activation);
  return {0.25 + 0.75 * a, (2.0 + 2.0 / p.Af) / (p.Flen - 1.0), p.fv_linear_extrap_threshold * p.Flen};
}

// Eqs. 6-7 where they are valid, 0 < fv < fv_extrapolate.
CurvePoint thelen_fiber_velocity(const ThelenParameters& p, const ForceVelocityShape& s, double fv) {
  if (fv <= 1.0) {  // shortening: b = a f_AL (1 + fv / Af)
    const double b = 1.0 + fv / p.Af;
    return {s.rate * (fv - 1.0) / b, s.rate * (1.0 + 1.0 / p.Af) / (b * b)};
  }
  const double b = s.eccentric * (p.Flen - fv);  // lengthening
  return {s.rate * (fv - 1.0) / b, s.rate * (p.Flen - 1.0) / (s.eccentric * (p.Flen - fv) * (p.Flen - fv))};
}

// d cos(pennation) / d fibre length for the constant-height parallelogram.
double cos_pennation_slope_per_m(const Pennation& pen, double fiber_length_m) {
  if (pen.height_m == 0.0) return 0.0;  // unpennated: also at zero fibre length
  const double h2 = pen.height_m * pen.height_m, l2 = fiber_length_m * fiber_length_m;
  return h2 / (l2 * fiber_length_m * std::sqrt(1.0 - h2 / l2));
}

// Fibre force (along the fibre) and its slope at constant f_V.
CurvePoint fiber_force(const ThelenParameters& p, double activation, double fv, double fiber_length_m) {
  const double norm_length = fiber_length_m / p.optimal_fiber_length;
  const CurvePoint fal = active_force_length(p, norm_length), fpe = passive_force_length(p, norm_length);
  return {(activation * fal.value * fv + fpe.value) * p.max_isometric_force,
          (activation * fv * fal.slope + fpe.slope) * p.max_isometric_force / p.optimal_fiber_length};
}

// d (fibre force along tendon) / d fibre length: the force's slope projected plus the
// change of the projection itself.
double along_tendon_slope_N_per_m(const Pennation& pen, double fiber_length_m, double cos_pennation,
                                  const CurvePoint& force) {
  return force.slope * cos_pennation + force.value * cos_pennation_slope_per_m(pen, fiber_length_m);
}

// d (force along tendon) / d (fibre length along tendon). At constant height the
// projection grows by 1 / cos(phi) per unit fibre length, hence the factor cos(phi).
double stiffness_along_tendon_N_per_m(const Pennation& pen, double fiber_length_m, double cos_pennation,
                                      const CurvePoint& force) {
  return along_tendon_slope_N_per_m(pen, fiber_length_m, cos_pennation, force) * cos_pennation;
}

double tendon_stiffness_N_per_m(const ThelenParameters& p, const CurvePoint& fse) {
  return fse.slope * p.max_isometric_force / p.tendon_slack_length;
}

// ------------------------------------------------------------- state pieces
void fill_lengths(const ThelenParameters& p, const Pennation& pen, double fiber_length_m, ThelenState& s) {
  s.fiber_length_m = std::max(pen.min_fiber_length_m, fiber_length_m);
  s.norm_fiber_length = s.fiber_length_m / p.optimal_fiber_length;
  s.pennation_rad = pennation_angle(pen, s.fiber_length_m).value;
  s.fiber_length_along_tendon_m = s.fiber_length_m * std::cos(s.pennation_rad);
  s.active_force_length = active_force_length(p, s.norm_fiber_length).value;
  s.passive_force_length = passive_force_length(p, s.norm_fiber_length).value;
}

void set_tendon_length(const ThelenParameters& p, double tendon_length_m, ThelenState& s) {
  s.tendon_length_m = tendon_length_m;
  s.tendon_strain = tendon_length_m / p.tendon_slack_length - 1.0;
}

// Velocities of the fixed-width parallelogram for a given fibre velocity.
void fill_velocities(const ThelenParameters& p, const Pennation& pen, double path_speed_m_per_s,
                     double norm_fiber_velocity, ThelenState& s) {
  s.norm_fiber_velocity = norm_fiber_velocity;
  s.fiber_velocity_m_per_s = norm_fiber_velocity * norm_velocity_scale_m_per_s(p);
  const double sin_pen = std::sin(s.pennation_rad), cos_pen = std::cos(s.pennation_rad);
  // Constant height l sin(phi): d phi/dt = -(dl/dt / l) tan(phi).
  s.pennation_angular_velocity_rad_per_s =
      pen.pennated ? -(s.fiber_velocity_m_per_s / s.fiber_length_m) * std::tan(s.pennation_rad) : 0.0;
  s.fiber_velocity_along_tendon_m_per_s =
      s.fiber_velocity_m_per_s * cos_pen - s.fiber_length_m * sin_pen * s.pennation_angular_velocity_rad_per_s;
  s.tendon_velocity_m_per_s = path_speed_m_per_s - s.fiber_velocity_m_per_s * cos_pen +
                              s.fiber_length_m * sin_pen * s.pennation_angular_velocity_rad_per_s;
}

void fill_fiber_forces(const ThelenParameters& p, const Pennation& pen, ThelenState& s) {
  const double cos_pen = std::cos(s.pennation_rad);
  const CurvePoint force = fiber_force(p, s.activation, s.force_velocity, s.fiber_length_m);
  s.active_fiber_force_N = s.activation * s.active_force_length * s.force_velocity * p.max_isometric_force;
  s.fiber_force_N = force.value;
  s.fiber_force_along_tendon_N = force.value * cos_pen;
  s.fiber_stiffness_N_per_m = force.slope;
  s.fiber_stiffness_along_tendon_N_per_m = stiffness_along_tendon_N_per_m(pen, s.fiber_length_m, cos_pen, force);
}

// OpenSim's initMuscleState shares the path speed between tendon and fibre in
// proportion to their stiffnesses (fibre along tendon : tendon); we take the fibre
// stiffness at f_V = 1. A slack tendon (zero stiffness) gets all of it, as OpenSim's
// separate slack-tendon rule has it.
double shared_speed_force_velocity(const ThelenParameters& p, const Pennation& pen, double activation,
                                   double fiber_length_m, double cos_pen, double tendon_stiffness,
                                   double path_speed_m_per_s) {
  const CurvePoint isometric = fiber_force(p, activation, 1.0, fiber_length_m);
  const double fiber_along = stiffness_along_tendon_N_per_m(pen, fiber_length_m, cos_pen, isometric);
  const double sum = fiber_along + tendon_stiffness;
  const double tendon_speed =
      std::abs(sum) > kSignificantReal ? fiber_along / sum * path_speed_m_per_s : path_speed_m_per_s;
  const double fiber_speed = (path_speed_m_per_s - tendon_speed) * cos_pen;
  return force_velocity_multiplier(p, activation, fiber_speed / norm_velocity_scale_m_per_s(p)).value;
}

// Fibre force along the tendon minus tendon force, and its slope at constant f_V.
CurvePoint equilibrium_residual(const ThelenParameters& p, const Pennation& pen, double activation,
                                double path_length_m, double path_speed_m_per_s, double fiber_length_m) {
  const CurvePoint angle = pennation_angle(pen, fiber_length_m);
  const double cos_pen = std::cos(angle.value), sin_pen = std::sin(angle.value);
  const double tendon_length_m = path_length_m - fiber_length_m * cos_pen;
  const CurvePoint fse = tendon_force_strain(p, tendon_length_m / p.tendon_slack_length - 1.0);
  const double k_tendon = tendon_stiffness_N_per_m(p, fse);
  const double fv =
      shared_speed_force_velocity(p, pen, activation, fiber_length_m, cos_pen, k_tendon, path_speed_m_per_s);
  const CurvePoint force = fiber_force(p, activation, fv, fiber_length_m);
  // d tendon length / d fibre length at fixed path length (= -1 / cos(phi) above the minimum).
  const double tendon_length_slope = -cos_pen + fiber_length_m * sin_pen * angle.slope;
  return {force.value * cos_pen - fse.value * p.max_isometric_force,
          along_tendon_slope_N_per_m(pen, fiber_length_m, cos_pen, force) - k_tendon * tendon_length_slope};
}

FiberEquilibrium at_lower_bound(double fiber_length_m, double residual_N) {
  return {EquilibriumStatus::FiberAtLowerBound, fiber_length_m, residual_N, 0,
          fmt::format("the fibre force along the tendon exceeds the tendon force by {} N even at the minimum "
                      "fibre length {} m",
                      residual_N, fiber_length_m)};
}

}  // namespace

// ------------------------------------------------------------------ curves
CurvePoint active_force_length(const ThelenParameters& p, double norm_fiber_length) {
  const double stretch = norm_fiber_length - 1.0;
  const double value = std::exp(-stretch * stretch / p.KshapeActive);
  return {value, -2.0 * stretch / p.KshapeActive * value};
}

CurvePoint passive_force_length(const ThelenParameters& p, double norm_fiber_length) {
  if (!(norm_fiber_length > 1.0)) return {};
  const double rate = p.KshapePassive / p.FmaxMuscleStrain;
  const double grown = std::exp(rate * (norm_fiber_length - 1.0));
  const double scale = std::exp(p.KshapePassive) - 1.0;
  return {(grown - 1.0) / scale, rate * grown / scale};
}

// Continuity of value and slope at the toe's end, with f_SE(FmaxTendonStrain) = 1, gives
// toe strain = 99 e0 e^3 / (166 e^3 - 67) and linear slope = 0.67 / (e0 - toe strain)
// (OpenSim's exact forms of Thelen's rounded 0.609 e0 and 1.712 / e0).
TendonToe tendon_toe(double fmax_tendon_strain) {
  const double e3 = std::exp(kToeShape);
  const double toe_strain = 99.0 * fmax_tendon_strain * e3 / (166.0 * e3 - 67.0);
  return {toe_strain, (1.0 - kToeForce) / (fmax_tendon_strain - toe_strain)};
}

CurvePoint tendon_force_strain(const ThelenParameters& p, double tendon_strain) {
  const TendonToe toe = tendon_toe(p.FmaxTendonStrain);
  if (tendon_strain > toe.strain)
    return {toe.linear_stiffness * (tendon_strain - toe.strain) + kToeForce, toe.linear_stiffness};
  if (!(tendon_strain > 0.0)) return {};
  const double scale = kToeForce / (std::exp(kToeShape) - 1.0);
  const double grown = std::exp(kToeShape * tendon_strain / toe.strain);
  return {scale * (grown - 1.0), scale * kToeShape / toe.strain * grown};
}

double tendon_strain_at_force(const ThelenParameters& p, double norm_tendon_force) {
  const TendonToe toe = tendon_toe(p.FmaxTendonStrain);
  if (!(norm_tendon_force > 0.0)) return 0.0;
  if (norm_tendon_force > kToeForce) return toe.strain + (norm_tendon_force - kToeForce) / toe.linear_stiffness;
  return toe.strain / kToeShape * std::log1p(norm_tendon_force * (std::exp(kToeShape) - 1.0) / kToeForce);
}

CurvePoint fiber_velocity_at_multiplier(const ThelenParameters& p, double activation, double fv) {
  const ForceVelocityShape shape = force_velocity_shape(p, activation);
  // Outside (0, fv_extrapolate) OpenSim continues the curve along its tangent at the edge.
  const double edge = fv <= 0.0 ? 0.0 : (fv >= shape.fv_extrapolate ? shape.fv_extrapolate : fv);
  const CurvePoint at_edge = thelen_fiber_velocity(p, shape, edge);
  return {at_edge.value + at_edge.slope * (fv - edge), at_edge.slope};
}

CurvePoint force_velocity_multiplier(const ThelenParameters& p, double activation, double norm_fiber_velocity) {
  const ForceVelocityShape s = force_velocity_shape(p, activation);
  const double v = norm_fiber_velocity;
  // v <= -rate is where the extrapolated multiplier would be negative: OpenSim floors it at 0.
  if (v <= -s.rate) return {};
  if (v <= 0.0) {
    const double d = s.rate - v / p.Af;
    return {(s.rate + v) / d, s.rate * (1.0 + 1.0 / p.Af) / (d * d)};
  }
  const CurvePoint edge = thelen_fiber_velocity(p, s, s.fv_extrapolate);
  if (v >= edge.value) return {s.fv_extrapolate + (v - edge.value) / edge.slope, 1.0 / edge.slope};
  const double d = s.rate + s.eccentric * v;
  return {(s.rate + s.eccentric * v * p.Flen) / d, s.eccentric * s.rate * (p.Flen - 1.0) / (d * d)};
}

// --------------------------------------------------------------- pennation
Pennation pennation_model(const ThelenParameters& p) {
  Pennation pen;
  pen.height_m = p.optimal_fiber_length * std::sin(p.pennation_angle_at_optimal);
  pen.max_angle_rad = p.maximum_pennation_angle;
  // OpenSim: the length at the maximum angle; 1 % of optimal if that angle is zero.
  pen.min_fiber_length_m = p.maximum_pennation_angle > kSignificantReal
                               ? pen.height_m / std::sin(p.maximum_pennation_angle)
                               : 0.01 * p.optimal_fiber_length;
  pen.pennated = p.pennation_angle_at_optimal > kEps;
  return pen;
}

CurvePoint pennation_angle(const Pennation& pen, double fiber_length_m) {
  if (!pen.pennated) return {};
  if (!(fiber_length_m > pen.min_fiber_length_m)) return {pen.max_angle_rad, 0.0};
  const double sin_pen = pen.height_m / fiber_length_m;
  return {std::asin(sin_pen), -sin_pen / fiber_length_m / std::sqrt(1.0 - sin_pen * sin_pen)};
}

double fiber_length_from_geometry_m(const Pennation& pen, double path_length_m, double tendon_length_m) {
  const double along_tendon = path_length_m - tendon_length_m;
  if (along_tendon >= pen.min_fiber_length_m * std::cos(pen.max_angle_rad))
    return std::sqrt(pen.height_m * pen.height_m + along_tendon * along_tendon);
  return pen.min_fiber_length_m;
}

// ------------------------------------------------------------- activation
double clamp_activation(const ThelenParameters& p, double activation) {
  return std::clamp(activation, p.minimum_activation, 1.0);
}

double activation_rate_per_s(const ThelenParameters& p, double activation, double excitation) {
  const double a = clamp_activation(p, activation);
  const double time_constant_s =
      excitation > a ? p.activation_time_constant * (0.5 + 1.5 * a) : p.deactivation_time_constant / (0.5 + 1.5 * a);
  return (excitation - a) / time_constant_s;
}

// ----------------------------------------------------------- muscle state
ThelenState compliant_tendon_state(const ThelenParameters& p, double activation, double path_length_m,
                                   double path_lengthening_speed_m_per_s, double fiber_length_m) {
  const Pennation pen = pennation_model(p);
  ThelenState s;
  s.activation = clamp_activation(p, activation);
  fill_lengths(p, pen, fiber_length_m, s);
  set_tendon_length(p, path_length_m - s.fiber_length_along_tendon_m, s);
  const CurvePoint fse = tendon_force_strain(p, s.tendon_strain);

  // Equilibrium a f_AL f_V cos(phi) + f_PE cos(phi) = f_SE solved for f_V, then eq. 6
  // for the velocity; activation >= minimum and f_AL > 0 keep the division finite.
  const double fv =
      (fse.value / std::cos(s.pennation_rad) - s.passive_force_length) / (s.activation * s.active_force_length);
  const double norm_velocity = fiber_velocity_at_multiplier(p, s.activation, fv).value;
  s.fiber_clamped = fiber_length_m <= pen.min_fiber_length_m && norm_velocity <= 0.0;
  s.force_velocity = s.fiber_clamped ? 1.0 : fv;
  fill_velocities(p, pen, path_lengthening_speed_m_per_s, s.fiber_clamped ? 0.0 : norm_velocity, s);

  s.tendon_force_N = fse.value * p.max_isometric_force;
  s.passive_fiber_force_N = s.passive_force_length * p.max_isometric_force;
  if (s.fiber_clamped) return s;
  fill_fiber_forces(p, pen, s);
  s.tendon_stiffness_N_per_m = tendon_stiffness_N_per_m(p, fse);
  s.muscle_stiffness_N_per_m =
      series_stiffness_N_per_m(s.fiber_stiffness_along_tendon_N_per_m, s.tendon_stiffness_N_per_m);
  return s;
}

ThelenState rigid_tendon_state(const ThelenParameters& p, double activation, double path_length_m,
                               double path_lengthening_speed_m_per_s) {
  const Pennation pen = pennation_model(p);
  ThelenState s;
  s.activation = clamp_activation(p, activation);
  const double fiber_length_m = fiber_length_from_geometry_m(pen, path_length_m, p.tendon_slack_length);
  fill_lengths(p, pen, fiber_length_m, s);
  set_tendon_length(p, p.tendon_slack_length, s);
  s.tendon_stiffness_N_per_m = std::numeric_limits<double>::infinity();
  s.passive_fiber_force_N = s.passive_force_length * p.max_isometric_force;
  // OpenSim's calcInextensibleTendonActiveFiberForce: no force unless above the minimum.
  s.fiber_clamped = !(fiber_length_m > pen.min_fiber_length_m);
  s.force_velocity = 1.0;
  if (s.fiber_clamped) return s;

  // A rigid tendon passes the whole path speed to the fibre's projection.
  const double norm_velocity =
      path_lengthening_speed_m_per_s * std::cos(s.pennation_rad) / norm_velocity_scale_m_per_s(p);
  s.force_velocity = force_velocity_multiplier(p, s.activation, norm_velocity).value;
  fill_velocities(p, pen, path_lengthening_speed_m_per_s, norm_velocity, s);
  s.tendon_velocity_m_per_s = 0.0;
  fill_fiber_forces(p, pen, s);
  s.tendon_force_N = s.fiber_force_along_tendon_N;
  s.muscle_stiffness_N_per_m = s.fiber_stiffness_along_tendon_N_per_m;
  return s;
}

double series_stiffness_N_per_m(double first_N_per_m, double second_N_per_m) {
  if (first_N_per_m == 0.0 || second_N_per_m == 0.0) return 0.0;
  if (std::isinf(first_N_per_m)) return second_N_per_m;
  if (std::isinf(second_N_per_m)) return first_N_per_m;
  return first_N_per_m * second_N_per_m / (first_N_per_m + second_N_per_m);
}

// ------------------------------------------------------------ equilibrium
FiberEquilibrium solve_fiber_equilibrium(const ThelenParameters& p, double activation, double path_length_m,
                                         double path_lengthening_speed_m_per_s, const EquilibriumOptions& options) {
  const Pennation pen = pennation_model(p);
  const double a = clamp_activation(p, activation);
  auto residual = [&](double fiber_length_m) {
    return equilibrium_residual(p, pen, a, path_length_m, path_lengthening_speed_m_per_s, fiber_length_m);
  };
  // Between the minimum length and the length with a slack tendon (zero tendon force,
  // positive fibre force) the residual changes sign unless the fibre wins even at the minimum.
  const double shortest = pen.min_fiber_length_m;
  const double slack_tendon = fiber_length_from_geometry_m(pen, path_length_m, p.tendon_slack_length);
  const double at_shortest = residual(shortest).value;
  if (at_shortest > options.tolerance_N || slack_tendon <= shortest) return at_lower_bound(shortest, at_shortest);

  const double start = fiber_length_from_geometry_m(pen, path_length_m, kStartTendonStretch * p.tendon_slack_length);
  const BracketedRoot root =
      bracketed_newton(residual, shortest, slack_tendon, start, options.tolerance_N, options.max_iterations);
  FiberEquilibrium result{root.converged ? EquilibriumStatus::Converged : EquilibriumStatus::NotConverged,
                          root.x,
                          root.f,
                          root.iterations,
                          {}};
  if (!root.converged)
    result.message = fmt::format(
        "no fibre length in [{}, {}] m balances fibre and tendon to {} N (activation {}, path length {} m, "
        "speed {} m/s): best {} m leaves {} N after {} iterations; the imbalance changes sign between {} and {} m{}",
        shortest, slack_tendon, options.tolerance_N, a, path_length_m, path_lengthening_speed_m_per_s, root.x, root.f,
        root.iterations, root.lo, root.hi,
        root.iterations < options.max_iterations
            ? " without a root there: a jump, as where the speed sharing has its pole (a negative fibre "
              "stiffness cancelling the tendon's) or where the tendon goes slack"
            : "");
  return result;
}

}  // namespace stancesweep::muscle
