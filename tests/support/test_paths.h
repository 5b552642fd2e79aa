#pragma once
// Where tests find the reference models and OpenSim values (in ../shared), the
// source tree and the stancesweep executable, plus a helper to run the CLI.
#include <string>

namespace stancesweep::test {

std::string shared_path(const std::string& relative);   // ../shared/<relative>
std::string source_path(const std::string& relative);   // <source>/<relative>
std::string reference_model(const std::string& file);   // ../shared/models/opensim-models/<file>
std::string reference_values(const std::string& file);  // ../shared/reference/opensim/<file>

// A fresh empty folder for one test, removed at process exit.
std::string temp_dir(const std::string& name);
void write_text(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs build/stancesweep with the given argument string (shell-quoted by the caller).
CommandResult run_stancesweep(const std::string& args);

}  // namespace stancesweep::test
