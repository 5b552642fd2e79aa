#pragma once
// What the cluster tests compare: a store's tables and trajectories as text.
#include <string>

namespace stancesweep::test {

// Every table of the store as CSV, without the columns that differ between runs (wall times, commit counts).
std::string all_tables(const std::string& store_path);
// Every stored trajectory, bit for bit, as hexadecimal floats.
std::string all_trajectories(const std::string& store_path);

}  // namespace stancesweep::test
