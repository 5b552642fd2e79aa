#include <fmt/format.h>

#include <iostream>

#include "core/model/osim_reader.h"
#include "runner/cli/commands.h"
#include "runner/cli/exit_codes.h"
#include "runner/plan/plan.h"
#include "runner/spec/joined.h"
#include "runner/spec/model_consistency.h"
#include "runner/spec/spec_reader.h"

namespace stancesweep::cli {

namespace {

// Long lists (a thesis sweep has 17 levels) shortened to their ends.
std::string abbreviated(const std::vector<std::string>& items) {
  constexpr std::size_t kShownAtEachEnd = 3;
  if (items.size() <= 2 * kShownAtEachEnd + 1) return spec::joined(items, ", ");
  return fmt::format("{}, ..., {}", spec::joined(items.begin(), items.begin() + kShownAtEachEnd, ", "),
                     spec::joined(items.end() - kShownAtEachEnd, items.end(), ", "));
}

std::string counted(std::size_t count, std::string_view noun) { return fmt::format("{} {}{}", count, noun, count == 1 ? "" : "s"); }

std::string displacement_span(const std::vector<double>& displacements_m) {
  if (displacements_m.size() == 1) return fmt::format("{} m", displacements_m.front());
  return fmt::format("from {} m to {} m", displacements_m.front(), displacements_m.back());
}

std::string summary(const spec::SweepSpec& spec, const model::Model& model, const plan::Plan& plan) {
  std::vector<std::string> level_ids, model_names;
  for (const auto& level : plan.levels) level_ids.push_back(level.level_id);
  for (auto m : spec.muscles.models) model_names.emplace_back(spec::to_string(m));
  const auto& displacements = spec.perturbation.displacements_m;
  return fmt::format(
      "{}: valid specification ({}), sha256 {}\n"
      "model:          {} ({}: {} bodies, {} coordinates, {} muscles)\n"
      "levels:         {} ({})\n"
      "configurations: {} ({} x {})\n"
      "tasks:          {} ({} x {} {})\n",
      spec.source_file, counted(spec.overrides.size(), "override"), spec.sha256, spec.model.resolved_file, model.name, model.bodies.size() - 1,
      model.coordinates.size(), model.muscles.size(), plan.levels.size(), abbreviated(level_ids), plan.configs.size(),
      spec::joined(model_names, ", "), counted(plan.levels.size(), "level"), plan.tasks.size(), counted(plan.configs.size(), "configuration"),
      counted(displacements.size(), "displacement"), displacement_span(displacements));
}

}  // namespace

void add_validate_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("validate", "Check a specification without running it: keys, values, model file, plan");
  auto spec_file = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  cmd->add_option("SPEC", *spec_file, "Sweep specification (TOML)")->required();
  cmd->add_option("--set", *overrides, "Override a key before validation: section.key=VALUE (VALUE is TOML; a bare word is a string); repeatable")
      ->allow_extra_args(false);
  cmd->callback([&action, spec_file, overrides] {
    action = [spec_file, overrides] {
      spec::SweepSpec spec = spec::read_spec_file(*spec_file, *overrides);
      model::Model model = model::read_osim_file(spec.model.resolved_file);
      spec::check_spec_against_model(spec, model);
      std::cout << summary(spec, model, plan::make_plan(spec));
      return kExitSuccess;
    };
  });
}

}  // namespace stancesweep::cli
