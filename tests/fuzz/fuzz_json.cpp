// The pose (--pose) and activation (--activations) readers of the model commands, on
// the bundled model. Input: the JSON text; both readers get it as a file and, when it
// starts like an object, inline as the option's value.
#include <string>
#include <vector>

#include "runner/cli/json_inputs.h"
#include "tests/fuzz/fuzz_input.h"

namespace ss = stancesweep;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ss::model::Model& model = ss::fuzz::bundled_model();
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> arguments{ss::fuzz::scratch_file(text, ".json")};
  // Anything else not starting with '{' would be read as a file name.
  std::size_t first = text.find_first_not_of(" \t\n");
  if (first != std::string::npos && text[first] == '{') arguments.push_back(text);
  for (const std::string& argument : arguments) {
    ss::fuzz::expect_input_errors([&] { ss::cli::read_pose_file(argument, model); });
    ss::fuzz::expect_input_errors([&] { ss::cli::read_activations_file(argument, model, 0.0); });
  }
  return 0;
}
