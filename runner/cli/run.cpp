// run, optimize, resume and simulate: the commands that compute (docs/running.md).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <toml++/toml.h>

#include "core/common/input_error.h"
#include "results/store.h"
#include "runner/cli/commands.h"
#include "runner/cli/exit_codes.h"
#include "runner/cli/mpi_command.h"
#include "runner/cli/output_file.h"
#include "runner/cli/version.h"
#include "runner/execute/executor.h"
#include "runner/execute/interrupt.h"
#include "runner/execute/refinement.h"
#include "runner/execute/simulation_json.h"
#include "runner/execute/stored_study.h"
#include "runner/execute/study_definition.h"
#include "runner/execute/work.h"
#include "runner/plan/shard.h"
#include "runner/spec/joined.h"
#include "runner/spec/spec_reader.h"
#include "runner/study_settings.h"

namespace stancesweep::cli {

namespace {

struct SweepOptions {
  std::string spec_file;
  std::string store_file;
  std::vector<std::string> overrides;
  int threads = 0;
  bool dry_physics = false;
  std::string shard;  // K/N or auto; empty: the whole study
  bool mpi = false;
  bool resume = false;  // run: continue STORE when it exists
};

struct ResumeOptions {
  std::string store_file;
  std::string new_spec_file;
  std::vector<std::string> new_spec_overrides;  // run --resume: its --set overrides
  int threads = 0;
  bool retry_failed = false;
  bool dry_physics = false;
  bool mpi = false;
};

struct SimulateOptions {
  std::string spec_file;
  std::string config_id;
  double displacement_m = 0.0;
  std::string out_file;
  std::vector<std::string> overrides;
  bool dry_physics = false;
};

std::unique_ptr<const study::Study> make_physics(bool dry, const spec::SweepSpec& spec, const plan::Plan& plan) {
  return dry ? runner::compile_dry_study(spec, plan) : runner::compile_study(spec, plan);
}

// Checked before the physics is built, which may take a while.
void refuse_existing_store(const std::string& path) {
  std::error_code unreadable;
  if (std::filesystem::exists(path, unreadable) || unreadable)
    throw InputError({path, 0, "-o"}, "already exists: run and optimize make a new store; continue this one with `stancesweep resume " +
                                          path + "`, or give another file name");
}

// 3 when interrupted; otherwise 1 when the store holds failed levels or tasks.
int session_exit_code(const execute::SessionSummary& summary, const results::Store& store) {
  if (summary.interrupted) return kExitInterrupted;
  return store.level_counts().failed + store.task_counts().failed > 0 ? kExitTasksFailed : kExitSuccess;
}

// Refinement rounds grow the study while it runs; shards and MPI jobs plan their work up front.
void refuse_refinement_across_machines(const spec::SweepSpec& spec, const SessionRunner& how, bool shard) {
  if (!spec.perturbation.refine.enabled || !(how.mpi || shard)) return;
  throw InputError({spec.source_file, 0, "perturbation.refine"},
                   fmt::format("refinement of the displacement axis runs on one machine only, not with {}: run without it, or set "
                               "perturbation.refine = false for the sharded or MPI run",
                               how.mpi ? "--mpi" : "--shard"));
}

// The session's work, then (with [perturbation] refine) rounds of refinement
// tasks: each round extends the store by the points the committed results ask
// for and runs them, until no configuration asks for more.
int run_session(results::Store& store, plan::Plan plan, const study::Study& physics, execute::Work work, const spec::SweepSpec& spec,
                SessionRunner& how, execute::Stages stages) {
  const bool refine = spec.perturbation.refine.enabled && stages == execute::Stages::OptimisationAndSimulation;
  for (int round = 0;; ++round) {
    std::unique_ptr<execute::ProgressReporter> progress = execute::make_progress_reporter(stderr);
    execute::SessionSummary summary = run_work(how, spec, physics, plan, work, store, execute::interrupt_flag(), progress.get());
    std::vector<plan::RefinementPoint> points;
    if (refine && !summary.interrupted) points = execute::next_refinement_round(plan, store, spec.perturbation.refine);
    if (points.empty()) {
      int code = session_exit_code(summary, store);
      store.close();
      return code;
    }
    plan = plan::with_refinement_points(plan, points);
    std::string path = store.path();
    results::StudyDefinition study = execute::make_study_definition(spec, plan, physics, stancesweep_version());
    store.close();
    store = results::Store::extend(path, study);
    spdlog::info("refinement round {}: {} tasks added", round + 1, points.size());
    work = execute::pending_work(plan, store, false, execute::Stages::OptimisationAndSimulation);
  }
}

int resume_sweep(const ResumeOptions& o, SessionRunner& how);

// Thrown from the creation progress when SIGINT or SIGTERM arrived: the
// half-built store is removed and the command exits 3.
struct CreationInterrupted {};

// A large store takes seconds to create: its progress is printed from the
// start (a JSON line off a terminal, as the sweep's progress), then at most once
// a second and at the end; an interruption stops the creation at the next block.
results::Store::CreationProgress creation_progress(const std::string& store_file) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  auto last = std::make_shared<std::optional<Clock::time_point>>();
  const bool terminal = ::isatty(::fileno(stderr));
  return [=](std::uint64_t written, std::uint64_t total) {
    if (execute::interrupt_flag().load()) throw CreationInterrupted{};
    const Clock::time_point now = Clock::now();
    if (*last && now - **last < std::chrono::seconds(1) && written != total) return;
    *last = now;
    const double elapsed_s = std::chrono::duration<double>(now - start).count();
    if (terminal)
      fmt::print(stderr, "creating {}: {} of {} task rows written, {:.1f} s\n", store_file, written, total, elapsed_s);
    else
      fmt::print(stderr, "{{\"event\":\"creating_store\",\"elapsed_s\":{},\"task_rows_written\":{},\"task_rows\":{}}}\n", elapsed_s, written,
                 total);
    std::fflush(stderr);
  };
}

int run_new_sweep(const SweepOptions& o, execute::Stages stages, SessionRunner& how) {
  std::error_code unreadable;
  if (o.resume && (std::filesystem::exists(o.store_file, unreadable) || unreadable)) {
    // Run or resume: the store continues, extended when SPEC adds axis values.
    ResumeOptions r{o.store_file, o.spec_file, o.overrides, o.threads, false, o.dry_physics, o.mpi};
    return resume_sweep(r, how);
  }
  execute::InterruptHandler interrupt(kExitInterrupted);
  std::optional<plan::ShardIndex> shard;
  if (!o.shard.empty()) shard = plan::parse_shard(o.shard, "--shard");
  spec::SweepSpec spec = spec::read_spec_file(o.spec_file, o.overrides);
  refuse_refinement_across_machines(spec, how, shard.has_value());
  refuse_existing_store(o.store_file);
  plan::Plan plan = plan::make_plan(spec);
  plan::Plan part = shard ? plan::shard_of(plan, *shard, "--shard") : plan;
  // The physics is built for the whole plan, so a shard's numbers are the whole study's.
  std::unique_ptr<const study::Study> physics = make_physics(o.dry_physics, spec, plan);
  results::StudyDefinition study = execute::make_study_definition(spec, part, *physics, stancesweep_version());
  std::optional<results::Store> store;
  try {
    store.emplace(results::Store::create(o.store_file, study, creation_progress(o.store_file)));
  } catch (const CreationInterrupted&) {
    fmt::print(stderr, "stancesweep: interrupted while creating {}; no store was left behind\n", o.store_file);
    return kExitInterrupted;
  }
  return run_session(*store, part, *physics, execute::pending_work(part, *store, false, stages), spec, how, stages);
}

// A shard's store holds part of the plan (docs/cluster.md): its session runs that part.
plan::Plan part_in_store(const plan::Plan& plan, const results::Store& store) {
  std::vector<std::int64_t> ids;
  for (const results::TaskDefinition& task : store.definition().tasks) ids.push_back(task.task_id);
  if (ids.size() >= plan.tasks.size()) return plan;
  try {
    return plan::restrict_to_tasks(plan, ids);
  } catch (const std::out_of_range&) {
    return plan;  // not part of this plan: require_same_study says how they differ
  }
}

struct StudyToResume {
  spec::SweepSpec spec;
  bool extends = false;  // the store must be extended to it first
};

// The recorded spec_file is as it was given to run; when that was relative, the
// folder it was relative to is found again from the store's absolute model
// path: the one from which the specification's model.file leads to it. Then a
// relative model.file resolves as it did when the sweep started, from any folder.
results::Provenance located(results::Provenance p) {
  namespace fs = std::filesystem;
  if (fs::path(p.spec_file).is_absolute()) return p;
  std::optional<std::string> file;
  try {
    file = toml::parse(p.effective_toml)["model"]["file"].value<std::string>();
  } catch (const toml::parse_error&) {
    return p;  // stored_spec reports it
  }
  if (!file || fs::path(*file).is_absolute()) return p;
  const fs::path relative = fs::path(*file).lexically_normal();
  fs::path folder = fs::path(p.model_file).parent_path();
  const fs::path model_folder = relative.parent_path(), spec_folder = fs::path(p.spec_file).parent_path();
  std::vector<fs::path> parts(model_folder.begin(), model_folder.end());
  // The spec's own folder names where they are known; a ".." only needs some name to undo.
  std::vector<fs::path> spec_parts(spec_folder.begin(), spec_folder.end());
  for (auto part = parts.rbegin(); part != parts.rend(); ++part) {
    if (*part == "..") {
      folder /= spec_parts.empty() ? fs::path("spec-folder") : spec_parts.back();
      if (!spec_parts.empty()) spec_parts.pop_back();
    } else if (*part != "." && folder.filename() == *part) {
      folder = folder.parent_path();
    } else if (*part != ".") {
      return p;  // the model path does not end as model.file says
    }
  }
  if ((folder / relative).lexically_normal() != fs::path(p.model_file).lexically_normal()) return p;
  p.spec_file = (folder / fs::path(p.spec_file).filename()).string();
  return p;
}

// A specification file edited since the sweep started is not silently ignored.
void refuse_edited_spec_file(const results::Provenance& stored, const std::string& store_path) {
  std::error_code missing;
  if (!std::filesystem::is_regular_file(stored.spec_file, missing)) {
    // Gone, the store holds the study. A relative path that could not be located
    // (model.file absolute) may just be out of reach from here: say so rather than stay silent.
    if (std::filesystem::path(stored.spec_file).is_relative())
      spdlog::warn("the specification file {} was given relative to the folder the sweep started in and is not found from here, so "
                   "an edit to it since cannot be detected; resuming the store's own study (resume from that folder, or pass "
                   "--spec FILE, to check it)",
                   stored.spec_file);
    return;
  }
  std::string sha256;
  try {
    sha256 = spec::read_spec_file(stored.spec_file, stored.overrides).sha256;
  } catch (const InputError&) {
    sha256 = "(it does not read as a specification now)";
  }
  if (sha256 == stored.spec_sha256) return;
  throw InputError({store_path, 0, "study/spec_sha256"},
                   fmt::format("the specification file {} has changed since this sweep started (SHA-256 {}, the store's study {}): "
                               "resume STORE --spec {} extends the study to it (only added axis values), or restore the file",
                               stored.spec_file, sha256, stored.spec_sha256, stored.spec_file));
}

// The store's own study, or the one of --spec when that only adds axis values.
StudyToResume study_to_resume(const ResumeOptions& o, const results::Provenance& stored) {
  spec::SweepSpec spec = execute::stored_spec(stored, o.store_file);
  if (o.new_spec_file.empty()) {
    refuse_edited_spec_file(stored, o.store_file);
    return {spec, false};
  }
  spec::SweepSpec extended = spec::read_spec_file(o.new_spec_file, o.new_spec_overrides);
  if (extended.sha256 == spec.sha256) return {spec, false};
  execute::require_only_added_axis_values(spec, extended);
  return {extended, true};
}

int resume_sweep(const ResumeOptions& o, SessionRunner& how) {
  execute::InterruptHandler interrupt(kExitInterrupted);
  results::Provenance stored = located(results::Store::open(o.store_file, results::Store::Access::ReadOnly).definition().provenance);
  auto [spec, extends] = study_to_resume(o, stored);
  execute::require_same_model(spec, stored, o.store_file);
  refuse_refinement_across_machines(spec, how, false);
  // The refinement tasks already in the store are part of its study.
  plan::Plan plan = execute::with_stored_refinement(plan::make_plan(spec),
                                                    results::Store::open(o.store_file, results::Store::Access::ReadOnly).definition());
  std::unique_ptr<const study::Study> physics = make_physics(o.dry_physics, spec, plan);
  results::StudyDefinition study = execute::make_study_definition(spec, plan, *physics, stancesweep_version());
  results::Store store =
      extends ? results::Store::extend(o.store_file, study) : results::Store::open(o.store_file, results::Store::Access::ReadWrite);
  plan::Plan part = extends ? plan : part_in_store(plan, store);
  if (part.tasks.size() < plan.tasks.size()) study = execute::make_study_definition(spec, part, *physics, stancesweep_version());
  execute::require_same_study(store.definition(), study, o.store_file);
  if (extends) spdlog::info("extended {} to {} levels and {} tasks", o.store_file, study.levels.size(), study.tasks.size());
  return run_session(store, part, *physics, execute::pending_work(part, store, o.retry_failed, execute::Stages::OptimisationAndSimulation),
                     spec, how, execute::Stages::OptimisationAndSimulation);
}

const plan::Config& find_config_or_fail(const plan::Plan& plan, const std::string& config_id, const std::string& spec_file) {
  if (const plan::Config* config = plan::find_config(plan, config_id)) return *config;
  std::vector<std::string> ids;
  for (const plan::Config& c : plan.configs) ids.push_back(c.config_id);
  throw InputError({spec_file, 0, "--config"},
                   fmt::format("the specification has no configuration '{}'; it has {}", config_id, spec::joined(ids, ", ")));
}

int simulate_one(const SimulateOptions& o) {
  execute::InterruptHandler interrupt(kExitInterrupted);
  spec::SweepSpec spec = spec::read_spec_file(o.spec_file, o.overrides);
  plan::Plan plan = plan::make_plan(spec);
  const plan::Config& config = find_config_or_fail(plan, o.config_id, o.spec_file);
  if (!std::isfinite(o.displacement_m)) throw InputError({"", 0, "--displacement"}, "must be a finite number of metres");
  std::unique_ptr<const study::Study> physics = make_physics(o.dry_physics, spec, plan);
  const plan::Level& level = plan.levels[config.level];
  std::size_t muscles = physics->layout().muscle_names.size();
  // The level as a sweep's store would hold it, so the numbers are a sweep's.
  study::LevelOutcome solved = execute::to_level_outcome(execute::to_level_result(level, physics->optimise(level), muscles));
  std::optional<study::TaskOutcome> task;
  if (solved.ok) task = physics->simulate(config, solved, o.displacement_m, execute::interrupt_flag());
  if (execute::interrupt_flag().load()) return kExitInterrupted;
  write_output(o.out_file,
               execute::simulation_json(plan, config, o.displacement_m, physics->layout(), solved, task ? &*task : nullptr).dump(1) + "\n");
  return task && task->ok ? kExitSuccess : kExitTasksFailed;
}

void add_mpi_flag(CLI::App* cmd, bool& mpi) {
  cmd->add_flag("--mpi", mpi, "Under mpirun: rank 0 writes the store, the other ranks compute (--threads each)");
}

// The command on this machine, or on every rank of an MPI job.
int run_command(bool mpi, bool dry_physics, int threads, const std::function<int(SessionRunner&)>& command) {
  SessionRunner how{threads, dry_physics, mpi};
  return on_every_rank(how, [&] { return command(how); }, make_physics);
}

// Hidden: the stand-in physics of core/study/study.h, for tests and benchmarks.
void add_dry_physics_flag(CLI::App* cmd, bool& dry_physics) {
  cmd->add_flag("--dry-physics", dry_physics, "Use the deterministic stand-in physics")->group("");
}

void add_threads_option(CLI::App* cmd, int& threads) {
  cmd->add_option("--threads", threads, fmt::format("Worker threads (default: every core, {} here)", execute::all_cores()))
      ->check(CLI::Range(1, 4096));
}

void add_set_option(CLI::App* cmd, std::vector<std::string>& overrides) {
  cmd->add_option("--set", overrides, "Override a key of the specification: section.key=VALUE (VALUE is TOML); repeatable")
      ->allow_extra_args(false);
}

void add_sweep_command(CLI::App& app, Action& action, const char* name, const char* description, execute::Stages stages) {
  auto* cmd = app.add_subcommand(name, description);
  auto o = std::make_shared<SweepOptions>();
  cmd->add_option("SPEC", o->spec_file, "Sweep specification (TOML)")->required();
  cmd->add_option("-o,--output", o->store_file, "New results store (.h5); an existing file is refused unless --resume")->required();
  if (stages == execute::Stages::OptimisationAndSimulation)
    cmd->add_flag("--resume", o->resume,
                  "Run or resume: an existing STORE of this study continues (extended when SPEC only adds axis values); "
                  "a complete one is left as it is");
  add_threads_option(cmd, o->threads);
  add_set_option(cmd, o->overrides);
  add_dry_physics_flag(cmd, o->dry_physics);
  cmd->add_option("--shard", o->shard,
                  "Only shard K of N of the study (K from 0), or auto: the task of a Slurm job array; `merge` joins the shard stores");
  add_mpi_flag(cmd, o->mpi);
  cmd->callback([&action, o, stages] {
    action = [o, stages] {
      return run_command(o->mpi, o->dry_physics, o->threads, [&](SessionRunner& how) { return run_new_sweep(*o, stages, how); });
    };
  });
}

}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  add_sweep_command(app, action, "run", "Plan and run a whole sweep (optimisations, then simulations) into a new store",
                    execute::Stages::OptimisationAndSimulation);
}

