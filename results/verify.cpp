#include "results/verify.h"

#include <fmt/format.h>

#include <exception>
#include <vector>

#include "core/common/input_error.h"
#include "results/h5/error.h"
#include "results/h5/io.h"
#include "results/layout.h"
#include "results/store.h"
#include "results/store_file.h"

namespace stancesweep::results {

namespace {

// Thrown inside the walk to stop at the first damaged object.
struct Damage {
  std::string object;
  std::string problem;
};

struct Walk {
  VerifyReport& report;
  hid_t root = -1;
};

// In a samples table (format 4) a damaged chunk holds samples of several
// tasks: "(samples of task rows 3, 4 of 30)" names the committed ones. Empty
// for any other dataset, or when the rows cannot be told.
std::string tasks_holding(const Walk& walk, const std::string& name, hsize_t first, hsize_t count) {
  const std::string group = std::string("/") + layout::kTrajectoriesGroup + "/";
  const std::string offsets_name = group + layout::kSampleOffset;
  if (!name.starts_with(group) || !h5::has_object(walk.root, offsets_name)) return {};
  for (const char* per_task : {layout::kSampleCount, layout::kSampleOffset, layout::kCoordinateNames, layout::kMuscleNames})
    if (name == group + per_task) return {};  // rows of these are task rows (or names)
  try {
    h5::Handle offsets_set = h5::open_dataset(walk.root, offsets_name);
    h5::Handle counts_set = h5::open_dataset(walk.root, group + layout::kSampleCount);
    h5::Handle status_set = h5::open_dataset(walk.root, "/tasks/status");
    const std::size_t tasks = h5::element_count(h5::dataset_dims(offsets_set.get()));
    if (h5::dataset_dims(offsets_set.get()) != h5::dataset_dims(counts_set.get())) return {};
    std::vector<std::int64_t> offsets(tasks), counts(tasks);
    h5::read_whole(offsets_set.get(), H5T_NATIVE_INT64, offsets.data());
    h5::read_whole(counts_set.get(), H5T_NATIVE_INT64, counts.data());
    std::vector<std::string> status = h5::read_strings(status_set.get());
    if (status.size() != tasks) return {};
    std::vector<std::string> rows;
    for (std::size_t row = 0; row < tasks; ++row) {
      if (status[row] == layout::kPending || counts[row] <= 0 || offsets[row] < 0) continue;
      const auto begin = static_cast<hsize_t>(offsets[row]), end = begin + static_cast<hsize_t>(counts[row]);
      if (begin < first + count && end > first) rows.push_back(std::to_string(row));
    }
    if (rows.empty()) return " (samples of no committed task)";
    return fmt::format(" (samples of task row{} {} of {})", rows.size() == 1 ? "" : "s", join(rows, ", "), tasks);
  } catch (const h5::Error&) {
    return {};
  }
}

void read_attributes(hid_t object, const std::string& object_name, Walk& walk) {
  H5O_info_t info{};
  if (H5Oget_info2(object, &info, H5O_INFO_NUM_ATTRS) < 0) throw Damage{object_name, "its header cannot be read: " + h5::take_error_stack()};
  for (hsize_t i = 0; i < info.num_attrs; ++i) {
    hid_t attribute = H5Aopen_by_idx(object, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, H5P_DEFAULT, H5P_DEFAULT);
    if (attribute < 0) attribute = H5Aopen_by_idx(object, ".", H5_INDEX_NAME, H5_ITER_INC, i, H5P_DEFAULT, H5P_DEFAULT);
    if (attribute < 0) throw Damage{object_name, fmt::format("attribute {} cannot be opened: {}", i, h5::take_error_stack())};
    h5::Handle owned(attribute, H5Aclose);
    h5::Handle type = h5::own_datatype(H5Aget_type(attribute), "reading an attribute's type");
    h5::Handle space = h5::own_dataspace(H5Aget_space(attribute), "reading an attribute's shape");
    hssize_t points = H5Sget_simple_extent_npoints(space.get());
    std::vector<char> buffer(static_cast<std::size_t>(std::max<hssize_t>(points, 1)) * H5Tget_size(type.get()));
    if (H5Aread(attribute, type.get(), buffer.data()) < 0)
      throw Damage{object_name, fmt::format("attribute {} cannot be read: {}", i, h5::take_error_stack())};
    ++walk.report.attributes;
  }
}

std::string rows_text(hsize_t first, hsize_t count, const h5::Dims& dims) {
  std::string which = count == 1 ? fmt::format("row {}", first) : fmt::format("rows {} to {}", first, first + count - 1);
  return fmt::format("{} of {}", which, dims.empty() ? 1 : dims[0]);
}

// Reads the dataset a chunk row at a time (a slab of the first dimension as
// tall as one chunk), in the file's own types, so memory stays bounded.
void read_dataset(hid_t dataset, const std::string& name, Walk& walk) {
  h5::Dims dims = h5::dataset_dims(dataset);
  h5::StorageInfo storage = h5::storage_info(dataset);
  std::size_t elements = h5::element_count(dims);
  if (elements > 0 && !storage.checksummed) ++walk.report.unchecksummed_datasets;
  ++walk.report.datasets;
  if (elements == 0) return;
  h5::Handle type = h5::own_datatype(H5Dget_type(dataset), "reading the type of " + name);
  std::size_t element_bytes = H5Tget_size(type.get());
  if (dims.empty()) {
    std::vector<char> buffer(element_bytes);
    if (H5Dread(dataset, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0) throw Damage{name, h5::take_error_stack()};
    walk.report.bytes += element_bytes;
    return;
  }
  hsize_t step = storage.chunk.empty() ? dims[0] : storage.chunk[0];
  h5::Dims count = dims;
  std::vector<char> buffer;
  for (hsize_t first = 0; first < dims[0]; first += step) {
    count[0] = std::min(step, dims[0] - first);
    h5::Dims start(dims.size(), 0);
    start[0] = first;
    h5::Handle file_space = h5::own_dataspace(H5Dget_space(dataset), "reading the shape of " + name);
    h5::check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), "selecting " + name);
    h5::Handle memory_space =
        h5::own_dataspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), "making a dataspace");
    buffer.resize(h5::element_count(count) * element_bytes);
    if (H5Dread(dataset, type.get(), memory_space.get(), file_space.get(), H5P_DEFAULT, buffer.data()) < 0)
    {
      std::string stack = h5::take_error_stack();
      throw Damage{name, fmt::format("{}{}: {}", rows_text(first, count[0], dims), tasks_holding(walk, name, first, count[0]), stack)};
    }
    walk.report.bytes += buffer.size();
  }
}

