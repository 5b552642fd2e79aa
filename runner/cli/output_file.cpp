#include "runner/cli/output_file.h"

#include <fstream>
#include <iostream>

#include "core/common/input_error.h"

namespace stancesweep::cli {

void write_output(const std::string& path, const std::string& text, const std::string& option) {
  if (path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) throw InputError({"stdout", 0, option}, "cannot write to standard output");
    return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw InputError({path, 0, option}, "cannot write the output file");
}

}  // namespace stancesweep::cli
