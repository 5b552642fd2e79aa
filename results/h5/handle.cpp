#include "results/h5/handle.h"

#include "results/h5/error.h"

namespace stancesweep::results::h5 {

void Handle::close(std::string_view doing) {
  hid_t id = std::exchange(id_, H5I_INVALID_HID);
  if (id >= 0) check(closer_(id), doing);
}

void Handle::reset() {
  hid_t id = std::exchange(id_, H5I_INVALID_HID);
  if (id >= 0) {
    closer_(id);
    // A close failing here (e.g. inside stack unwinding) must not mask the
    // error that is being reported, so its stack is dropped.
    H5Eclear2(H5E_DEFAULT);
  }
}

Handle own_group(hid_t id, std::string_view doing) { return {check_id(id, doing), H5Gclose}; }
Handle own_dataset(hid_t id, std::string_view doing) { return {check_id(id, doing), H5Dclose}; }
Handle own_dataspace(hid_t id, std::string_view doing) { return {check_id(id, doing), H5Sclose}; }
Handle own_datatype(hid_t id, std::string_view doing) { return {check_id(id, doing), H5Tclose}; }
Handle own_attribute(hid_t id, std::string_view doing) { return {check_id(id, doing), H5Aclose}; }
Handle own_plist(hid_t id, std::string_view doing) { return {check_id(id, doing), H5Pclose}; }

}  // namespace stancesweep::results::h5
