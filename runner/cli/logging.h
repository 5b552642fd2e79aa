#pragma once
#include <string>

namespace stancesweep::cli {
// Levels: trace, debug, info, warn, error, critical, off. Logs go to stderr.
inline constexpr const char* kLogLevels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
void setup_logging(const std::string& level);
}  // namespace stancesweep::cli