herr_t visit(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto& walk = *static_cast<Walk*>(data);
  std::string object = std::string(name) == "." ? "/" : "/" + std::string(name);
  hid_t id = H5Oopen(root, name, H5P_DEFAULT);
  if (id < 0) throw Damage{object, "cannot be opened: " + h5::take_error_stack()};
  h5::Handle owned(id, H5Oclose);
  read_attributes(id, object, walk);
  if (info->type == H5O_TYPE_DATASET) read_dataset(id, object, walk);
  return 0;
}

// HDF5 calls `visit` from C; an exception must not cross its frames, so the
// damage is carried out in `pending` and the walk stopped.
struct Visitor {
  Walk walk;
  std::exception_ptr failure;
};

herr_t visit_guarded(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto& v = *static_cast<Visitor*>(data);
  try {
    return visit(root, name, info, &v.walk);
  } catch (...) {
    v.failure = std::current_exception();
    return -1;
  }
}

}  // namespace

VerifyReport verify_store(const std::string& path) {
  h5::quiet_this_thread();
  VerifyReport report;
  StoreFile file = StoreFile::open_read_only(path);
  Visitor visitor{{report, file.root()}, nullptr};
  herr_t walked = H5Ovisit2(file.root(), H5_INDEX_CRT_ORDER, H5_ITER_INC, visit_guarded, &visitor, H5O_INFO_BASIC);
  try {
    if (visitor.failure) std::rethrow_exception(visitor.failure);
    if (walked < 0) throw Damage{"/", "the file's structure cannot be walked: " + h5::take_error_stack()};
  } catch (const Damage& d) {
    report.intact = false;
    report.damaged_object = d.object;
    report.problem = d.problem;
    return report;
  } catch (const h5::Error& e) {
    report.intact = false;
    report.damaged_object = "/";
    report.problem = e.what();
    return report;
  }
  file.close();
  // Every byte read back; now what every open checks (format, shapes, ids,
  // statuses), whose InputError names the file and the object.
  Store::open(path, Store::Access::ReadOnly).close();
  return report;
}

}  // namespace stancesweep::results
