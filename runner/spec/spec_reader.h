#pragma once
// Reads a sweep specification (TOML; every key in docs/specification.md, schema
// in schemas/sweep.schema.json) into a validated SweepSpec with every default
// filled in. Bad input is an InputError naming the file (or the --set override),
// the line, the dotted key and what was expected.
#include <cstddef>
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

// The specification at one combination of its axes: `choice` holds an index into
// each axis' values (SweepSpec::axes order). Its sections hold those values and
// its axes are empty; its provenance (source, overrides, effective TOML, SHA-256)
// stays the study's. A combination the sections reject (two swept keys that
// contradict each other) is an InputError.
SweepSpec spec_at(const SweepSpec& spec, const std::vector<std::size_t>& choice);

}  // namespace stancesweep::spec
