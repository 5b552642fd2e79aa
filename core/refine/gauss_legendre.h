#pragma once
// The refinement's integrals of S over an interval between two samples, where the
// integrand (S of an interpolated time to fall) is smooth: 5-point Gauss-Legendre
// on equal panels, whose error is far below any tolerance.
namespace stancesweep::refine {

// The integral of f over [from, to] by `panels` panels of 5-point Gauss-Legendre.
template <class F>
double gauss_legendre(double from, double to, int panels, F f) {
  static constexpr double kNodes[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
  static constexpr double kWeights[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891, 0.2369268850561891};
  const double panel = (to - from) / panels;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p)
    for (int k = 0; k < 5; ++k) sum += kWeights[k] * f(from + panel * (p + 0.5 * (1.0 + kNodes[k])));
  return 0.5 * panel * sum;
}

}  // namespace stancesweep::refine
