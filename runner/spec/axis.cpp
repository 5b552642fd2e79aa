#include "runner/spec/axis.h"

#include <fmt/format.h>

#include <cmath>
#include <map>

namespace stancesweep::spec {

namespace {

constexpr double kValuesPerUnit = 1e9;  // 10^kAxisDecimals
// How far (in steps) stop may sit from the grid and still count as on it: far
// above the rounding of (stop - start) / step, far below any intended offset.
constexpr double kGridTolerance_steps = 1e-6;

double steps_between(double start, double stop, double step) { return (stop - start) / step; }

double round_to_resolution(double value) {
  // n / 1e9 with both exact is correctly rounded: the double nearest the decimal.
  // Adding 0.0 turns -0.0 into 0.0.
  return std::round(value * kValuesPerUnit) / kValuesPerUnit + 0.0;
}

}  // namespace

std::string axis_value_key(double value) {
  std::string key = fmt::format("{:.{}f}", value, kAxisDecimals);
  if (key.find_first_not_of("-0.") == std::string::npos && key.front() == '-') key.erase(0, 1);
  return key;
}

std::optional<std::string> range_problem(double start, double stop, double step) {
  if (!(step > 0)) return fmt::format("step must be greater than 0, found {}", step);
  if (stop < start) return fmt::format("stop ({}) must not be below start ({})", stop, start);
  double steps = steps_between(start, stop, step);
  if (steps + 1 > double(kMaxAxisValues))
    return fmt::format("the range holds {:.0f} values, more than the {} allowed", std::floor(steps) + 1, kMaxAxisValues);
  if (std::abs(steps - std::round(steps)) > kGridTolerance_steps)
    return fmt::format("stop - start ({}) is not a whole number of steps of {}", stop - start, step);
  return std::nullopt;
}

std::vector<double> expand_range(double start, double stop, double step) {
  auto count = static_cast<std::size_t>(std::llround(steps_between(start, stop, step))) + 1;
  std::vector<double> values;
  values.reserve(count);
  for (std::size_t i = 0; i < count; ++i) values.push_back(round_to_resolution(start + double(i) * step));
  return values;
}

std::optional<std::pair<std::size_t, std::size_t>> find_duplicate(const std::vector<double>& values) {
  std::map<std::string, std::size_t> first_seen;
  for (std::size_t i = 0; i < values.size(); ++i) {
    auto [it, inserted] = first_seen.emplace(axis_value_key(values[i]), i);
    if (!inserted) return std::pair{it->second, i};
  }
  return std::nullopt;
}

}  // namespace stancesweep::spec
