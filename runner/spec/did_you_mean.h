#pragma once
// Suggestions for mistyped keys and names.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stancesweep::spec {

// The candidate closest to `typed` by edit distance, if it is close enough to be
// a plausible typo, or a candidate that is `typed` plus a suffix (a key written
// without its unit, such as "t_end" for "t_end_s").
std::optional<std::string> closest_match(std::string_view typed, const std::vector<std::string>& candidates);

}  // namespace stancesweep::spec
