#pragma once
// HDF5 reports failures on a per-thread error stack and, by default, prints it
// to stderr. The store silences the printing and turns the stack into one
// readable sentence carried by h5::Error; store code adds the file name and
// rethrows it as an InputError.
#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace stancesweep::results::h5 {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Turns off HDF5's automatic error printing for the calling thread. The
// thread-safe HDF5 build keeps that setting per thread, so every public store
// entry point calls this; repeated calls are cheap.
void quiet_this_thread();

// The innermost HDF5 message (with the operating system's reason when HDF5
// recorded one), then clears the stack.
std::string take_error_stack();

[[noreturn]] void fail(std::string_view doing);

inline hid_t check_id(hid_t id, std::string_view doing) {
  if (id < 0) fail(doing);
  return id;
}

inline void check(herr_t status, std::string_view doing) {
  if (status < 0) fail(doing);
}

}  // namespace stancesweep::results::h5
