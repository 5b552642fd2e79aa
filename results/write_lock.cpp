#include "results/write_lock.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include <fmt/format.h>

#include "core/common/input_error.h"

namespace stancesweep::results {

namespace {

struct flock whole_file(short type) {
  struct flock lock {};
  lock.l_type = type;
  lock.l_whence = SEEK_SET;
  lock.l_start = 0;
  lock.l_len = 0;  // to the end of the file, however it grows
  return lock;
}

}  // namespace

WriteLock WriteLock::adopt(int fd, const std::string& path) {
  struct flock lock = whole_file(F_WRLCK);
  if (::fcntl(fd, F_OFD_SETLK, &lock) == 0) return WriteLock(fd);
  int error_number = errno;
  ::close(fd);
  if (error_number == EAGAIN || error_number == EACCES)
    throw InputError({path, 0, {}}, "another process is writing this store (a sweep still running?); "
                             "wait for it to finish or stop it, then try again");
  throw InputError({path, 0, {}}, fmt::format("cannot lock the store for writing: {}", std::strerror(error_number)));
}

WriteLock WriteLock::acquire(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) throw InputError({path, 0, {}}, fmt::format("cannot open the store for writing: {}", std::strerror(errno)));
  return adopt(fd, path);
}

WriteLock::WriteLock(WriteLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

WriteLock& WriteLock::operator=(WriteLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

WriteLock::~WriteLock() {
  if (fd_ >= 0) ::close(fd_);
}

bool has_active_writer(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct flock probe = whole_file(F_RDLCK);
  bool locked = ::fcntl(fd, F_OFD_GETLK, &probe) == 0 && probe.l_type != F_UNLCK;
  ::close(fd);
  return locked;
}

}  // namespace stancesweep::results
