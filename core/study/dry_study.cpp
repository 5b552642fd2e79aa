// The dry physics: a deterministic stand-in for the science, so the runner's
// scheduling, store writes, interruption and resumption can be tested and
// measured without Ipopt or Simbody. Every number is a hash of the thing's id
// (and, for a task, of its level's activations, so a level outcome read back
// wrongly from the store shows up in the task results).
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/rig/posture.h"
#include "core/simulate/stability.h"
#include "core/study/dry_profile.h"
#include "core/study/settings.h"
#include "core/study/study.h"

namespace stancesweep::study {

namespace {

using Microseconds = std::chrono::microseconds;

// A polygon of the four foot corners, as a base of support.
constexpr int kBosVertices = 4;
// Sleeping in slices this long keeps a cancelled simulation's response short.
constexpr Microseconds kCancelPollInterval{1000};

struct DrySettings {
  Microseconds level_cost{0};
  Microseconds task_cost{0};
  std::vector<std::string> failing_levels;
  std::vector<double> failing_displacements_m;
  bool margin_profile = false;  // times to fall from core/study/dry_profile.h instead of hashes
};

std::vector<std::string> comma_separated(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = std::min(text.find(',', start), text.size());
    if (end > start) items.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return items;
}

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value ? value : "";
}

double environment_number(const char* name, const std::string& text) {
  char* end = nullptr;
  double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value)) throw InputError({"", 0, name}, fmt::format("'{}' is not a number", text));
  return value;
}

Microseconds environment_cost(const char* name) {
  std::string text = environment(name);
  if (text.empty()) return Microseconds{0};
  double value = environment_number(name, text);
  if (value < 0) throw InputError({"", 0, name}, fmt::format("a cost in microseconds must be >= 0, found {}", text));
  return Microseconds{static_cast<long long>(value)};
}

DrySettings settings_from_environment() {
  DrySettings s;
  s.level_cost = environment_cost("STANCESWEEP_DRY_LEVEL_COST_US");
  s.task_cost = environment_cost("STANCESWEEP_DRY_TASK_COST_US");
  s.failing_levels = comma_separated(environment("STANCESWEEP_DRY_FAIL_LEVELS"));
  for (const std::string& d : comma_separated(environment("STANCESWEEP_DRY_FAIL_DISPLACEMENTS")))
    s.failing_displacements_m.push_back(environment_number("STANCESWEEP_DRY_FAIL_DISPLACEMENTS", d));
  std::string profile = environment("STANCESWEEP_DRY_PROFILE");
  if (!profile.empty() && profile != "margins")
    throw InputError({"", 0, "STANCESWEEP_DRY_PROFILE"}, fmt::format("'{}' is not a profile; the one there is: margins", profile));
  s.margin_profile = profile == "margins";
  return s;
}

