#pragma once
// Reads an OpenSim 4.0 (Version="40000" or later) .osim file into a Model.
// Every problem is an InputError naming the file, the line and the element.
#include <string>

#include "core/model/model.h"

namespace stancesweep::model {

// Oldest OpenSim document version we read (OpenSim 4.0).
inline constexpr int kMinimumOsimVersion = 40000;

Model read_osim_file(const std::string& path);

// Parses XML text; `display_name` stands for the file in messages.
Model read_osim_text(const std::string& xml, const std::string& display_name);

}  // namespace stancesweep::model
