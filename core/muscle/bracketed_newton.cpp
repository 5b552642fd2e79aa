#include "core/muscle/bracketed_newton.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stancesweep::muscle {

namespace {

struct Sample {
  double x = 0.0;
  double f = 0.0;
};

void keep_if_better(BracketedRoot& best, const Sample& s) {
  if (std::abs(s.f) < std::abs(best.f) || std::isnan(best.f)) {
    best.x = s.x;
    best.f = s.f;
  }
}

}  // namespace

BracketedRoot bracketed_newton(const std::function<CurvePoint(double)>& f, double lo, double hi, double start,
                               double tolerance, int max_iterations) {
  BracketedRoot best;
  best.lo = lo;
  best.hi = hi;
  const double f_lo = f(lo).value, f_hi = f(hi).value;
  best.x = lo;
  best.f = f_lo;
  keep_if_better(best, {hi, f_hi});
  best.converged = std::abs(best.f) <= tolerance;
  best.bracketed = best.converged || (f_lo < 0.0) != (f_hi < 0.0);
  if (best.converged || !best.bracketed || std::isnan(f_lo) || std::isnan(f_hi)) return best;

  // `rising`: f is negative at lo and positive at hi; the bracket keeps that orientation.
  const bool rising = f_hi > 0.0;
  double x = (start > lo && start < hi) ? start : 0.5 * (lo + hi);
  double previous_abs_f = std::numeric_limits<double>::infinity();
  while (best.iterations < max_iterations) {
    const CurvePoint fx = f(x);
    ++best.iterations;
    keep_if_better(best, {x, fx.value});
    if (std::abs(fx.value) <= tolerance) {
      best.converged = true;
      return best;
    }
    if (std::isnan(fx.value)) return best;
    ((fx.value > 0.0) == rising ? hi : lo) = x;
    best.lo = lo;
    best.hi = hi;

    const double newton = x - fx.value / fx.slope;
    const bool newton_is_safe =
        std::isfinite(newton) && newton > lo && newton < hi && std::abs(fx.value) <= 0.5 * previous_abs_f;
    previous_abs_f = std::abs(fx.value);
    const double next = newton_is_safe ? newton : lo + 0.5 * (hi - lo);
    if (next <= lo || next >= hi) return best;  // the bracket is two adjacent doubles
    x = next;
  }
  return best;
}

}  // namespace stancesweep::muscle
