#include "core/muscle/srs.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/muscle/bracketed_newton.h"

namespace stancesweep::muscle {

namespace {

constexpr double kSeriesToleranceN = 1e-9;
constexpr int kSeriesMaxIterations = 200;

void require_positive_stiffness(double stiffness_N_per_m, const char* who) {
  if (!(stiffness_N_per_m > 0.0) || !std::isfinite(stiffness_N_per_m))
    throw std::invalid_argument(
        fmt::format("{}: the SRS fibre stiffness must be positive and finite, got {} N/m", who, stiffness_N_per_m));
}

// Tendon force (N) and stiffness (N/m) at a tendon length.
CurvePoint tendon_force(const ThelenParameters& p, double tendon_length_m) {
  const CurvePoint fse = tendon_force_strain(p, tendon_length_m / p.tendon_slack_length - 1.0);
  return {fse.value * p.max_isometric_force, fse.slope * p.max_isometric_force / p.tendon_slack_length};
}

}  // namespace

double srs_fiber_stiffness_N_per_m(double active_fiber_force_N, double optimal_fiber_length_m, double gamma) {
  return gamma * active_fiber_force_N / optimal_fiber_length_m;
}

SrsSpring srs_spring(double stiffness_N_per_m, double path_length_m, double force_N, double dissipation_s_per_m) {
  require_positive_stiffness(stiffness_N_per_m, "srs_spring");
  return {stiffness_N_per_m, path_length_m - force_N / stiffness_N_per_m, dissipation_s_per_m};
}

SrsSpring srs_spring_from_hill(const ThelenParameters& p, const ThelenState& hill, double path_length_m, double gamma,
                               double dissipation_s_per_m) {
  const double k = srs_fiber_stiffness_N_per_m(hill.active_fiber_force_N, p.optimal_fiber_length, gamma);
  return srs_spring(k, path_length_m, hill.tendon_force_N, dissipation_s_per_m);
}

double srs_tension_N(const SrsSpring& spring, double path_length_m, double lengthening_speed_m_per_s) {
  const double stretch_m = std::max(0.0, path_length_m - spring.resting_length_m);
  // PathSpring's damping factor alone could turn negative for fast shortening; clamp it too.
  return std::max(
      0.0, spring.stiffness_N_per_m * stretch_m * (1.0 + spring.dissipation_s_per_m * lengthening_speed_m_per_s));
}

double srs_musculotendon_stiffness_N_per_m(const ThelenParameters& p, const ThelenState& hill, double gamma) {
  return series_stiffness_N_per_m(srs_fiber_stiffness_N_per_m(hill.active_fiber_force_N, p.optimal_fiber_length, gamma),
                                  hill.tendon_stiffness_N_per_m);
}

SrsTendonSeries srs_tendon_series(const ThelenParameters& p, double fiber_stiffness_N_per_m,
                                  double initial_path_length_m, double initial_force_N) {
  require_positive_stiffness(fiber_stiffness_N_per_m, "srs_tendon_series");
  const double norm_force = initial_force_N / p.max_isometric_force;
  const double tendon_length_m = p.tendon_slack_length * (1.0 + tendon_strain_at_force(p, norm_force));
  const double fiber_length_m = initial_path_length_m - tendon_length_m;
  return {p, fiber_stiffness_N_per_m, fiber_length_m - initial_force_N / fiber_stiffness_N_per_m};
}

SeriesEquilibrium srs_tendon_series_equilibrium(const SrsTendonSeries& series, double path_length_m) {
  const ThelenParameters& p = series.tendon;
  const double k_fiber = series.fiber_stiffness_N_per_m;
  const double longest_tendon_m = path_length_m - series.fiber_resting_length_m;  // fibre spring just slack
  // Tendon force minus fibre spring force, rising with the tendon length.
  auto residual = [&](double tendon_length_m) {
    const CurvePoint tendon = tendon_force(p, tendon_length_m);
    const bool taut = tendon_length_m < longest_tendon_m;
    return CurvePoint{tendon.value - (taut ? k_fiber * (longest_tendon_m - tendon_length_m) : 0.0),
                      tendon.slope + (taut ? k_fiber : 0.0)};
  };
  // With both slack there is no force; the tendon is then taken at its slack length.
  double tendon_length_m = p.tendon_slack_length;
  if (longest_tendon_m > p.tendon_slack_length)
    tendon_length_m =
        bracketed_newton(residual, p.tendon_slack_length, longest_tendon_m,
                         0.5 * (p.tendon_slack_length + longest_tendon_m), kSeriesToleranceN, kSeriesMaxIterations)
            .x;
  const CurvePoint tendon = tendon_force(p, tendon_length_m);
  SeriesEquilibrium result;
  result.tendon_length_m = tendon_length_m;
  result.fiber_length_m = path_length_m - tendon_length_m;
  result.force_N = tendon.value;
  result.residual_N = residual(tendon_length_m).value;
  result.converged = std::abs(result.residual_N) <= kSeriesToleranceN;
  // A slack fibre spring leaves the tendon slack too (zero slope): the series is then zero.
  result.stiffness_N_per_m = series_stiffness_N_per_m(k_fiber, tendon.slope);
  return result;
}

}  // namespace stancesweep::muscle
