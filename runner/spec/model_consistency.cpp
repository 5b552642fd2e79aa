#include "runner/spec/model_consistency.h"

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "runner/spec/did_you_mean.h"

namespace stancesweep::spec {

namespace {

template <class Element>
std::vector<std::string> names_of(const std::vector<Element>& elements) {
  std::vector<std::string> names;
  for (const auto& e : elements) names.push_back(e.name);
  return names;
}

[[noreturn]] void fail_unknown_name(const SweepSpec& spec, const std::string& key, const std::string& what, const std::string& name,
                                    const std::vector<std::string>& known) {
  auto match = closest_match(name, known);
  throw InputError({spec.source_file, 0, key}, fmt::format("the model {} has no {} named \"{}\"{}", spec.model.resolved_file, what, name,
                                                           match ? fmt::format(" (did you mean \"{}\"?)", *match) : ""));
}

}  // namespace

void check_spec_against_model(const SweepSpec& spec, const model::Model& model) {
  for (const auto& [name, value] : spec.model.posture_overrides)
    if (!model.find_coordinate(name)) fail_unknown_name(spec, "model.posture_overrides." + name, "coordinate", name, names_of(model.coordinates));
  const auto& spheres = spec.rig.contact.spheres;
  for (std::size_t i = 0; i < spheres.size(); ++i)
    if (!model.find_body(spheres[i].body))
      fail_unknown_name(spec, fmt::format("rig.contact.spheres[{}].body", i), "body", spheres[i].body, names_of(model.bodies));
}

}  // namespace stancesweep::spec
