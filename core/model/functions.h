#pragma once
// Scalar functions of one argument as OpenSim evaluates them: value, first and
// second derivative. Compiled once from a FunctionSpec; evaluation allocates
// nothing and is safe from any thread.
#include <memory>
#include <vector>

#include "core/model/model.h"

namespace stancesweep::model {

struct FunctionValue {
  double f = 0.0;    // value
  double df = 0.0;   // first derivative
  double ddf = 0.0;  // second derivative
};

class ScalarFunction {
 public:
  explicit ScalarFunction(const FunctionSpec& spec);

  FunctionValue evaluate(double x) const;
  double value(double x) const { return evaluate(x).f; }
  bool is_constant() const { return kind_ == FunctionKind::Constant; }

 private:
  FunctionValue evaluate_spline(double x) const;
  FunctionValue evaluate_piecewise_linear(double x) const;
  FunctionValue evaluate_polynomial(double x) const;
  std::size_t interval(double x) const;  // k with x[k] <= x <= x[k+1], x inside the knot range

  FunctionKind kind_;
  double value_ = 0.0;
  std::vector<double> coefficients_;
  std::vector<double> x_, y_;
  // Cubic pieces y_k + b_k dx + c_k dx^2 + d_k dx^3 (SimmSpline); b_ also serves as
  // the slopes of PiecewiseLinear.
  std::vector<double> b_, c_, d_;
  double scale_ = 1.0;
  std::shared_ptr<const ScalarFunction> inner_;
};

}  // namespace stancesweep::model
