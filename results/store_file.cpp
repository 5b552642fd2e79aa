#include "results/store_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "results/durable_file.h"
#include "results/h5/error.h"
#include "results/h5/io.h"

namespace stancesweep::results {

namespace {

// No HDF5 file locking (the WriteLock replaces it, and h5py readers must be able
// to open a store during a sweep); no sieve buffer, so a write of some rows
// writes exactly those bytes and never rewrites neighbouring rows.
h5::Handle access_plist(bool for_creation) {
  h5::Handle fapl = h5::own_plist(H5Pcreate(H5P_FILE_ACCESS), "making file access properties");
  h5::check(H5Pset_file_locking(fapl.get(), 0, 1), "turning off HDF5 file locking");
  h5::check(H5Pset_sieve_buf_size(fapl.get(), 0), "turning off the sieve buffer");
  // Chunks and chunk-index nodes, rewritten in place by commits, each within
  // one page (h5/io.cpp, chunk_shape).
  h5::check(H5Pset_alignment(fapl.get(), h5::kAlignmentThreshold, h5::kPageBytes), "aligning allocations to pages");
  // The 1.8 file format: checksummed metadata, readable by every HDF5 since
  // 1.8, and no "file open for writing" flag that a killed writer would leave set.
  if (for_creation) h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "choosing the file format");
  return fapl;
}

}  // namespace

void require_regular_file(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) throw InputError({path, 0, {}}, "no such store (the file does not exist)");
  if (!S_ISREG(info.st_mode)) throw InputError({path, 0, {}}, "is not a file");
  if (info.st_size == 0) throw InputError({path, 0, {}}, "is empty, not a StanceSweep results store");
}

namespace {

h5::Handle open_hdf5(const std::string& path, unsigned flags) {
  require_regular_file(path);
  h5::quiet_this_thread();
  h5::Handle fapl = access_plist(false);
  htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError({path, 0, {}}, "is not an HDF5 file, so not a StanceSweep results store");
  }
  hid_t id = H5Fopen(path.c_str(), flags, fapl.get());
  if (id < 0) throw InputError({path, 0, {}}, "the HDF5 file is damaged or truncated: " + h5::take_error_stack());
  return h5::Handle(id, H5Fclose);
}

}  // namespace

StoreFile::StoreFile(std::string path, WriteLock lock, h5::Handle file)
    : path_(std::move(path)), lock_(std::move(lock)), file_(std::move(file)) {}

namespace {

// A commit writes new chunks (compressed trajectories; from format 4 also the
// first chunks of the tasks' result columns and excursions) past the end of
// the file, then HDF5 writes their chunk index and last the superblock, which
// records where the file ends. A writer killed between the two leaves an index
// pointing past that recorded end (at rows still pending, whose data is on
// disk). Moving the recorded end to the file's real size keeps a writer from
// allocating new chunks over them, and lets a reader read those rows (it
// reads whole columns); a file that ends where it says is left byte for byte
// unchanged. A read-only open moves it in memory only: the file is not written.
void adopt_unrecorded_tail(hid_t file, const std::string& path) {
  struct stat info {};
  haddr_t recorded_end = 0;
  if (::stat(path.c_str(), &info) != 0 || H5Fget_eoa(file, &recorded_end) < 0) h5::fail("reading where the file ends");
  if (static_cast<haddr_t>(info.st_size) > recorded_end)
    h5::check(H5Fincrement_filesize(file, 0), "adopting the file's unrecorded tail");
}

}  // namespace

StoreFile StoreFile::open_read_only(const std::string& path) {
  h5::Handle file = open_hdf5(path, H5F_ACC_RDONLY);
  adopt_unrecorded_tail(file.get(), path);
  return {path, WriteLock(), std::move(file)};
}

StoreFile StoreFile::open_writable(const std::string& path, WriteLock lock) {
  h5::Handle file = open_hdf5(path, H5F_ACC_RDWR);
  adopt_unrecorded_tail(file.get(), path);
  return {path, std::move(lock), std::move(file)};
}

StoreFile StoreFile::create(const std::string& path, WriteLock lock) {
  h5::quiet_this_thread();
  h5::Handle fapl = access_plist(true);
  h5::Handle fcpl = h5::own_plist(H5Pcreate(H5P_FILE_CREATE), "making file creation properties");
  h5::check(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), "tracking creation order");
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (id < 0) throw InputError({path, 0, {}}, "cannot create the HDF5 file: " + h5::take_error_stack());
  return {path, std::move(lock), h5::Handle(id, H5Fclose)};
}

