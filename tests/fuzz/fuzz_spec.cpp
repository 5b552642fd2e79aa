// The specification reader with --set overrides, as `validate` and `run` use it.
// Input: a specification's text, in which every line starting with "--set " is taken
// out and is one override (the rest of the line), in order. The text stands for
// examples/fuzz.toml, so "../models/gait2354.osim" names the bundled model.
#include <string>
#include <string_view>
#include <vector>

#include "runner/spec/model_consistency.h"
#include "runner/spec/spec_reader.h"
#include "tests/fuzz/fuzz_input.h"

namespace ss = stancesweep;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string kName = ss::fuzz::source_path("examples/fuzz.toml");
  constexpr std::string_view kSet = "--set ";
  std::string_view input(reinterpret_cast<const char*>(data), size);
  std::string text;
  std::vector<std::string> overrides;
  while (!input.empty()) {
    std::size_t end = input.find('\n');
    std::string_view line = input.substr(0, end == std::string_view::npos ? input.size() : end + 1);
    input.remove_prefix(line.size());
    if (line.starts_with(kSet)) {
      line.remove_prefix(kSet.size());
      if (line.ends_with('\n')) line.remove_suffix(1);
      overrides.emplace_back(line);
    } else {
      text += line;
    }
  }
  ss::fuzz::expect_input_errors([&] {
    ss::spec::SweepSpec spec = ss::spec::read_spec_text(text, kName, overrides);
    ss::spec::check_spec_against_model(spec, ss::fuzz::bundled_model());
    // The first and the last combination of the axes, each read as a study of its own.
    if (!spec.axes.empty()) {
      std::vector<std::size_t> first(spec.axes.size(), 0), last;
      for (const auto& axis : spec.axes) last.push_back(axis.values.size() - 1);
      ss::spec::spec_at(spec, first);
      ss::spec::spec_at(spec, last);
    }
  });
  return 0;
}
