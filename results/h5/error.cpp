#include "results/h5/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

namespace stancesweep::results::h5 {

// HDF5's exit handler closes every file still open. A file whose close failed
// (its flush hit a full disk or a file-size limit) is left half closed, and the
// handler then crashes on it after the error has been reported. Every store is
// closed explicitly, so the process goes without the handler. Registered before
// main, so before HDF5 initialises itself on its first call.
[[maybe_unused]] const bool g_without_exit_handler = H5dont_atexit() >= 0;

void quiet_this_thread() {
  thread_local bool quiet = false;
  if (quiet) return;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  quiet = true;
}

namespace {

herr_t collect_description(unsigned /*depth*/, const H5E_error2_t* entry, void* out) {
  auto* descriptions = static_cast<std::vector<std::string>*>(out);
  descriptions->emplace_back(entry->desc ? entry->desc : "");
  return 0;
}

// The POSIX driver words a failed read or write as "... errno = 28, error
// message = 'No space left on device', ..."; that reason is what a user needs.
std::string operating_system_reason(const std::string& description) {
  const std::string marker = "error message = '";
  auto start = description.find(marker);
  if (start == std::string::npos) return {};
  start += marker.size();
  auto end = description.find('\'', start);
  return description.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

// "file write failed: time = Wed Dec 16 20:25:14 2026\n, filename = ...": the
// clause before its details.
std::string first_clause(const std::string& description) {
  return description.substr(0, std::min(description.find(','), description.find(": time =")));
}

}  // namespace

std::string take_error_stack() {
  std::vector<std::string> descriptions;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_description, &descriptions);
  H5Eclear2(H5E_DEFAULT);
  if (descriptions.empty()) return "unknown HDF5 error";
  const std::string& innermost = descriptions.front();
  std::string reason = operating_system_reason(innermost);
  if (!reason.empty()) return fmt::format("{} (HDF5: {})", reason, first_clause(innermost));
  return fmt::format("HDF5: {}", innermost);
}

void fail(std::string_view doing) { throw Error(fmt::format("{}: {}", doing, take_error_stack())); }

}  // namespace stancesweep::results::h5
