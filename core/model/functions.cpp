#include "core/model/functions.h"

#include <algorithm>
#include <cmath>

namespace stancesweep::model {

namespace {
// OpenSim compares abscissae with the end knots to this tolerance and floors
// knot spacings at TINY_NUMBER (OpenSim/Common/SimmMacros.h); we keep both so
// that values and derivatives agree with OpenSim's to the last bit that matters.
constexpr double kRoundoff = 2e-13;
constexpr double kTinySpacing = 1e-7;

double spacing(const std::vector<double>& x, std::size_t i, std::size_t j) { return std::max(kTinySpacing, x[j] - x[i]); }
}  // namespace

ScalarFunction::ScalarFunction(const FunctionSpec& spec)
    : kind_(spec.kind), value_(spec.value), coefficients_(spec.coefficients), x_(spec.x), y_(spec.y), scale_(spec.scale) {
  if (kind_ == FunctionKind::Multiplier) inner_ = std::make_shared<const ScalarFunction>(*spec.inner);
  const std::size_t n = x_.size();
  if (kind_ == FunctionKind::PiecewiseLinear) {
    b_.resize(n);
    for (std::size_t i = 0; i + 1 < n; ++i) b_[i] = (y_[i + 1] - y_[i]) / spacing(x_, i, i + 1);
    b_[n - 1] = b_[n - 2];
  }
  if (kind_ != FunctionKind::SimmSpline) return;
  b_.assign(n, 0.0);
  c_.assign(n, 0.0);
  d_.assign(n, 0.0);
  if (n == 2) {
    b_[0] = b_[1] = (y_[1] - y_[0]) / spacing(x_, 0, 1);
    return;
  }
  // Cubic spline of Forsythe, Malcolm and Moler ("Computer Methods for
  // Mathematical Computations", 1977), which OpenSim's SimmSpline uses: the end
  // conditions match the third derivative of the cubic through the first (last)
  // four knots. Tridiagonal system in the second-derivative unknowns:
  // diagonal in b_, off-diagonal in d_, right-hand side in c_.
  const std::size_t last = n - 1;
  d_[0] = spacing(x_, 0, 1);
  c_[1] = (y_[1] - y_[0]) / d_[0];
  for (std::size_t i = 1; i < last; ++i) {
    d_[i] = spacing(x_, i, i + 1);
    b_[i] = 2.0 * (d_[i - 1] + d_[i]);
    c_[i + 1] = (y_[i + 1] - y_[i]) / d_[i];
    c_[i] = c_[i + 1] - c_[i];
  }
  b_[0] = -d_[0];
  b_[last] = -d_[last - 1];
  c_[0] = 0.0;
  c_[last] = 0.0;
  if (n > 3) {
    double start = c_[2] / spacing(x_, 1, 3) - c_[1] / spacing(x_, 0, 2);
    double end = c_[last - 1] / spacing(x_, last - 2, last) - c_[last - 2] / spacing(x_, last - 3, last - 1);
    c_[0] = start * d_[0] * d_[0] / spacing(x_, 0, 3);
    c_[last] = -end * d_[last - 1] * d_[last - 1] / spacing(x_, last - 3, last);
  }
  for (std::size_t i = 1; i < n; ++i) {  // forward elimination
    double t = d_[i - 1] / b_[i - 1];
    b_[i] -= t * d_[i - 1];
    c_[i] -= t * c_[i - 1];
  }
  c_[last] /= b_[last];  // back substitution
  for (std::size_t i = last; i-- > 0;) c_[i] = (c_[i] - d_[i] * c_[i + 1]) / b_[i];
  // Polynomial coefficients of each piece.
  b_[last] = (y_[last] - y_[last - 1]) / d_[last - 1] + d_[last - 1] * (c_[last - 1] + 2.0 * c_[last]);
  for (std::size_t i = 0; i < last; ++i) {
    b_[i] = (y_[i + 1] - y_[i]) / d_[i] - d_[i] * (c_[i + 1] + 2.0 * c_[i]);
    d_[i] = (c_[i + 1] - c_[i]) / d_[i];
    c_[i] *= 3.0;
  }
  c_[last] *= 3.0;
  d_[last] = d_[last - 1];
}

std::size_t ScalarFunction::interval(double x) const {
  // First knot strictly above x, minus one; x is inside [x_0, x_{n-1}] here.
  auto above = std::upper_bound(x_.begin(), x_.end(), x);
  std::size_t k = std::size_t(above - x_.begin());
  return std::min(k == 0 ? 0 : k - 1, x_.size() - 2);
}

FunctionValue ScalarFunction::evaluate_spline(double x) const {
  const std::size_t last = x_.size() - 1;
  // Linear extrapolation outside the knots, with zero curvature.
  if (x < x_[0]) return {y_[0] + (x - x_[0]) * b_[0], b_[0], 0.0};
  if (x > x_[last]) return {y_[last] + (x - x_[last]) * b_[last], b_[last], 0.0};
  if (std::abs(x - x_[0]) <= kRoundoff) return {y_[0], b_[0], 2.0 * c_[0]};
  if (std::abs(x - x_[last]) <= kRoundoff) return {y_[last], b_[last], 2.0 * c_[last]};
  std::size_t k = x_.size() == 2 ? 0 : interval(x);
  double dx = x - x_[k];
  return {y_[k] + dx * (b_[k] + dx * (c_[k] + dx * d_[k])), b_[k] + dx * (2.0 * c_[k] + 3.0 * dx * d_[k]),
          2.0 * c_[k] + 6.0 * dx * d_[k]};
}

FunctionValue ScalarFunction::evaluate_piecewise_linear(double x) const {
  const std::size_t last = x_.size() - 1;
  if (x < x_[0]) return {y_[0] + (x - x_[0]) * b_[0], b_[0], 0.0};
  if (x > x_[last]) return {y_[last] + (x - x_[last]) * b_[last], b_[last], 0.0};
  if (std::abs(x - x_[0]) <= kRoundoff) return {y_[0], b_[0], 0.0};
  if (std::abs(x - x_[last]) <= kRoundoff) return {y_[last], b_[last], 0.0};
  std::size_t k = interval(x);
  return {y_[k] + (x - x_[k]) * b_[k], b_[k], 0.0};
}

FunctionValue ScalarFunction::evaluate_polynomial(double x) const {
  // Horner's rule for the value and both derivatives; highest power first.
  FunctionValue v;
  for (double a : coefficients_) {
    v.ddf = v.ddf * x + 2.0 * v.df;
    v.df = v.df * x + v.f;
    v.f = v.f * x + a;
  }
  return v;
}

FunctionValue ScalarFunction::evaluate(double x) const {
  switch (kind_) {
    case FunctionKind::Constant: return {value_, 0.0, 0.0};
    case FunctionKind::Linear: return {coefficients_[0] * x + coefficients_[1], coefficients_[0], 0.0};
    case FunctionKind::SimmSpline: return evaluate_spline(x);
    case FunctionKind::PiecewiseLinear: return evaluate_piecewise_linear(x);
    case FunctionKind::Polynomial: return evaluate_polynomial(x);
    case FunctionKind::Multiplier: {
      FunctionValue v = inner_->evaluate(x);
      return {scale_ * v.f, scale_ * v.df, scale_ * v.ddf};
    }
  }
  return {};
}

}  // namespace stancesweep::model
