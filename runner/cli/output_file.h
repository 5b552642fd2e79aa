#pragma once
// Where a command writes its output: a file (overwritten), or stdout for "-".
#include <string>

namespace stancesweep::cli {

// InputError (key `option`) when the file cannot be written.
void write_output(const std::string& path, const std::string& text, const std::string& option = "-o");

}  // namespace stancesweep::cli
