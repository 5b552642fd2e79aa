#include "core/control/delay_stability.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace stancesweep::control {

namespace {

void check(const DelayedPdPlant& p) {
  if (!(p.inertia_kg_m2 > 0 && p.gravity_stiffness_Nm > 0 && p.delay_s > 0))
    throw std::invalid_argument("DelayedPdPlant: inertia, gravitational stiffness and delay must be positive");
}

// Root of a continuous g on [a, b] with g(a), g(b) of opposite signs, to the
// last bits (bisection: robust, and these are one-dimensional and cheap).
template <class G>
double bisect(G g, double a, double b) {
  double ga = g(a);
  for (int i = 0; i < 200 && b - a > 1e-15 * std::abs(b); ++i) {
    const double m = 0.5 * (a + b);
    const double gm = g(m);
    if ((gm > 0) == (ga > 0)) {
      a = m;
      ga = gm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// w1: the first w > 0 where the curve returns to Kp = G. Kp(w) - G is positive
// just above 0 (below the critical delay) and negative at w d = pi / 2.
double first_return_frequency(const DelayedPdPlant& p) {
  const auto h = [&](double w) { return imaginary_root_gains(p, w).kp_Nm_per_rad - p.gravity_stiffness_Nm; };
  const double w_end = 0.5 * std::numbers::pi / p.delay_s;
  // Kp(w) - G ~ w^2 (I - G d^2 / 2) near 0: start the bracket where that is resolved.
  const int n = 4000;
  for (int k = 1; k < n; ++k)
    if (h(w_end * (k + 1) / n) <= 0) return bisect(h, w_end * k / n, w_end * (k + 1) / n);
  throw std::logic_error("delayed PD: the boundary curve does not return to Kp = G");
}

}  // namespace

BoundaryGains imaginary_root_gains(const DelayedPdPlant& p, double w) {
  const double a = p.inertia_kg_m2 * w * w + p.gravity_stiffness_Nm;
  return {a * std::cos(w * p.delay_s), a * std::sin(w * p.delay_s) / w};
}

double critical_delay_s(const DelayedPdPlant& p) {
  check(p);
  return std::sqrt(2.0 * p.inertia_kg_m2 / p.gravity_stiffness_Nm);
}

GainInterval stabilising_derivative_gains(const DelayedPdPlant& p) {
  if (p.delay_s >= critical_delay_s(p)) return {};
  return {p.gravity_stiffness_Nm * p.delay_s, imaginary_root_gains(p, first_return_frequency(p)).kd_Nms_per_rad};
}

GainInterval stabilising_proportional_gains(const DelayedPdPlant& p, double kd) {
  const GainInterval kds = stabilising_derivative_gains(p);
  if (kds.empty() || !(kd > kds.lower && kd < kds.upper)) return {};
  // Kd(w) rises from G d at w = 0 to Kd(w1): the crossing of kd on (0, w1).
  const double w1 = first_return_frequency(p);
  const auto g = [&](double w) { return imaginary_root_gains(p, w).kd_Nms_per_rad - kd; };
  const int n = 4000;
  int crossings = 0;
  double w_cross = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = k == 0 ? 1e-9 * w1 : w1 * k / n, b = w1 * (k + 1) / n;
    if ((g(a) > 0) != (g(b) > 0)) {
      ++crossings;
      w_cross = bisect(g, a, b);
    }
  }
  if (crossings != 1)
    throw std::logic_error("delayed PD: the boundary curve is not single-valued in Kd at this derivative gain");
  return {p.gravity_stiffness_Nm, imaginary_root_gains(p, w_cross).kp_Nm_per_rad};
}

int unstable_root_count(const DelayedPdPlant& p, double kp, double kd) {
  check(p);
  const double I = p.inertia_kg_m2, G = p.gravity_stiffness_Nm, d = p.delay_s;
  const auto f = [&](double w) {
    const std::complex<double> s(0.0, w);
    return I * s * s - G + (kp + kd * s) * std::exp(-s * d);
  };
  // Beyond w_max the delayed term is below 0.11 of I w^2 + G, so f(i w)
  // stays within 0.11 rad of the argument pi of -I w^2 and cannot wind: the rest
  // of the change is the last argument's distance to pi. Below it the step
  // keeps every rotation (e^{-i w d} turns at rate d) to 0.01 rad or less.
  const double w_max = 10.0 * (std::abs(kd) / I + std::sqrt((std::abs(kp) + G) / I));
  const double dw = 0.01 / std::max(d, std::sqrt(I / G));
  double total = 0.0;
  std::complex<double> prev = f(0.0);
  if (std::abs(prev) == 0.0) throw std::invalid_argument("delayed PD: s = 0 is a root (Kp = G)");
  for (double w = dw; w < w_max; w += dw) {
    const std::complex<double> cur = f(w);
    total += std::arg(cur / prev);
    prev = cur;
  }
  total += std::arg(std::complex<double>(-1.0, 0.0) / prev);  // the limit: the argument of -I w^2
  return int(std::lround(1.0 - total / std::numbers::pi));
}

}  // namespace stancesweep::control
