#include <fmt/format.h>

#include <iostream>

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

}  // namespace

void add_status_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("status", "Counts of levels and tasks done / pending / failed, and whether the store is healthy");
  auto store_file = std::make_shared<std::string>();
  cmd->add_option("STORE", *store_file, "Results store (.h5)")->required();
  cmd->callback([&action, store_file] {
    action = [store_file] {
      // A store that does not open and validate is reported as bad input (exit 2).
      results::Store store = results::Store::open(*store_file, results::Store::Access::ReadOnly);
      std::cout << status_report(store, results::has_active_writer(*store_file));
      return kExitSuccess;
    };
  });
}

}  // namespace stancesweep::cli
