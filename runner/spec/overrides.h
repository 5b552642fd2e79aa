#pragma once
// --set section.key=VALUE overrides of a specification, applied to its TOML table
// before validation. VALUE is a TOML value (2.5, true, ["hill"], {start = 0, ...});
// text that does not parse as one and does not start like a structured value is a
// string, so `--set simulation.integrator=rk3` works unquoted. A value an override
// puts in the table carries "--set ..." as its source, so later errors about it
// name the override instead of a line of the file.
#include <toml++/toml.h>

#include <string>
#include <vector>

namespace stancesweep::spec {

void apply_overrides(toml::table& root, const std::vector<std::string>& overrides);

}  // namespace stancesweep::spec
