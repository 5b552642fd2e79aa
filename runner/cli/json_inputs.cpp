#include "runner/cli/json_inputs.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"

namespace stancesweep::cli {

namespace {

// `argument` is the JSON text itself when it starts with '{', otherwise a file.
// Errors name the file, or the option (`source`) for inline text.
nlohmann::json read_json_object(const std::string& argument, const std::string& source, std::string& where) {
  const bool inline_text = argument.find_first_not_of(" \t\n") != std::string::npos && argument[argument.find_first_not_of(" \t\n")] == '{';
  where = inline_text ? source : argument;
  std::string text = argument;
  if (!inline_text) {
    std::ifstream in(argument);
    if (!in) throw InputError({argument, 0, ""}, "cannot open the file (give a file, or the JSON object itself starting with '{')");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports a byte offset; count lines up to it for the message.
    int line = inline_text ? 0 : 1 + int(std::count(text.begin(), text.begin() + std::min(text.size(), std::size_t(e.byte)), '\n'));
    throw InputError({where, line, ""}, fmt::format("malformed JSON: {}", e.what()));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond the range of a double (e.g. 1e999): nlohmann gives no position for it.
    throw InputError({where, 0, ""}, fmt::format("a number in the JSON is out of range (beyond +-1.8e308): {}", e.what()));
  }
  if (!j.is_object()) throw InputError({where, 0, ""}, "expected a JSON object of name: number pairs");
  return j;
}

double number_at(const nlohmann::json& value, const std::string& path, const std::string& key) {
  if (!value.is_number()) throw InputError({path, 0, key}, fmt::format("expected a number, found {}", value.dump()));
  return value.get<double>();
}

}  // namespace

std::map<int, double> read_pose_file(const std::string& argument, const model::Model& model) {
  std::map<int, double> pose;
  std::string path;
  const nlohmann::json j = read_json_object(argument, "--pose", path);  // items() must not outlive the object
  for (const auto& [name, value] : j.items()) {
    auto c = model.find_coordinate(name);
    if (!c) throw InputError({path, 0, name}, "not a coordinate of the model");
    double v = number_at(value, path, name);
    const model::Coordinate& coord = model.coordinates[*c];
    if (coord.clamped && (v < coord.range_min || v > coord.range_max))
      throw InputError({path, 0, name},
                       fmt::format("{} lies outside the clamped range [{}, {}]", v, coord.range_min, coord.range_max));
    pose[*c] = v;
  }
  return pose;
}

std::vector<double> read_activations_file(const std::string& argument, const model::Model& model, double fallback) {
  std::string path;
  nlohmann::json j = read_json_object(argument, "--activations", path);
  std::vector<double> a(model.muscles.size(), fallback);
  auto checked = [&](const std::string& key, const nlohmann::json& value) {
    double v = number_at(value, path, key);
    if (v < 0.0 || v > 1.0) throw InputError({path, 0, key}, fmt::format("activation {} outside [0, 1]", v));
    return v;
  };
  if (j.contains("*")) std::fill(a.begin(), a.end(), checked("*", j["*"]));
  for (const auto& [name, value] : j.items()) {
    if (name == "*") continue;
    auto m = model.find_muscle(name);
    if (!m) throw InputError({path, 0, name}, "not a muscle of the model");
    a[*m] = checked(name, value);
  }
  return a;
}

}  // namespace stancesweep::cli
