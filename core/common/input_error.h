#pragma once
// Bad input (a specification, model file, store or argument) is reported with
// InputError: it names the file, the line or key, and what was expected. The CLI
// turns it into exit code 2. Everything inside the core trusts validated input.
#include <stdexcept>
#include <string>

namespace stancesweep {

struct InputLocation {
  std::string file;  // path as the user gave it; empty when there is no file
  int line = 0;      // 1-based; 0 when unknown
  std::string key;   // element, key or argument name; empty when not applicable
};

class InputError : public std::runtime_error {
 public:
  InputError(InputLocation where, const std::string& what_is_wrong);
  const InputLocation& where() const { return where_; }
  const std::string& problem() const { return problem_; }

 private:
  InputLocation where_;
  std::string problem_;
};

// "file:line: key: problem", leaving out the parts that are unknown.
std::string format_input_error(const InputLocation& where, const std::string& problem);

}  // namespace stancesweep
