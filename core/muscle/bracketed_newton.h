#pragma once
// Safeguarded Newton iteration for a scalar root inside a sign-changing bracket: Newton
// steps while they stay inside the bracket and at least halve the residual, bisection
// otherwise. The bracket shrinks every step, so it ends within max_iterations steps
// whatever the function does. Shared by the fibre-tendon and SRS-tendon equilibria.
#include <functional>

#include "core/muscle/thelen2003.h"

namespace stancesweep::muscle {

struct BracketedRoot {
  double x = 0.0;             // the best point seen (smallest |f|)
  double f = 0.0;             // f(x)
  int iterations = 0;         // function evaluations inside the bracket
  bool converged = false;     // |f(x)| <= tolerance
  bool bracketed = false;     // f(lo) and f(hi) had opposite signs (or one was a root)
  double lo = 0.0, hi = 0.0;  // the final bracket
};

// `f` returns the value and slope at x. `start` is clamped into [lo, hi].
BracketedRoot bracketed_newton(const std::function<CurvePoint(double)>& f, double lo, double hi, double start,
                               double tolerance, int max_iterations);

}  // namespace stancesweep::muscle