// SplitMix64's finaliser: consecutive seeds give unrelated outputs.
std::uint64_t mixed(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A seed from an id: the FNV-1a 64-bit hash of its bytes.
std::uint64_t string_seed(std::string_view id) {
  std::uint64_t h = 14695981039346656037ull;
  for (char c : id) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

// A task's seed: the hash of "config_id|displacement" with the displacement to
// 9 decimals, the key the plan's task ids hash, so the dry outcomes of a task
// stay what they were when the stand-in read the plan's ids.
std::uint64_t task_key_seed(const std::string& config_id, double displacement_m) {
  std::string d = fmt::format("{:.9f}", displacement_m);
  if (d.find_first_not_of("-0.") == std::string::npos && d.front() == '-') d.erase(0, 1);
  return string_seed(config_id + "|" + d) & 0x7fffffffffffffffULL;
}

// In [0, 1), a function of (seed, salt) only.
double fraction(std::uint64_t seed, std::uint64_t salt) { return static_cast<double>(mixed(seed ^ mixed(salt)) >> 11) * 0x1p-53; }

// `count` values in [-0.5, 0.5); each trajectory field has its own `field` number.
void fill(std::vector<double>& values, std::size_t count, std::uint64_t seed, std::uint64_t field) {
  values.resize(count);
  for (std::size_t i = 0; i < count; ++i) values[i] = fraction(seed, (field << 32) + i) - 0.5;
}

// Waits `cost` of wall-clock time, sleeping so tests do not compete for cores.
// False if `cancel` was raised meanwhile.
bool spend(Microseconds cost, const std::atomic<bool>* cancel) {
  auto deadline = std::chrono::steady_clock::now() + cost;
  while (std::chrono::steady_clock::now() < deadline) {
    if (cancel && cancel->load(std::memory_order_relaxed)) return false;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(kCancelPollInterval, deadline - std::chrono::steady_clock::now()));
  }
  return !(cancel && cancel->load(std::memory_order_relaxed));
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool contains(const std::vector<double>& values_m, double value_m) {
  for (double v : values_m)
    if (std::abs(v - value_m) < 1e-9) return true;
  return false;
}

// What a simulation's timing depends on, from the specification.
struct DryTiming {
  double perturbation_s = 0.0;  // the platform moves during [-perturbation_s, 0]
  double t_end_s = 0.0;
  double output_rate_Hz = 0.0;
};

int max_samples(const DryTiming& timing) {
  // The output grid over [-perturbation_s, t_end_s] plus the final (fall) instant.
  return static_cast<int>(std::floor((timing.perturbation_s + timing.t_end_s) * timing.output_rate_Hz + 1e-9)) + 2;
}

DryTiming timing_of(const VariantSettings& variant, double perturbation_s) {
  return {perturbation_s, variant.integration.t_end_s, variant.integration.output_rate_Hz};
}

// One DryTiming per configuration, by id: each takes its own point of the axes.
std::map<std::string, DryTiming, std::less<>> timings_of(const StudySettings& settings) {
  std::map<std::string, DryTiming, std::less<>> timings;
  for (const auto& [id, c] : settings.configs) timings.emplace(id, timing_of(settings.variants.at(c.variant), c.perturbation_duration_s));
  return timings;
}

simulate::TrajectoryLayout dry_layout(const StudySettings& settings, const model::Model& model,
                                      const std::map<std::string, DryTiming, std::less<>>& timings) {
  simulate::TrajectoryLayout layout;
  for (const auto& c : model.coordinates) layout.coordinate_names.push_back(c.name);
  for (const auto& m : model.muscles) layout.muscle_names.push_back(m.name);
  layout.max_bos_vertices = kBosVertices;
  // The longest of the configurations' output grids (a plan without configurations: the specification's).
  const VariantSettings& first = settings.variants.front();
  layout.max_samples = max_samples(timing_of(first, first.perturbation_duration_s));
  for (const auto& [id, timing] : timings) layout.max_samples = std::max(layout.max_samples, max_samples(timing));
  layout.muscle_forces = settings.keep_muscle_forces;
  return layout;
}

class DryStudy final : public Study {
 public:
  DryStudy(const StudySettings& study, const model::Model& model, DrySettings settings)
      : settings_(std::move(settings)),
        timings_(timings_of(study)),
        variants_(study.variants.size()),
        keep_trajectories_(study.keep_trajectories),
        layout_(dry_layout(study, model, timings_)),
        model_(model),
        groupings_(study.variants.size()) {
    for (const auto& [id, level] : study.levels) level_variants_.emplace(id, level.variant);
    for (const VariantSettings& v : study.variants) postures_.push_back(v.posture);
  }

  std::size_t variants_compiled() const override { return variants_; }
  const simulate::TrajectoryLayout& layout() const override { return layout_; }

  LevelOutcome optimise(const Level& level) const override {
    auto start = std::chrono::steady_clock::now();
    count_optimisation();
    spend(settings_.level_cost, nullptr);
    LevelOutcome out = level_outcome(level);
    out.wall_time_s = seconds_since(start);
    return out;
  }

  // The real grouping rule at the variant's nominal posture (no equilibrium is
  // solved), found when first asked: building the model's geometry is the one
  // Simbody cost of the dry physics, paid only by a caller that stores the groups.
  MuscleGrouping muscle_grouping(const std::string& level_id) const override {
    auto it = level_variants_.find(level_id);
    if (it == level_variants_.end()) throw std::invalid_argument(fmt::format("dry physics: level {} is not in the plan", level_id));
    std::lock_guard lock(grouping_mutex_);
    std::optional<MuscleGrouping>& grouping = groupings_[it->second];
    if (!grouping) {
      const PostureSettings& p = postures_[it->second];
      grouping.emplace();
      try {
        grouping->posture_q = rig::initial_posture(model_, p.preset, p.overrides_deg_or_m);
        grouping->groups = muscle_groups(model_, grouping->posture_q);
      } catch (const InputError&) {
        grouping->groups.clear();  // a test model without the anatomy's joints: no groups
      }
    }
    return *grouping;
  }

  TaskOutcome simulate(const Config& config, const LevelOutcome& level, double displacement_m,
                       const std::atomic<bool>& should_stop) const override {
    auto start = std::chrono::steady_clock::now();
    TaskOutcome out;
    if (!spend(settings_.task_cost, &should_stop)) {
      out.error = "cancelled";
    } else if (contains(settings_.failing_displacements_m, displacement_m)) {
      out.error = fmt::format("dry physics: displacement {} m is listed in STANCESWEEP_DRY_FAIL_DISPLACEMENTS", displacement_m);
    } else {
      out = task_outcome(timing_of(config), task_seed(config, level, displacement_m), displacement_m);
    }
    out.wall_time_s = seconds_since(start);
    return out;
  }

 private:
  bool level_fails(const Level& level) const {
    for (const std::string& id : settings_.failing_levels)
      if (id == level.level_id) return true;
    return false;
  }

  LevelOutcome level_outcome(const Level& level) const {
    LevelOutcome out;
    if (level_fails(level)) {
      out.status = "Infeasible_Problem_Detected";
      out.error = fmt::format("dry physics: level {} is listed in STANCESWEEP_DRY_FAIL_LEVELS", level.level_id);
      return out;
    }
    std::uint64_t seed = string_seed(level.level_id);
    out.ok = true;
    out.status = "Solve_Succeeded";
    out.iterations = 10 + static_cast<std::int64_t>(90 * fraction(seed, 1));
    out.objective = fraction(seed, 2);
    out.max_constraint_violation = 1e-10 * fraction(seed, 3);
    double knee_Nm_per_rad = level.is_base ? 100 * fraction(seed, 4) : level.target_Nm_per_rad;
    out.hip_stiffness_srs = 200 * fraction(seed, 5);
    out.knee_stiffness_srs = knee_Nm_per_rad;
    out.ankle_stiffness_srs = 300 * fraction(seed, 6);
    out.hip_stiffness_hill = 0.5 * out.hip_stiffness_srs;
    out.knee_stiffness_hill = 0.5 * knee_Nm_per_rad;
    out.ankle_stiffness_hill = 0.5 * out.ankle_stiffness_srs;
    for (std::size_t m = 0; m < layout_.muscle_names.size(); ++m) {
      out.activations.push_back(0.01 + 0.99 * fraction(seed, 100 + m));
      out.muscle_forces_N.push_back(1000 * out.activations.back());
      out.max_activation = m == 0 ? out.activations.back() : std::max(out.max_activation, out.activations.back());
    }
    return out;
  }

  static std::uint64_t task_seed(const Config& config, const LevelOutcome& level, double displacement_m) {
    double activation_sum = 0.0;
    for (double a : level.activations) activation_sum += a;
    return task_key_seed(config.config_id, displacement_m) ^ mixed(std::bit_cast<std::uint64_t>(activation_sum));
  }

  const DryTiming& timing_of(const Config& config) const {
    auto it = timings_.find(config.config_id);
    if (it == timings_.end()) throw std::invalid_argument(fmt::format("dry physics: configuration {} is not in the plan", config.config_id));
    return it->second;
  }

  TaskOutcome task_outcome(const DryTiming& timing, std::uint64_t seed, double displacement_m) const {
    TaskOutcome out;
    out.ok = true;
    if (settings_.margin_profile) {
      dry_profile::Fall fall = dry_profile::outcome(displacement_m, timing.t_end_s);
      out.fell = fall.fell;
      out.time_to_fall_s = fall.time_to_fall_s;
    } else {
      // Falls before the end in about two runs of three; T <= 0 for some.
      double time_to_fall_s = (1.5 * timing.t_end_s) * fraction(seed, 1) - 0.1 * timing.t_end_s;
      out.fell = time_to_fall_s < timing.t_end_s;
      out.time_to_fall_s = out.fell ? time_to_fall_s : timing.t_end_s;
    }
    out.stability_index = simulate::stability_index(out.time_to_fall_s);
    // No body, so no COM to measure: com_excursion_max_m stays NaN (docs/running.md).
    set_fall_mode(out, displacement_m);
    out.integrator_steps = 100 + static_cast<long>(10000 * fraction(seed, 2));
    if (keep_trajectories_) out.trajectory = trajectory(timing, seed, displacement_m, out.time_to_fall_s);
    return out;
  }

  // A fixed stand-in for how it fell (docs/running.md): no body, so no coordinates
  // move; a fall during the move is "ankle-hip", a later one "ankle"; the COM
  // leaves by the heel when the platform moved forward, by the toe otherwise.
  static void set_fall_mode(TaskOutcome& out, double displacement_m) {
    if (!out.fell) {
      out.fall_mode = "standing";
      return;
    }
    out.fall_mode = out.time_to_fall_s <= 0.0 ? "ankle-hip" : "ankle";
    out.fall_side = displacement_m > 0.0 ? "heel" : "toe";
    out.fall_platform_m = displacement_m;
  }

  // Output-grid instants strictly before the stop (the fall or t_end); the stop follows them.
  std::size_t grid_samples_before(const DryTiming& timing, double stop_s) const {
    double span_s = std::max(0.0, stop_s + timing.perturbation_s);
    auto samples = static_cast<std::size_t>(std::ceil(span_s * timing.output_rate_Hz - 1e-9));
    return std::min(samples, static_cast<std::size_t>(layout_.max_samples - 1));
  }

  simulate::Trajectory trajectory(const DryTiming& timing, std::uint64_t seed, double displacement_m, double stop_s) const {
    simulate::Trajectory t;
    std::size_t grid = grid_samples_before(timing, stop_s);
    for (std::size_t k = 0; k < grid; ++k) t.time_s.push_back(-timing.perturbation_s + static_cast<double>(k) / timing.output_rate_Hz);
    t.time_s.push_back(std::max(stop_s, -timing.perturbation_s));
    std::size_t n = t.samples = t.time_s.size(), coordinates = layout_.coordinate_names.size();
    fill(t.q, n * coordinates, seed, 1);
    fill(t.u, n * coordinates, seed, 2);
    fill(t.com_m, n * 3, seed, 3);
    fill(t.com_velocity_m_per_s, n * 3, seed, 4);
    t.platform_m.assign(n, displacement_m);
    fill(t.bos_m, n * kBosVertices * 2, seed, 5);
    t.bos_vertices.assign(n, kBosVertices);
    fill(t.contact_force_N, n * 3, seed, 6);
    fill(t.cop_m, n * 3, seed, 7);
    if (layout_.muscle_forces) fill(t.muscle_force_N, n * layout_.muscle_names.size(), seed, 8);
    return t;
  }

  DrySettings settings_;
  std::map<std::string, DryTiming, std::less<>> timings_;
  std::size_t variants_;
  bool keep_trajectories_;
  simulate::TrajectoryLayout layout_;
  model::Model model_;
  std::map<std::string, std::size_t, std::less<>> level_variants_;
  std::vector<PostureSettings> postures_;  // per variant
  mutable std::mutex grouping_mutex_;
  mutable std::vector<std::optional<MuscleGrouping>> groupings_;  // per variant, once asked
};

}  // namespace

std::unique_ptr<const Study> compile_dry(const StudySettings& settings, const model::Model& model) {
  if (settings.variants.empty()) throw std::invalid_argument("a study has at least one variant");
  return std::make_unique<DryStudy>(settings, model, settings_from_environment());
}

}  // namespace stancesweep::study
