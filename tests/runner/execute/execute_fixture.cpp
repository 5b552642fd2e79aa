#include "tests/runner/execute/execute_fixture.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fmt/format.h>
#include <stdexcept>

#include "results/query/format.h"
#include "tests/support/test_paths.h"

extern char** environ;

namespace stancesweep::test {

namespace {

std::string toml_list(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += fmt::format("{}{}", i ? ", " : "", values[i]);
  return text + "]";
}

// Timing columns and commit counts; everything else is a function of the specification.
bool varies_between_runs(const std::string& column) {
  return column == "opt_wall_time" || column == "sim_wall_time" || column == "commit_count";
}

}  // namespace

std::string write_dry_spec(const std::string& dir, const std::string& name, const DryStudy& study) {
  std::string path = dir + "/" + name;
  write_text(path, fmt::format("[model]\nfile = \"{}\"\n\n[coactivation]\nlevels_Nm_per_rad = {}\n\n[perturbation]\ndisplacements_m = {}\n\n{}",
                               source_path("models/gait2354.osim"), toml_list(study.levels_Nm_per_rad), toml_list(study.displacements_m),
                               study.extra_toml));
  return path;
}

std::string result_csv(const results::Store& store, const std::string& table_name) {
  results::Table table = store.table(table_name);
  std::vector<std::string> columns;
  for (const std::string& c : table.column_names())
    if (!varies_between_runs(c)) columns.push_back(c);
  std::vector<std::size_t> rows(table.rows());
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = i;
  return results::query::render(table.select(rows, columns), results::query::Format::Csv);
}

ScopedEnvironment::ScopedEnvironment(std::initializer_list<std::pair<std::string, std::string>> values) : values_(values) {
  for (const auto& [name, value] : values_) ::setenv(name.c_str(), value.c_str(), 1);
}

ScopedEnvironment::~ScopedEnvironment() {
  for (const auto& [name, value] : values_) ::unsetenv(name.c_str());
}

Background start_stancesweep(const std::vector<std::string>& args, const std::string& dir) {
  Background process;
  process.err_file = dir + "/stderr.txt";
  std::vector<std::string> argv_text{STANCESWEEP_EXECUTABLE};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, (dir + "/stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, process.err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  int error = posix_spawn(&process.pid, argv[0], &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (error != 0) throw std::runtime_error("cannot start " + argv_text[0]);
  return process;
}

int wait_for_exit(const Background& process) {
  int status = 0;
  if (::waitpid(process.pid, &status, 0) != process.pid) throw std::runtime_error("waitpid failed");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace stancesweep::test
