#include "core/common/input_error.h"

#include <fmt/format.h>

namespace stancesweep {

std::string format_input_error(const InputLocation& where, const std::string& problem) {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) out += fmt::format(":{}", where.line);
    out += ": ";
  } else if (where.line > 0) {
    out += fmt::format("line {}: ", where.line);
  }
  if (!where.key.empty()) out += where.key + ": ";
  out += problem;
  return out;
}

InputError::InputError(InputLocation where, const std::string& what_is_wrong)
    : std::runtime_error(format_input_error(where, what_is_wrong)),
      where_(std::move(where)),
      problem_(what_is_wrong) {}

}  // namespace stancesweep
