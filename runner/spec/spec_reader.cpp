#include "runner/spec/spec_reader.h"

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "runner/spec/canonical_toml.h"
#include "runner/spec/input_limits.h"
#include "runner/spec/overrides.h"
#include "runner/spec/sha256.h"
#include "runner/spec/spec_sections.h"
#include "runner/spec/swept_keys.h"
#include "runner/spec/toml_fields.h"

namespace stancesweep::spec {

namespace fs = std::filesystem;

namespace {

toml::table parse_toml(const std::string& text, const std::string& display_name) {
  try {
    return toml::parse(std::string_view(text), std::string_view(display_name));
  } catch (const toml::parse_error& e) {
    throw InputError({display_name, static_cast<int>(e.source().begin.line), ""}, "not valid TOML: " + std::string(e.description()));
  }
}

fs::path spec_folder(const std::string& display_name) {
  fs::path folder = fs::path(display_name).parent_path();
  return folder.empty() ? fs::current_path() : folder;
}

void read_sections(const toml::table& root_table, const std::string& display_name, SweepSpec& spec) {
  Fields root(&root_table, "", display_name);
  Fields model = root.section("model"), rig = root.section("rig"), muscles = root.section("muscles");
  Fields coactivation = root.section("coactivation"), perturbation = root.section("perturbation");
  Fields simulation = root.section("simulation"), output = root.section("output"), control = root.section("control");
  // Unknown sections first: a misspelt [perturbaton] explains its missing keys.
  root.finish();
  spec.model = read_model_section(model, spec_folder(display_name));
  spec.rig = read_rig_section(rig);
  spec.muscles = read_muscles_section(muscles);
  spec.coactivation = read_coactivation_section(coactivation);
  spec.perturbation = read_perturbation_section(perturbation);
  spec.simulation = read_simulation_section(simulation);
  spec.control = read_control_section(control);
  spec.output = read_output_section(output);
}

SweepSpec read_at(const toml::table& root, const std::vector<SweptKey>& axes, const std::vector<std::size_t>& choice,
                  const std::string& display_name) {
  if (axes.empty()) {
    SweepSpec spec;
    read_sections(root, display_name, spec);
    return spec;
  }
  toml::table point = root;
  for (std::size_t a = 0; a < axes.size(); ++a) put_axis_value(point, axes[a].key, axes[a].values.at(choice.at(a)));
  SweepSpec spec;
  read_sections(point, display_name, spec);
  return spec;
}

// An axis value takes the type of the key's scalar (an integer key's values are
// integers, a number key's are floats), so equal studies have equal canonical text.
void normalise_types(std::vector<SweptKey>& axes, const toml::table& canonical) {
  for (SweptKey& axis : axes) {
    const toml::node* scalar = canonical.at_path(axis.key).node();
    for (AxisValue& v : axis.values) {
      if (scalar && scalar->is_integer() && std::holds_alternative<double>(v.value))
        v.value = static_cast<std::int64_t>(std::get<double>(v.value));
      else if (scalar && scalar->is_floating_point() && std::holds_alternative<std::int64_t>(v.value))
        v.value = static_cast<double>(std::get<std::int64_t>(v.value));
      v.text = value_text(v.value);
    }
  }
}

bool value_less(const AxisValue& a, const AxisValue& b) {
  auto number = [](const AxisValue& v) {
    if (const auto* d = std::get_if<double>(&v.value)) return *d;
    return static_cast<double>(std::get<std::int64_t>(v.value));
  };
  if (std::holds_alternative<std::string>(a.value) || std::holds_alternative<std::string>(b.value)) return a.text < b.text;
  return number(a) < number(b);
}

// Reads every value of every axis (the other axes at their first value), so a bad
// value is reported at its axis; then puts the values in canonical order.
std::vector<SweptKey> validated_axes(const toml::table& root, std::vector<FoundAxis> found, const std::string& display_name) {
  std::vector<SweptKey> axes;
  for (const FoundAxis& f : found) axes.push_back(f.axis);
  std::vector<std::size_t> first(axes.size(), 0);
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (std::size_t i = 0; i < axes[a].values.size(); ++i) {
      std::vector<std::size_t> choice = first;
      choice[a] = i;
      try {
        read_at(root, axes, choice, display_name);
      } catch (const InputError& e) {
        std::string problem = e.where().key == axes[a].key ? e.problem() : format_input_error(e.where(), e.problem());
        throw InputError(location_of(found[a].node, display_name, axes[a].key),
                         fmt::format("axis value {} (index {}): {}", axes[a].values[i].text, i, problem));
      }
    }
  normalise_types(axes, spec_to_table(read_at(root, axes, first, display_name)));
  for (std::size_t a = 0; a < axes.size(); ++a) {
    std::vector<AxisValue>& values = axes[a].values;
    std::stable_sort(values.begin(), values.end(), value_less);
    auto twice = std::adjacent_find(values.begin(), values.end(), [](const AxisValue& x, const AxisValue& y) { return x.text == y.text; });
    if (twice != values.end())
      throw InputError(location_of(found[a].node, display_name, axes[a].key),
                       fmt::format("{} is listed twice; the values of an axis must differ", twice->text));
  }
  return axes;
}

toml::table effective_root(const std::string& text, const std::string& display_name, const std::vector<std::string>& overrides) {
  toml::table root = parse_toml(text, display_name);
  apply_overrides(root, overrides);
  return root;
}

}  // namespace

SweepSpec read_spec_text(const std::string& text, const std::string& display_name, const std::vector<std::string>& overrides) {
  check_spec_text(text, display_name);
  for (const std::string& o : overrides) check_override_text(o);
  toml::table root = effective_root(text, display_name, overrides);
  std::vector<SweptKey> axes = validated_axes(root, find_axes(root, display_name), display_name);
  SweepSpec spec = read_at(root, axes, std::vector<std::size_t>(axes.size(), 0), display_name);
  spec.axes = std::move(axes);
  spec.source_file = display_name;
  spec.source_text = text;
  spec.overrides = overrides;
  spec.effective_toml = canonical_toml(spec_to_table(spec));
  spec.sha256 = sha256_hex(spec.effective_toml);
  return spec;
}

SweepSpec spec_at(const SweepSpec& spec, const std::vector<std::size_t>& choice) {
  if (choice.size() != spec.axes.size())
    throw std::invalid_argument(fmt::format("spec_at: {} values for {} axes", choice.size(), spec.axes.size()));
  SweepSpec point = spec.axes.empty() ? spec : read_at(effective_root(spec.source_text, spec.source_file, spec.overrides), spec.axes, choice, spec.source_file);
  point.axes.clear();
  point.source_file = spec.source_file;
  point.source_text = spec.source_text;
  point.overrides = spec.overrides;
  point.effective_toml = spec.effective_toml;
  point.sha256 = spec.sha256;
  return point;
}

SweepSpec read_spec_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, ""}, "cannot read the specification file");
  // One byte more than a specification may have is enough to refuse a larger one
  // (or an endless file such as /dev/zero) without reading it all.
  std::string text(kMaxSpecBytes + 1, '\0');
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  if (in.bad()) throw InputError({path, 0, ""}, "cannot read the specification file");
  return read_spec_text(text, path, overrides);
}

}  // namespace stancesweep::spec