void add_optimize_command(CLI::App& app, Action& action) {
  add_sweep_command(app, action, "optimize", "Only the static-optimisation stage, into a new store (resume runs the simulations)",
                    execute::Stages::OptimisationOnly);
}

void add_resume_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("resume", "Finish an interrupted sweep; the specification is read back from the store, done work is never redone");
  auto o = std::make_shared<ResumeOptions>();
  cmd->add_option("STORE", o->store_file, "Results store (.h5)")->required();
  add_threads_option(cmd, o->threads);
  cmd->add_flag("--retry-failed", o->retry_failed, "Also run the failed levels and tasks again");
  cmd->add_option("--spec", o->new_spec_file,
                  "Extend the study to this specification first; it may only add co-activation levels, displacements or muscle models");
  add_dry_physics_flag(cmd, o->dry_physics);
  add_mpi_flag(cmd, o->mpi);
  cmd->callback([&action, o] {
    action = [o] { return run_command(o->mpi, o->dry_physics, o->threads, [&](SessionRunner& how) { return resume_sweep(*o, how); }); };
  });
}

void add_simulate_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("simulate", "One simulation, for debugging: its level's optimisation, the outcome and trajectory as JSON");
  auto o = std::make_shared<SimulateOptions>();
  cmd->add_option("SPEC", o->spec_file, "Sweep specification (TOML)")->required();
  cmd->add_option("--config", o->config_id, "Configuration id, e.g. srs-k300 or hill-base")->required();
  cmd->add_option("--displacement", o->displacement_m, "Platform displacement D (m)")->required();
  cmd->add_option("-o,--output", o->out_file, "Output JSON file (overwritten); - for stdout")->required();
  add_set_option(cmd, o->overrides);
  add_dry_physics_flag(cmd, o->dry_physics);
  cmd->callback([&action, o] {
    action = [o] { return simulate_one(*o); };
  });
}

}  // namespace stancesweep::cli