hid_t StoreFile::dataset(const std::string& name) {
  auto it = datasets_.find(name);
  if (it == datasets_.end()) it = datasets_.emplace(name, h5::open_dataset(file_.get(), name)).first;
  return it->second.get();
}

namespace {

void write_column(hid_t dataset, const std::vector<hsize_t>& rows, const Column& column) {
  if (const auto* v = std::get_if<std::vector<double>>(&column.values)) {
    h5::write_rows(dataset, H5T_NATIVE_DOUBLE, rows, v->data());
  } else if (const auto* v = std::get_if<std::vector<std::int64_t>>(&column.values)) {
    h5::write_rows(dataset, H5T_NATIVE_INT64, rows, v->data());
  } else {
    std::size_t width = h5::dataset_type_size(dataset);
    h5::Handle memory_type = h5::string_type(width);
    std::vector<char> packed = h5::pack_strings(std::get<std::vector<std::string>>(column.values), width);
    h5::write_rows(dataset, memory_type.get(), rows, packed.data());
  }
}

}  // namespace

void StoreFile::write_rows(const std::string& group, std::span<const std::size_t> rows, const Table& values) {
  std::vector<hsize_t> offsets(rows.begin(), rows.end());
  for (const Column& column : values.columns()) {
    // Only an optional column can be missing (the others are checked when the
    // store opens): a store written before it existed does not get it.
    if (!h5::has_object(file_.get(), group + "/" + column.name)) continue;
    write_column(dataset(group + "/" + column.name), offsets, column);
  }
}

void StoreFile::sync() {
  h5::check(H5Fflush(file_.get(), H5F_SCOPE_LOCAL), "flushing the store");
  sync_descriptor(lock_.fd(), path_);
}

void StoreFile::reserve(std::uint64_t bytes) {
  if (bytes == 0) return;
  struct stat info {};
  haddr_t used_end = 0;
  if (::fstat(lock_.fd(), &info) != 0) throw InputError({path_, 0, {}}, fmt::format("cannot commit: {}", std::strerror(errno)));
  h5::check(H5Fget_eoa(file_.get(), &used_end), "reading where the file ends");
  // HDF5 allocates from its recorded end, so the file must reach that plus `bytes`.
  auto have = static_cast<std::uint64_t>(info.st_size);
  std::uint64_t need = used_end + bytes;
  if (need <= have) return;
  int error = ::posix_fallocate(lock_.fd(), static_cast<off_t>(have), static_cast<off_t>(need - have));
  if (error == 0) return;
  // Should this fail, the partial reservation lies past HDF5's end, which HDF5 trims on closing.
  [[maybe_unused]] int trimmed = ::ftruncate(lock_.fd(), static_cast<off_t>(have));
  throw InputError({path_, 0, {}}, fmt::format("cannot commit: {} while reserving {:.1f} MB for the batch's results "
                                               "(nothing of the batch was written)",
                                               std::strerror(error), static_cast<double>(bytes) / 1e6));
}

StoreFile::~StoreFile() {
  if (!file_) return;
  try {
    close();
  } catch (const std::exception&) {
    // A destructor cannot report; close() explicitly to see failures.
  }
}

WriteLock StoreFile::close() {
  datasets_.clear();
  // HDF5 trims the file to its recorded end only when it wrote past it itself,
  // so the unused rest of a commit's reservation is cut here.
  haddr_t used_end = 0;
  bool trim = writable() && H5Fflush(file_.get(), H5F_SCOPE_LOCAL) >= 0 && H5Fget_eoa(file_.get(), &used_end) >= 0;
  file_.close("closing the store");
  struct stat info {};
  if (trim && ::fstat(lock_.fd(), &info) == 0 && static_cast<haddr_t>(info.st_size) > used_end &&
      ::ftruncate(lock_.fd(), static_cast<off_t>(used_end)) != 0)
    throw InputError({path_, 0, {}}, fmt::format("cannot trim the store's unused space: {}", std::strerror(errno)));
  return std::move(lock_);
}

}  // namespace stancesweep::results
