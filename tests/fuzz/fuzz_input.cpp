#include "tests/fuzz/fuzz_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/common/input_error.h"
#include "core/model/osim_reader.h"

namespace stancesweep::fuzz {

void expect_input_errors(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: bad input raised an exception that is not an InputError: %s\n", e.what());
    std::abort();
  }
}

namespace {

// The scratch files of this process, removed when it ends normally.
struct ScratchFiles {
  std::map<std::string, std::string, std::less<>> by_suffix;
  ~ScratchFiles() {
    for (const auto& [suffix, path] : by_suffix) std::filesystem::remove(path);
  }
};

}  // namespace

const std::string& scratch_file(std::string_view bytes, std::string_view suffix) {
  static ScratchFiles files;
  auto it = files.by_suffix.find(suffix);
  if (it == files.by_suffix.end()) {
    const char* tmp = std::getenv("TMPDIR");
    std::string path = std::string(tmp && *tmp ? tmp : "/tmp") + "/stancesweep-fuzz-" + std::to_string(::getpid()) + std::string(suffix);
    it = files.by_suffix.emplace(std::string(suffix), path).first;
  }
  std::ofstream out(it->second, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out.flush()) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", it->second.c_str());
    std::abort();
  }
  return it->second;
}

std::string source_path(std::string_view relative) { return std::string(STANCESWEEP_SOURCE_DIR) + "/" + std::string(relative); }

const model::Model& bundled_model() {
  static const model::Model model = model::read_osim_file(source_path("models/gait2354.osim"));
  return model;
}

}  // namespace stancesweep::fuzz
