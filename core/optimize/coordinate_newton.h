#pragma once
// Newton's method on a few coordinates of a posture, the Jacobian by central
// differences: how the standing equilibrium keeps the feet flat while the body
// leans, and how posture optimisation turns the feet back to their orientation.
#include <Eigen/Dense>

#include <vector>

namespace stancesweep::optimize {

// Drives `residual(q)` (an N-vector) to zero by moving q[unknown[0..n-1]] (n <= N; the
// residual's components beyond n are the caller's zeros, their Jacobian rows the identity's):
// at most 30 steps, until the largest component is at most 1e-15. Returns that largest
// component, for the caller to judge.
template <int N, class Residual>
double solve_coordinates(std::vector<double>& q, const int (&unknown)[N], int n, Residual residual) {
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  Vector e = residual(q);
  for (int iteration = 0; iteration < 30 && e.cwiseAbs().maxCoeff() > 1e-15; ++iteration) {
    Matrix J = Matrix::Identity();
    for (int k = 0; k < n; ++k) {
      const double h = 1e-7;
      std::vector<double> plus = q, minus = q;
      plus[unknown[k]] += h;
      minus[unknown[k]] -= h;
      J.col(k) = (residual(plus) - residual(minus)) / (2 * h);
    }
    const Vector step = J.fullPivLu().solve(-e);
    for (int k = 0; k < n; ++k) q[unknown[k]] += step[k];
    e = residual(q);
  }
  return e.cwiseAbs().maxCoeff();
}

}  // namespace stancesweep::optimize
