#pragma once
// Reads a sweep specification (TOML; every key in docs/specification.md, schema
// in schemas/sweep.schema.json) into a validated SweepSpec with every default
// filled in. Bad input is an InputError naming the file (or the --set override),
// the line, the dotted key and what was expected.
#include <string>
#include <vector>

#include "runner/spec/sweep_spec.h"

namespace stancesweep::spec {

// `overrides`: "section.key=VALUE" strings (the CLI's --set), applied in order
// before validation and kept in SweepSpec::overrides.
SweepSpec read_spec_file(const std::string& path, const std::vector<std::string>& overrides = {});

// `display_name` stands for the file in messages; a relative model path is
// resolved from its folder (the current folder when it names none).
SweepSpec read_spec_text(const std::string& text, const std::string& display_name, const std::vector<std::string>& overrides = {});

}  // namespace stancesweep::spec
