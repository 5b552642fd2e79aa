#pragma once
// SIGINT and SIGTERM for a sweep: the first raises interrupt_flag(), which the
// executor and the physics poll, so the sweep stops cleanly (finished work is
// committed); a second ends the process at once with `immediate_exit_code`. The
// store stays consistent either way: a kill at any instant leaves it resumable.
#include <atomic>

namespace stancesweep::execute {

std::atomic<bool>& interrupt_flag();

// Installs the handlers for its lifetime; restores the previous ones after.
class InterruptHandler {
 public:
  explicit InterruptHandler(int immediate_exit_code);
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;
  ~InterruptHandler();
};

}  // namespace stancesweep::execute
