#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "results/store.h"
#include "results/write_lock.h"
#include "runner/cli/commands.h"
#include "runner/cli/exit_codes.h"

namespace stancesweep::cli {

namespace {

std::string stage_line(const char* stage, const results::StageCounts& c) {
  return fmt::format("{:<21}{:>9}{:>9}{:>9}{:>9}\n", stage, c.total, c.done, c.pending, c.failed);
}

std::string status_report(const results::Store& store, bool writer_active) {
  results::StoreMetadata meta = store.metadata();
  results::StudyDefinition study = store.definition();
  std::string out = fmt::format("store    {}\n", store.path());
  out += fmt::format("written  by stancesweep {} (store format {})\n", meta.tool_version, meta.format_version);
  std::string updated = meta.updated_utc.empty() ? "never (nothing committed)" : meta.updated_utc;
  out += fmt::format("created  {}\nupdated  {}\n", meta.created_utc, updated);
  out += fmt::format("study    {} (sha256 {})\n", study.provenance.spec_file, study.provenance.spec_sha256);
  out += fmt::format("model    {} (sha256 {})\n", study.provenance.model_file, study.provenance.model_sha256);
  out += fmt::format("writer   {}\n\n", writer_active ? "a process is writing this store now" : "none");
  out += fmt::format("{:<21}{:>9}{:>9}{:>9}{:>9}\n", "stage", "total", "done", "pending", "failed");
  out += stage_line("optimisation levels", store.level_counts());
  out += stage_line("simulation tasks", store.task_counts());
  std::vector<std::string> problems = store.health_problems();
  out += fmt::format("\nhealthy  {}\n", problems.empty() ? "yes" : "no");
  for (const std::string& p : problems) out += fmt::format("  - {}\n", p);
  return out;
}

nlohmann::ordered_json stage_json(const results::StageCounts& c) {
  return {{"total", c.total}, {"done", c.done}, {"pending", c.pending}, {"failed", c.failed}};
}

// The text report's facts, for scripts and workflow managers.
std::string status_json(const results::Store& store, bool writer_active) {
  results::StoreMetadata meta = store.metadata();
  results::StudyDefinition study = store.definition();
  std::vector<std::string> problems = store.health_problems();
  const results::StageCounts levels = store.level_counts(), tasks = store.task_counts();
  nlohmann::ordered_json j = {
      {"store", store.path()},
      {"tool_version", meta.tool_version},
      {"format_version", meta.format_version},
      {"created_utc", meta.created_utc},
      {"updated_utc", meta.updated_utc.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(meta.updated_utc)},
      {"spec_file", study.provenance.spec_file},
      {"spec_sha256", study.provenance.spec_sha256},
      {"model_file", study.provenance.model_file},
      {"model_sha256", study.provenance.model_sha256},
      {"writer_active", writer_active},
      {"levels", stage_json(levels)},
      {"tasks", stage_json(tasks)},
      {"complete", levels.pending + tasks.pending == 0 && levels.failed + tasks.failed == 0},
      {"healthy", problems.empty()},
      {"problems", problems},
  };
  return j.dump(2) + "\n";
}

}  // namespace

void add_status_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("status", "Counts of levels and tasks done / pending / failed, and whether the store is healthy");
  auto store_file = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("text");
  cmd->add_option("STORE", *store_file, "Results store (.h5)")->required();
  cmd->add_option("--format", *format, "text, or json (one object: provenance, counts per stage, complete, healthy, problems)")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->callback([&action, store_file, format] {
    action = [store_file, format] {
      // A store that does not open and validate is reported as bad input (exit 2).
      results::Store store = results::Store::open(*store_file, results::Store::Access::ReadOnly);
      bool writer = results::has_active_writer(*store_file);
      std::cout << (*format == "json" ? status_json(store, writer) : status_report(store, writer));
      return kExitSuccess;
    };
  });
}

}  // namespace stancesweep::cli
