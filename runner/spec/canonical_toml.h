#pragma once
// The canonical text of a specification: every setting with its default filled
// in, axes expanded to sorted lists, keys sorted, one spelling per value. Equal
// studies therefore have equal text and equal SHA-256, however they were typed,
// and the text reads back (read_spec_text) into the same specification.
#include <toml++/toml.h>

#include <string>
#include <string_view>

#include "runner/spec/sweep_spec.h"

namespace stancesweep::spec {

toml::table spec_to_table(const SweepSpec& spec);

// Tables as [headers] (skipped for tables holding only tables), arrays of tables
// as [[headers]], floats in their shortest round-trip form with a '.' or exponent.
std::string canonical_toml(const toml::table& table);

// A key TOML allows unquoted: letters, digits, '_' and '-'.
bool is_bare_key(std::string_view key);

// A TOML basic string: "..." with quotes, backslashes and control characters escaped.
std::string toml_string_literal(std::string_view text);

}  // namespace stancesweep::spec
