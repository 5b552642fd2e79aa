#include "runner/cli/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace stancesweep::cli {

void setup_logging(const std::string& level) {
  auto logger = spdlog::stderr_color_mt("stancesweep");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

}  // namespace stancesweep::cli
