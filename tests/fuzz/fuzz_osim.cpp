// The .osim reader. Input: the text of a model file.
#include <string>

#include "core/model/osim_reader.h"
#include "tests/fuzz/fuzz_input.h"

namespace ss = stancesweep;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  ss::fuzz::expect_input_errors([&] { ss::model::read_osim_text(xml, "fuzz.osim"); });
  return 0;
}
