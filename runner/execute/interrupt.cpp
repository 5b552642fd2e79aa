#include "runner/execute/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <cstring>

namespace stancesweep::execute {

namespace {

// A lock-free atomic and a plain int set before the handlers are installed:
// all a signal handler may touch.
std::atomic<bool> g_interrupted{false};
int g_immediate_exit_code = 0;
struct sigaction g_previous_int, g_previous_term;

constexpr char kFirstSignalNote[] =
    "\nstancesweep: interrupted; committing finished work (interrupt again to stop at once)\n";

void on_signal(int) {
  if (g_interrupted.exchange(true)) _exit(g_immediate_exit_code);
  // write(2) is async-signal-safe; a failed note is no reason to do anything else.
  [[maybe_unused]] ssize_t ignored = write(STDERR_FILENO, kFirstSignalNote, sizeof kFirstSignalNote - 1);
}

}  // namespace

static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

std::atomic<bool>& interrupt_flag() { return g_interrupted; }

InterruptHandler::InterruptHandler(int immediate_exit_code) {
  g_immediate_exit_code = immediate_exit_code;
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = on_signal;
  // Restarted system calls: a signal must not fail a store write half-way with EINTR.
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

InterruptHandler::~InterruptHandler() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

}  // namespace stancesweep::execute
