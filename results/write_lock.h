#pragma once
// One writer per store. An open-file-description record lock (fcntl
// F_OFD_SETLK) on the whole file: released by the kernel when the writer exits
// in any way (including kill -9), not released by closing other descriptors of
// the same file, and refused to a second writer even inside the same process.
// HDF5's own flock-based locking is turned off, so readers (h5py, status,
// query) can open the store while a sweep writes it.
#include <string>

namespace stancesweep::results {

class WriteLock {
 public:
  // Opens `path` read-write and locks it; InputError if another writer holds it
  // or the file cannot be opened for writing.
  static WriteLock acquire(const std::string& path);
  // Locks an already open descriptor (of a file this process just created) and
  // takes ownership of it.
  static WriteLock adopt(int fd, const std::string& path);

  WriteLock() = default;
  WriteLock(WriteLock&& other) noexcept;
  WriteLock& operator=(WriteLock&& other) noexcept;
  WriteLock(const WriteLock&) = delete;
  WriteLock& operator=(const WriteLock&) = delete;
  ~WriteLock();

  int fd() const { return fd_; }

 private:
  explicit WriteLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// True when some process holds the write lock on `path` now.
bool has_active_writer(const std::string& path);

}  // namespace stancesweep::results
