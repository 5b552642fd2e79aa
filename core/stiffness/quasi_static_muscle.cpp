#include "core/stiffness/quasi_static_muscle.h"

#include <cmath>

#include "core/stiffness/curve_curvature.h"

namespace stancesweep::stiffness {

using muscle::CurvePoint;

namespace {

// The isometric fibre (f_V = 1 at zero speed) as a function of its length along the
// tendon x (fibre length l_M = sqrt(x^2 + h^2) at constant height h, cos(phi) = x / l_M)
// and of the activation a. G = F_M cos(phi) is the fibre force along the tendon.
struct FiberPartials {
  double force_along_tendon_per_activation = 0.0;  // dG/da at fixed x
  double stiffness_along_tendon_N_per_m = 0.0;     // k_MAT = dG/dx
  double stiffness_per_activation = 0.0;           // d k_MAT / da at fixed x
  double stiffness_per_length = 0.0;               // d k_MAT / dx at fixed a
  double active_force_per_activation = 0.0;        // d f_M / da at fixed x
  double active_force_per_length = 0.0;            // d f_M / dx at fixed a
};

FiberPartials fiber_partials(const muscle::ThelenParameters& p, const muscle::ThelenState& s) {
  const double f_max = p.max_isometric_force, l_opt = p.optimal_fiber_length;
  const double a = s.activation, fiber_m = s.fiber_length_m, cos_pen = std::cos(s.pennation_rad);
  const double height_m = muscle::pennation_model(p).height_m;
  const CurvePoint fal = muscle::active_force_length(p, s.norm_fiber_length);
  const CurvePoint fpe = muscle::passive_force_length(p, s.norm_fiber_length);
  const double fal_curvature = active_force_length_curvature(p, s.norm_fiber_length);
  const double fpe_curvature = passive_force_length_curvature(p, s.norm_fiber_length);

  // Fibre force along the fibre and its first two derivatives in the fibre length.
  const double force_N = (a * fal.value + fpe.value) * f_max;
  const double slope_N_per_m = (a * fal.slope + fpe.slope) * f_max / l_opt;
  const double curvature_N_per_m2 = (a * fal_curvature + fpe_curvature) * f_max / (l_opt * l_opt);
  // d l_M / dx = cos(phi); d cos(phi) / dx = h^2 / l_M^3.
  const double cos_slope_per_m = height_m * height_m / (fiber_m * fiber_m * fiber_m);

  FiberPartials d;
  d.force_along_tendon_per_activation = fal.value * f_max * cos_pen;
  d.stiffness_along_tendon_N_per_m = slope_N_per_m * cos_pen * cos_pen + force_N * cos_slope_per_m;
  d.stiffness_per_activation =
      fal.slope * f_max / l_opt * cos_pen * cos_pen + fal.value * f_max * cos_slope_per_m;
  d.stiffness_per_length = curvature_N_per_m2 * cos_pen * cos_pen * cos_pen +
                           3.0 * slope_N_per_m * cos_pen * cos_slope_per_m -
                           3.0 * force_N * cos_slope_per_m * cos_pen / fiber_m;
  d.active_force_per_activation = fal.value * f_max;
  d.active_force_per_length = a * fal.slope * f_max * cos_pen / l_opt;
  return d;
}

// d/da of k1 k2 / (k1 + k2); an infinite spring leaves the other one's slope.
double series_slope(double k1, double dk1, double k2, double dk2) {
  if (std::isinf(k2)) return dk1;
  if (std::isinf(k1)) return dk2;
  const double sum = k1 + k2;
  if (sum == 0.0) return 0.0;
  return (k2 * k2 * dk1 + k1 * k1 * dk2) / (sum * sum);
}

// The activation slopes through the equilibrium: with F_T(l - x) = G(x, a) at fixed path
// length l, dx/da = -(dG/da) / (k_MAT + k_T); a rigid tendon keeps x fixed.
void fill_slopes(const muscle::ThelenParameters& p, TendonMode tendon, double srs_gamma, QuasiStaticMuscle& m) {
  const muscle::ThelenState& s = m.state();
  const FiberPartials d = fiber_partials(p, s);
  const double k_tendon = s.tendon_stiffness_N_per_m;
  const double dx_da = tendon == TendonMode::Rigid
                           ? 0.0
                           : -d.force_along_tendon_per_activation / (d.stiffness_along_tendon_N_per_m + k_tendon);
  m.tendon_force_N.slope = d.force_along_tendon_per_activation + d.stiffness_along_tendon_N_per_m * dx_da;
  m.active_fiber_force_N.slope = d.active_force_per_activation + d.active_force_per_length * dx_da;
  // k_T = F_max f_SE'(e) / l_Ts with e = (l - x) / l_Ts - 1.
  if (tendon == TendonMode::Compliant)
    m.tendon_stiffness_N_per_m.slope = -p.max_isometric_force * tendon_force_strain_curvature(p, s.tendon_strain) /
                                       (p.tendon_slack_length * p.tendon_slack_length) * dx_da;
  const double fiber_stiffness_slope = d.stiffness_per_activation + d.stiffness_per_length * dx_da;
  m.hill_stiffness_N_per_m.slope = series_slope(s.fiber_stiffness_along_tendon_N_per_m, fiber_stiffness_slope,
                                                k_tendon, m.tendon_stiffness_N_per_m.slope);
  m.srs_fiber_stiffness_N_per_m.slope = srs_gamma * m.active_fiber_force_N.slope / p.optimal_fiber_length;
  m.srs_musculotendon_stiffness_N_per_m.slope =
      series_slope(m.srs_fiber_stiffness_N_per_m.value, m.srs_fiber_stiffness_N_per_m.slope, k_tendon,
                   m.tendon_stiffness_N_per_m.slope);
}

}  // namespace

QuasiStaticState quasi_static_state(const muscle::ThelenParameters& p, double activation, double path_length_m,
                                    TendonMode tendon, const muscle::EquilibriumOptions& options) {
  QuasiStaticState q;
  if (tendon == TendonMode::Rigid) {
    q.state = muscle::rigid_tendon_state(p, activation, path_length_m, 0.0);
    return q;
  }
  const muscle::FiberEquilibrium eq = muscle::solve_fiber_equilibrium(p, activation, path_length_m, 0.0, options);
  q.state = muscle::compliant_tendon_state(p, activation, path_length_m, 0.0, eq.fiber_length_m);
  q.status = eq.status;
  q.message = eq.message;
  return q;
}

QuasiStaticMuscle quasi_static_muscle(const muscle::ThelenParameters& p, double activation, double path_length_m,
                                      TendonMode tendon, double srs_gamma, const muscle::EquilibriumOptions& options) {
  QuasiStaticMuscle m;
  m.equilibrium = quasi_static_state(p, activation, path_length_m, tendon, options);
  const muscle::ThelenState& s = m.state();
  m.tendon_force_N.value = s.tendon_force_N;
  m.active_fiber_force_N.value = s.active_fiber_force_N;
  m.tendon_stiffness_N_per_m.value = s.tendon_stiffness_N_per_m;
  m.hill_stiffness_N_per_m.value = s.muscle_stiffness_N_per_m;
  m.srs_fiber_stiffness_N_per_m.value =
      muscle::srs_fiber_stiffness_N_per_m(s.active_fiber_force_N, p.optimal_fiber_length, srs_gamma);
  m.srs_musculotendon_stiffness_N_per_m.value = muscle::srs_musculotendon_stiffness_N_per_m(p, s, srs_gamma);
  // Outside [minimum_activation, 1] the muscle clamps the activation; a clamped fibre
  // transmits nothing whatever the activation.
  const bool activation_acts = activation >= p.minimum_activation && activation <= 1.0;
  if (activation_acts && !s.fiber_clamped) fill_slopes(p, tendon, srs_gamma, m);
  return m;
}

}  // namespace stancesweep::stiffness
