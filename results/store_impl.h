#pragma once
// What a Store holds, shared by store.cpp, store_commit.cpp and store_extend.cpp.
#include <functional>
#include <mutex>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "results/h5/error.h"
#include "results/store.h"
#include "results/store_contents.h"
#include "results/store_file.h"
#include "results/store_io.h"

namespace stancesweep::results {

struct Store::Impl {
  Impl(StoreFile f, StoreContents c) : file(std::move(f)), contents(std::move(c)) {}

  StoreFile file;
  StoreContents contents;
  mutable std::mutex mutex;
  // Set while a commit writes; still set after a failed one, whose partial
  // writes leave memory and file out of step, so later commits are refused.
  bool commit_in_progress = false;
};

// Runs `body` with HDF5 silenced on this thread and its errors reported as
// InputError naming the store.
template <typename Body>
decltype(auto) with_store_errors(const std::string& path, Body&& body) {
  h5::quiet_this_thread();
  try {
    return body();
  } catch (const h5::Error& e) {
    throw InputError({path, 0, {}}, e.what());
  }
}

// A writer killed between a commit's status and commit_count writes leaves a
// committed row with count 0 (it was committed once); one killed before the
// overall rows were rewritten leaves them stale. Opening for writing puts both
// right; read-only opens report them (Store::health_problems).
struct Repairs {
  std::vector<std::size_t> level_counts, task_counts, overall_rows;
  bool empty() const { return level_counts.empty() && task_counts.empty() && overall_rows.empty(); }
};
// Finds them, updating the overall rows of `contents` (not the file).
Repairs find_repairs(StoreContents& contents);
void repair(StoreFile& file, StoreContents& contents);
enum class Replace { No, Yes };
// Checks the folder has room for `needed_bytes`, builds a store file under a
// temporary name next to `path` with `fill`, fsyncs it and renames it onto
// `path` (replacing the old file only when told to), then fsyncs the folder;
// returns the new file's write lock. On failure the temporary file is removed
// and `path` is as it was.
WriteLock build_beside(const std::string& path, Replace replace, std::uint64_t needed_bytes,
                       const std::function<void(StoreFile&)>& fill);
void write_overall_rows(StoreFile& file, const StoreContents& contents, const std::vector<std::size_t>& rows);

}  // namespace stancesweep::results
