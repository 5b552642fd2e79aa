#pragma once
// Sweep axes (co-activation levels, platform displacements) are given as a list
// or as an inclusive {start, stop, step} range. Values are identified at 1e-9,
// the resolution task ids print displacements with (runner/plan/plan.h).
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace stancesweep::spec {

inline constexpr int kAxisDecimals = 9;
// A guard against a mistyped step expanding into an unrunnable sweep.
inline constexpr std::size_t kMaxAxisValues = 1'000'000;

// The value with 9 decimals, "-0.000000000" folded into "0.000000000".
std::string axis_value_key(double value);

// Why {start, stop, step} is not a usable range (nullopt when it is).
std::optional<std::string> range_problem(double start, double stop, double step);

// start + i*step for i = 0, 1, ... up to stop, each rounded to 1e-9 so that a
// decimal grid lands on the decimal doubles (-0.5..0.5 step 0.05 holds 0.0 and
// 0.35 exactly as typed). Requires !range_problem(start, stop, step).
std::vector<double> expand_range(double start, double stop, double step);

// Positions (in `values`) of the first pair with the same axis_value_key, if any.
std::optional<std::pair<std::size_t, std::size_t>> find_duplicate(const std::vector<double>& values);

}  // namespace stancesweep::spec
