#pragma once
#include <string>

namespace stancesweep::cli {
std::string stancesweep_version();
// Our version plus the Simbody, Ipopt, TBB and HDF5 versions we were built with.
std::string version_report();
}  // namespace stancesweep::cli
