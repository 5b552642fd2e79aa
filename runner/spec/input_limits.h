#pragma once
// Limits on what a specification may be, checked before anything else looks at
// it: the size, nesting depth and encoding of its text and of each --set
// override (checked before the TOML parser sees them, since a parser that
// recurses can be driven off the end of its stack), and the physically
// meaningful range of every numeric key (one table, read where the keys are
// read). docs/running.md, "Limits on the input", lists them.
#include <span>
#include <string>
#include <string_view>

#include "runner/spec/toml_fields.h"

namespace stancesweep::spec {

// A specification's text: far above any real study, below what the store keeps
// in one piece.
inline constexpr std::size_t kMaxSpecBytes = 1'000'000;
// One --set argument.
inline constexpr std::size_t kMaxOverrideBytes = 65'536;
// Tables, arrays and dotted-key segments nested in one statement (a table
// header or a key = value line); the specification itself needs 4.
inline constexpr int kMaxNesting = 32;

// InputError naming the file and line unless `text` is valid UTF-8, at most
// kMaxSpecBytes long and nested at most kMaxNesting deep.
void check_spec_text(std::string_view text, const std::string& display_name);
// The same for one --set argument, named in the message (shortened when long).
void check_override_text(std::string_view override_text);

// The accepted range of one numeric key, and why.
struct KeyBound {
  std::string_view key;  // dotted key; "*" stands for each of several tables
  NumberRule rule;
  std::string_view reason;
};
std::span<const KeyBound> key_bounds();
// The rule of a key of key_bounds(); std::logic_error for a key it lacks.
const NumberRule& bound(std::string_view key);

}  // namespace stancesweep::spec
