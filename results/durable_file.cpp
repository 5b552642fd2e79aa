#include "results/durable_file.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "core/common/input_error.h"

namespace stancesweep::results {

namespace {

[[noreturn]] void fail_with_errno(const std::string& path, std::string_view doing, int error_number) {
  throw InputError({path, 0, {}}, fmt::format("{}: {}", doing, std::strerror(error_number)));
}

class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string sibling_temp_path(const std::string& path, std::string_view purpose) {
  static std::atomic<unsigned> counter{0};
  return fmt::format("{}.{}-{}-{}", path, purpose, ::getpid(), counter++);
}

int create_exclusive(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail_with_errno(path, "cannot create the file", errno);
  return fd;
}

void sync_descriptor(int fd, const std::string& path) {
  if (::fsync(fd) != 0) fail_with_errno(path, "cannot flush the file to disk", errno);
}

std::string parent_directory(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

void sync_parent_directory(const std::string& path) {
  std::string directory = parent_directory(path);
  Descriptor fd(::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) fail_with_errno(directory, "cannot open the folder to flush it", errno);
  sync_descriptor(fd.get(), directory);
}

void rename_without_replacing(const std::string& from, const std::string& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) != 0)
    fail_with_errno(to, fmt::format("cannot move {} into place", from), errno);
}

void rename_replacing(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) fail_with_errno(to, fmt::format("cannot move {} into place", from), errno);
}

std::uint64_t available_bytes(const std::string& directory) {
  struct statvfs info {};
  if (::statvfs(directory.c_str(), &info) != 0) fail_with_errno(directory, "cannot read the free space", errno);
  return static_cast<std::uint64_t>(info.f_bavail) * info.f_frsize;
}

}  // namespace stancesweep::results
