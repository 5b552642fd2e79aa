#pragma once
// What every fuzz target shares. A target's entry point (LLVMFuzzerTestOneInput)
// is run by libFuzzer in the fuzz build and by replay_main.cpp everywhere else.
// An input may be refused only with an InputError (exit 2 at the command line);
// any other exception is a finding: it is printed and the process aborts, which
// libFuzzer records as a crash and a replay test reports as a failure.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <string_view>

#include "core/model/model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace stancesweep::fuzz {

// Runs `read`; returns normally when it succeeds or throws an InputError.
void expect_input_errors(const std::function<void()>& read);

// The input's bytes in a file of this process (in $TMPDIR or /tmp), rewritten at each call
// and removed at exit; `suffix` ends its name.
const std::string& scratch_file(std::string_view bytes, std::string_view suffix);

// models/gait2354.osim, read once.
const model::Model& bundled_model();
// The bundled model's path, and a path in examples/ for inputs that resolve paths from
// their own folder (a specification's model file).
std::string source_path(std::string_view relative);

}  // namespace stancesweep::fuzz
