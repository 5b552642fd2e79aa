#include "runner/execute/stored_study.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/common/input_error.h"
#include "runner/spec/canonical_toml.h"
#include "runner/spec/joined.h"
#include "runner/spec/sha256.h"
#include "runner/spec/spec_reader.h"

namespace stancesweep::execute {

namespace {

// Dotted keys whose values differ between two specification tables.
void collect_differences(const toml::table& a, const toml::table& b, const std::string& prefix, std::vector<std::string>& keys) {
  auto visit = [&](const std::string& key) {
    const toml::node* x = a.get(key);
    const toml::node* y = b.get(key);
    if (x && y && x->is_table() && y->is_table())
      collect_differences(*x->as_table(), *y->as_table(), prefix + key + ".", keys);
    else if (toml::node_view<const toml::node>(x) != toml::node_view<const toml::node>(y))
      keys.push_back(prefix + key);
  };
  for (const auto& [key, value] : a) visit(std::string(key.str()));
  for (const auto& [key, value] : b)
    if (!a.contains(key.str())) visit(std::string(key.str()));
}

template <typename T, typename Same>
std::vector<T> missing_from(const std::vector<T>& required, const std::vector<T>& present, Same same) {
  std::vector<T> missing;
  for (const T& value : required)
    if (std::none_of(present.begin(), present.end(), [&](const T& p) { return same(value, p); })) missing.push_back(value);
  return missing;
}

// Axis values are canonical (rounded to 1e-9 and distinct at 9 decimals), so equal values compare equal.
bool same_value(double a, double b) { return std::abs(a - b) < 1e-9; }

void require_kept(const spec::SweepSpec& extended, const char* key, const std::vector<std::string>& dropped) {
  if (dropped.empty()) return;
  throw InputError({extended.source_file, 0, key},
                   fmt::format("drops {}, which the store's study has; resume --spec may only add values (start a new store to remove some)",
                               spec::joined(dropped, ", ")));
}

std::vector<std::string> printed(const std::vector<double>& values, const char* unit) {
  std::vector<std::string> out;
  for (double v : values) out.push_back(fmt::format("{} {}", v, unit));
  return out;
}

std::vector<std::string> model_names(const std::vector<spec::MuscleModel>& models) {
  std::vector<std::string> out;
  for (spec::MuscleModel m : models) out.emplace_back(spec::to_string(m));
  return out;
}

std::vector<std::string> task_keys(const results::StudyDefinition& study) {
  std::vector<std::string> keys;
  for (const results::TaskDefinition& t : study.tasks) keys.push_back(fmt::format("{} {} {:.9f}", t.task_id, t.config_id, t.displacement_m));
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::vector<std::string> level_keys(const results::StudyDefinition& study) {
  std::vector<std::string> keys;
  for (const results::LevelDefinition& l : study.levels) keys.push_back(l.level_id);
  std::sort(keys.begin(), keys.end());
  return keys;
}

bool same_layout(const simulate::TrajectoryLayout& a, const simulate::TrajectoryLayout& b) {
  return a.coordinate_names == b.coordinate_names && a.muscle_names == b.muscle_names && a.max_bos_vertices == b.max_bos_vertices &&
         a.max_samples == b.max_samples && a.muscle_forces == b.muscle_forces;
}

}  // namespace

spec::SweepSpec stored_spec(const results::Provenance& stored, const std::string& store_path) {
  spec::SweepSpec spec;
  try {
    spec = spec::read_spec_text(stored.effective_toml, stored.spec_file);
  } catch (const InputError& e) {
    throw InputError({store_path, 0, e.where().key},
                     fmt::format("the specification this store was created from ({}) does not read back: {} (a relative spec file is "
                                 "taken from the current folder: resume from the folder the sweep was started in)",
                                 stored.spec_file, e.problem()));
  }
  if (spec.sha256 != stored.spec_sha256)
    throw InputError({store_path, 0, "study/effective_toml"},
                     fmt::format("the stored specification reads back with SHA-256 {}, but the store records {}: it was written by "
                                 "stancesweep {}, which reads it differently; resume it with that version",
                                 spec.sha256, stored.spec_sha256, stored.tool_version));
  return spec;
}

void require_same_model(const spec::SweepSpec& spec, const results::Provenance& stored, const std::string& store_path) {
  std::string sha256 = spec::sha256_hex_of_file(spec.model.resolved_file);
  if (sha256 == stored.model_sha256) return;
  throw InputError({store_path, 0, "model.file"},
                   fmt::format("the model file {} has SHA-256 {}, but the store's results were computed with a model whose SHA-256 is {}: "
                               "restore the model the sweep started with (a study never mixes models)",
                               spec.model.resolved_file, sha256, stored.model_sha256));
}

void require_only_added_axis_values(const spec::SweepSpec& stored, const spec::SweepSpec& extended) {
  spec::SweepSpec aligned = extended;
  aligned.muscles.models = stored.muscles.models;
  aligned.coactivation.levels_Nm_per_rad = stored.coactivation.levels_Nm_per_rad;
  aligned.coactivation.include_base = stored.coactivation.include_base;
  aligned.perturbation.displacements_m = stored.perturbation.displacements_m;
  // Generic axes: the same keys, each keeping its values (a new or dropped key is a difference below).
  auto key_of = [](const spec::SweptKey& a) { return a.key; };
  std::vector<std::string> stored_keys, extended_keys;
  std::transform(stored.axes.begin(), stored.axes.end(), std::back_inserter(stored_keys), key_of);
  std::transform(extended.axes.begin(), extended.axes.end(), std::back_inserter(extended_keys), key_of);
  if (stored_keys == extended_keys) aligned.axes = stored.axes;
  std::vector<std::string> changed;
  collect_differences(spec::spec_to_table(stored), spec::spec_to_table(aligned), "", changed);
  if (!changed.empty())
    throw InputError({extended.source_file, 0, changed.front()},
                     fmt::format("differs from the store's study in {}; resume --spec may only add co-activation levels, displacements, "
                                 "muscle models or values of the study's axes (start a new store for other changes)",
                                 spec::joined(changed, ", ")));
  auto same = [](auto a, auto b) { return a == b; };
  require_kept(extended, "muscles.models", model_names(missing_from(stored.muscles.models, extended.muscles.models, same)));
  require_kept(extended, "coactivation.levels_Nm_per_rad",
               printed(missing_from(stored.coactivation.levels_Nm_per_rad, extended.coactivation.levels_Nm_per_rad, same_value), "Nm/rad"));
  if (stored.coactivation.include_base && !extended.coactivation.include_base)
    require_kept(extended, "coactivation.include_base", {"the base level"});
  require_kept(extended, "perturbation.displacements_m",
               printed(missing_from(stored.perturbation.displacements_m, extended.perturbation.displacements_m, same_value), "m"));
  for (std::size_t a = 0; a < stored.axes.size(); ++a) {
    std::vector<std::string> dropped;
    for (const spec::AxisValue& v : missing_from(stored.axes[a].values, extended.axes[a].values, same)) dropped.push_back(v.text);
    require_kept(extended, stored.axes[a].key.c_str(), dropped);
  }
}

void require_same_study(const results::StudyDefinition& in_store, const results::StudyDefinition& planned, const std::string& store_path) {
  std::string differs;
  if (level_keys(in_store) != level_keys(planned)) differs = "levels";
  else if (task_keys(in_store) != task_keys(planned)) differs = "tasks";
  else if (in_store.muscle_names != planned.muscle_names) differs = "muscles";
  else if (in_store.keep_trajectories != planned.keep_trajectories ||
           (planned.keep_trajectories && !same_layout(in_store.trajectory_layout, planned.trajectory_layout)))
    differs = "trajectory layout";
  if (differs.empty()) return;
  throw InputError({store_path, 0, {}}, fmt::format("the store and its specification disagree on the {} (as this stancesweep and "
                                                    "physics plan them); resume it with the version and physics that created it",
                                                    differs));
}

}  // namespace stancesweep::execute
