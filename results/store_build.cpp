// Building a store file beside its final name and moving it into place.
#include <sys/stat.h>

#include <cstdio>

#include "results/durable_file.h"
#include "results/store_impl.h"

namespace stancesweep::results {

namespace {

void require_space(const std::string& path, std::uint64_t needed_bytes) {
  std::string folder = parent_directory(path);
  std::uint64_t available = available_bytes(folder);
  if (needed_bytes > available)
    throw InputError({path, 0, {}}, fmt::format("not enough free space: the store needs about {:.1f} MB, {} has {:.1f} MB free",
                                         static_cast<double>(needed_bytes) / 1e6, folder, static_cast<double>(available) / 1e6));
}

// A replacement gets the old file's permissions, not those of a fresh file.
int create_beside(const std::string& temporary, const std::string& path, Replace replace) {
  int fd = create_exclusive(temporary);
  struct stat info {};
  if (replace == Replace::Yes && ::stat(path.c_str(), &info) == 0) ::fchmod(fd, info.st_mode & 07777);
  return fd;
}

}  // namespace

namespace {

// Removes the file at `path` when it goes out of scope, unless kept.
class RemoveUnlessKept {
 public:
  explicit RemoveUnlessKept(std::string path) : path_(std::move(path)) {}
  RemoveUnlessKept(const RemoveUnlessKept&) = delete;
  RemoveUnlessKept& operator=(const RemoveUnlessKept&) = delete;
  ~RemoveUnlessKept() {
    if (!kept_) std::remove(path_.c_str());
  }
  void keep() { kept_ = true; }

 private:
  std::string path_;
  bool kept_ = false;
};

}  // namespace

WriteLock build_beside(const std::string& path, Replace replace, std::uint64_t needed_bytes,
                       const std::function<void(StoreFile&)>& fill) {
  std::string temporary = sibling_temp_path(path, replace == Replace::Yes ? "extending" : "creating");
  const char* doing = replace == Replace::Yes ? "cannot extend the store" : "cannot create the store";
  try {
    require_space(path, needed_bytes);
    int fd = create_beside(temporary, path, replace);
    RemoveUnlessKept cleanup(temporary);
    StoreFile file = StoreFile::create(temporary, WriteLock::adopt(fd, temporary));
    fill(file);
    WriteLock lock = file.close();
    sync_descriptor(lock.fd(), temporary);
    if (replace == Replace::Yes) rename_replacing(temporary, path);
    else rename_without_replacing(temporary, path);
    cleanup.keep();
    sync_parent_directory(path);
    return lock;
  } catch (const InputError& e) {
    throw InputError({path, 0, {}}, fmt::format("{}: {}", doing, e.problem()));
  } catch (const h5::Error& e) {
    throw InputError({path, 0, {}}, fmt::format("{}: {}", doing, e.what()));
  }
}

}  // namespace stancesweep::results
