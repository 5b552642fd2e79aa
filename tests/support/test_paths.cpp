#include "tests/support/test_paths.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace stancesweep::test {

namespace fs = std::filesystem;

std::string shared_path(const std::string& relative) { return std::string(STANCESWEEP_SHARED_DIR) + "/" + relative; }
std::string source_path(const std::string& relative) { return std::string(STANCESWEEP_SOURCE_DIR) + "/" + relative; }
std::string reference_model(const std::string& file) { return shared_path("models/opensim-models/" + file); }
std::string reference_values(const std::string& file) { return shared_path("reference/opensim/" + file); }

namespace {
struct TempRoot {
  fs::path root;
  TempRoot() {
    std::string tmpl = (fs::temp_directory_path() / "stancesweep-test-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary folder");
    root = tmpl;
  }
  ~TempRoot() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
};
TempRoot& temp_root() {
  static TempRoot root;
  return root;
}
}  // namespace

std::string temp_dir(const std::string& name) {
  fs::path dir = temp_root().root / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandResult run_stancesweep(const std::string& args) {
  std::string dir = temp_dir("command-output");
  std::string out_file = dir + "/out.txt", err_file = dir + "/err.txt";
  std::string cmd = std::string("'") + STANCESWEEP_EXECUTABLE + "' " + args + " >'" + out_file + "' 2>'" + err_file + "'";
  int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out_file);
  r.err = read_text(err_file);
  return r;
}

}  // namespace stancesweep::test
