#pragma once
// Owning wrapper for an HDF5 identifier: closed exactly once, move-only.
#include <hdf5.h>

#include <string_view>
#include <utility>

namespace stancesweep::results::h5 {

class Handle {
 public:
  using Closer = herr_t (*)(hid_t);

  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }
  // Closes now; a failure is reported (closing a file flushes it).
  void close(std::string_view doing);
  void reset();

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// Each checks the identifier and throws h5::Error describing `doing` on failure.
Handle own_group(hid_t id, std::string_view doing);
Handle own_dataset(hid_t id, std::string_view doing);
Handle own_dataspace(hid_t id, std::string_view doing);
Handle own_datatype(hid_t id, std::string_view doing);
Handle own_attribute(hid_t id, std::string_view doing);
Handle own_plist(hid_t id, std::string_view doing);

}  // namespace stancesweep::results::h5
