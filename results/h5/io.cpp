#include "results/h5/io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>

#include "results/h5/error.h"
#include "results/table.h"

namespace stancesweep::results::h5 {

namespace {

std::string object_name(hid_t object) {
  char name[512] = {};
  if (H5Iget_name(object, name, sizeof name) <= 0) return "(unnamed object)";
  return name;
}

Handle dataset_space(hid_t dataset) { return own_dataspace(H5Dget_space(dataset), "reading the shape of " + object_name(dataset)); }

// No dimensions: a scalar.
Handle simple_space(const Dims& dims) {
  if (dims.empty()) return own_dataspace(H5Screate(H5S_SCALAR), "making a scalar dataspace");
  return own_dataspace(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "making a dataspace");
}

// Deflate level 4: within a few percent of level 9's size on trajectories at
// a fraction of its time.
constexpr unsigned kDeflateLevel = 4;

// A checksummed chunk is rewritten in place by a commit, and SIGKILL can cut a
// write between pages, which would leave a chunk failing its checksum with
// committed rows in it. So an uncompressed chunk, checksum included, fits one
// page, and the file places it on a page boundary (access_plist aligns
// allocations of at least kAlignmentThreshold bytes): rows of the first
// dimension per chunk are as many as fit, at least kAlignmentThreshold bytes,
// the dataset extendible in that dimension so a chunk may be taller than the
// dataset. A compressed chunk moves when rewritten, so it holds one row.
constexpr std::size_t kChunkPayloadBytes = kPageBytes - 4;

Dims chunk_shape(const Dims& dims, std::size_t element_bytes, Storage storage) {
  Dims chunk = dims;
  std::size_t row_bytes = std::max<std::size_t>(element_bytes, 1);
  for (std::size_t d = 1; d < dims.size(); ++d) row_bytes *= std::max<hsize_t>(dims[d], 1);
  chunk[0] = storage == Storage::Compressed ? 1 : std::max<std::size_t>(1, kChunkPayloadBytes / row_bytes);
  for (std::size_t d = 1; d < dims.size(); ++d) chunk[d] = std::max<hsize_t>(dims[d], 1);
  return chunk;
}

// Creation properties shared by every dataset: chunked with a Fletcher32
// checksum per chunk (so every read detects a damaged byte), space reserved
// and filled at creation, no modification times (they would make two runs of
// the same study differ, and updating them would be a metadata write). A
// chunk's checksummed size never changes, so rewriting it overwrites it in
// place; only compressed chunks move when rewritten. Scalars and datasets
// without elements cannot be chunked (the store writes neither any more).
// Filled by the caller: each chunk is allocated when it is first written
// (early allocation would leave unwritten chunks whose checksums a partial
// write would read and fail); a chunk never written reads as the fill value.
enum class Filling { AtCreation, ByCaller };
Handle dataset_creation_plist(hid_t file_type, const Dims& dims, const void* fill_value, Storage storage, Filling filling) {
  Handle dcpl = own_plist(H5Pcreate(H5P_DATASET_CREATE), "making dataset properties");
  if (dims.empty() || element_count(dims) == 0) {
    check(H5Pset_layout(dcpl.get(), H5D_CONTIGUOUS), "setting a contiguous layout");
  } else {
    Dims chunk = chunk_shape(dims, H5Tget_size(file_type), storage);
    check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "setting the chunk shape");
    if (storage == Storage::Compressed) {
      check(H5Pset_shuffle(dcpl.get()), "adding the shuffle filter");
      check(H5Pset_deflate(dcpl.get(), kDeflateLevel), "adding the deflate filter");
    }
    check(H5Pset_fletcher32(dcpl.get()), "adding the Fletcher32 checksum");
  }
  bool by_caller = filling == Filling::ByCaller && !dims.empty() && element_count(dims) > 0;
  check(H5Pset_alloc_time(dcpl.get(), by_caller ? H5D_ALLOC_TIME_INCR : H5D_ALLOC_TIME_EARLY), "setting the allocation time");
  check(H5Pset_fill_time(dcpl.get(), by_caller ? H5D_FILL_TIME_IFSET : H5D_FILL_TIME_ALLOC), "setting the fill time");
  if (fill_value) check(H5Pset_fill_value(dcpl.get(), file_type, fill_value), "setting the fill value");
  check(H5Pset_obj_track_times(dcpl.get(), 0), "turning off time tracking");
  return dcpl;
}

// Groups remember the order their members were created in, so h5py and
// h5dump list a table's columns in the documented order.
Handle group_plist() {
  Handle gcpl = own_plist(H5Pcreate(H5P_GROUP_CREATE), "making group properties");
  check(H5Pset_obj_track_times(gcpl.get(), 0), "turning off time tracking");
  check(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), "tracking creation order");
  return gcpl;
}

Handle file_type_of(hid_t dataset) { return own_datatype(H5Dget_type(dataset), "reading the type of " + object_name(dataset)); }

}  // namespace

Handle string_type(std::size_t bytes) {
  Handle type = own_datatype(H5Tcopy(H5T_C_S1), "making a string type");
  check(H5Tset_size(type.get(), std::max<std::size_t>(bytes, 1)), "sizing a string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "padding a string type");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "setting UTF-8 on a string type");
  return type;
}

Handle create_group(hid_t parent, const std::string& name) {
  Handle gcpl = group_plist();
  return own_group(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), "creating group " + name);
}

Handle open_group(hid_t parent, const std::string& name) {
  return own_group(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "opening group " + name);
}

bool has_object(hid_t parent, const std::string& name) {
  // H5Lexists fails on a missing intermediate group, so each level is tested.
  for (std::size_t end = name.find('/', 1);; end = name.find('/', end + 1)) {
    std::string prefix = name.substr(0, end);
    if (H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (end == std::string::npos) break;
  }
  htri_t resolves = H5Oexists_by_name(parent, name.c_str(), H5P_DEFAULT);  // a soft link may dangle
  H5Eclear2(H5E_DEFAULT);
  return resolves > 0;
}

namespace {

Handle make_dataset(hid_t parent, const std::string& name, hid_t file_type, const Dims& dims, const void* fill_value, Storage storage,
                    Filling filling) {
  Handle space = simple_space(dims);
  if (!dims.empty() && element_count(dims) > 0) {
    Dims max_dims = dims;
    max_dims[0] = H5S_UNLIMITED;  // lets a chunk be taller than the dataset (chunk_shape); the shape never changes
    space = own_dataspace(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()), "making a dataspace");
  }
  Handle dcpl = dataset_creation_plist(file_type, dims, fill_value, storage, filling);
  return own_dataset(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                     "creating dataset " + name);
}

}  // namespace

Handle create_dataset(hid_t parent, const std::string& name, hid_t file_type, const Dims& dims, const void* fill_value,
                      Storage storage) {
  return make_dataset(parent, name, file_type, dims, fill_value, storage, Filling::AtCreation);
}

Handle create_unfilled_dataset(hid_t parent, const std::string& name, hid_t file_type, const Dims& dims, const void* fill_value) {
  return make_dataset(parent, name, file_type, dims, fill_value, Storage::Checksummed, Filling::ByCaller);
}

Handle create_row_table(hid_t parent, const std::string& name, hid_t file_type, const Dims& per_row, hsize_t chunk_rows,
                        const void* fill_value) {
  Dims dims{0}, max_dims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (hsize_t d : per_row) {
    dims.push_back(d);
    max_dims.push_back(d == 0 ? H5S_UNLIMITED : d);  // a chunk cannot be wider than a fixed dimension of 0
    chunk.push_back(std::max<hsize_t>(d, 1));
  }
  Handle space = own_dataspace(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()), "making a dataspace");
  Handle dcpl = own_plist(H5Pcreate(H5P_DATASET_CREATE), "making dataset properties");
  check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "setting the chunk shape");
  check(H5Pset_shuffle(dcpl.get()), "adding the shuffle filter");
  check(H5Pset_deflate(dcpl.get(), kDeflateLevel), "adding the deflate filter");
  check(H5Pset_fletcher32(dcpl.get()), "adding the Fletcher32 checksum");
  check(H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_INCR), "setting the allocation time");
  check(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_IFSET), "setting the fill time");
  if (fill_value) check(H5Pset_fill_value(dcpl.get(), file_type, fill_value), "setting the fill value");
  check(H5Pset_obj_track_times(dcpl.get(), 0), "turning off time tracking");
  return own_dataset(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                     "creating dataset " + name);
}

void set_row_count(hid_t dataset, hsize_t rows) {
  Dims dims = dataset_dims(dataset);
  if (dims.empty()) fail("resizing the scalar " + object_name(dataset));
  if (dims[0] == rows) return;
  dims[0] = rows;
  check(H5Dset_extent(dataset, dims.data()), "resizing " + object_name(dataset));
}

Handle open_dataset(hid_t parent, const std::string& name) {
  return own_dataset(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "opening dataset " + name);
}

Dims dataset_dims(hid_t dataset) {
  Handle space = dataset_space(dataset);
  int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("reading the rank of " + object_name(dataset));
  Dims dims(static_cast<std::size_t>(rank));
  if (rank > 0) check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), "reading the shape of " + object_name(dataset));
  return dims;
}

H5T_class_t dataset_type_class(hid_t dataset) { return H5Tget_class(file_type_of(dataset).get()); }

bool dataset_is_variable_string(hid_t dataset) { return H5Tis_variable_str(file_type_of(dataset).get()) > 0; }

std::size_t dataset_type_size(hid_t dataset) { return H5Tget_size(file_type_of(dataset).get()); }

hsize_t dataset_storage_bytes(hid_t dataset) { return H5Dget_storage_size(dataset); }

StorageInfo storage_info(hid_t dataset) {
  Handle dcpl = own_plist(H5Dget_create_plist(dataset), "reading the storage properties of " + object_name(dataset));
  StorageInfo info;
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED) return info;
  int rank = H5Pget_chunk(dcpl.get(), 0, nullptr);
  if (rank <= 0) fail("reading the chunk shape of " + object_name(dataset));
  info.chunk.resize(static_cast<std::size_t>(rank));
  check(H5Pget_chunk(dcpl.get(), rank, info.chunk.data()), "reading the chunk shape of " + object_name(dataset));
  int filters = H5Pget_nfilters(dcpl.get());
  for (int i = 0; i < filters; ++i) {
    unsigned flags = 0;
    std::size_t values = 0;
    H5Z_filter_t id = H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags, &values, nullptr, 0, nullptr, nullptr);
    if (id == H5Z_FILTER_DEFLATE) info.compressed = true;
    if (id == H5Z_FILTER_FLETCHER32) info.checksummed = true;
  }
  return info;
}

hsize_t expected_storage_bytes(hid_t dataset, const StorageInfo& storage) {
  Dims dims = dataset_dims(dataset);
  hsize_t element_bytes = dataset_type_size(dataset);
  if (storage.chunk.empty() || storage.chunk.size() != dims.size()) return element_count(dims) * element_bytes;
  hsize_t chunks = 1;
  for (std::size_t d = 0; d < dims.size(); ++d) chunks *= storage.chunk[d] == 0 ? 0 : (dims[d] + storage.chunk[d] - 1) / storage.chunk[d];
  return chunks * (element_count(storage.chunk) * element_bytes + (storage.checksummed ? 4 : 0));
}

std::size_t element_count(const Dims& dims) {
  std::size_t n = 1;
  for (hsize_t d : dims) n *= static_cast<std::size_t>(d);
  return n;
}

void write_whole(hid_t dataset, hid_t memory_type, const void* data) {
  if (element_count(dataset_dims(dataset)) == 0) return;
  check(H5Dwrite(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + object_name(dataset));
}

void read_whole(hid_t dataset, hid_t memory_type, void* data) {
  if (element_count(dataset_dims(dataset)) == 0) return;
  check(H5Dread(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "reading " + object_name(dataset));
}

void write_rows(hid_t dataset, hid_t memory_type, std::span<const hsize_t> rows, const void* data) {
  if (rows.empty()) return;
  Handle file_space = dataset_space(dataset);
  check(H5Sselect_elements(file_space.get(), H5S_SELECT_SET, rows.size(), rows.data()), "selecting rows of " + object_name(dataset));
  Handle memory_space = simple_space({rows.size()});
  check(H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data), "writing " + object_name(dataset));
}

void write_range(hid_t dataset, hid_t memory_type, hsize_t first, hsize_t count, const void* data) {
  if (count == 0) return;
  Handle file_space = dataset_space(dataset);
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &first, nullptr, &count, nullptr), "selecting rows of " + object_name(dataset));
  Handle memory_space = simple_space({count});
  check(H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data), "writing " + object_name(dataset));
}

namespace {

// The file and memory dataspaces of the slab at `index` of the first dimension.
std::pair<Handle, Handle> slab_spaces(hid_t dataset, hsize_t index) {
  Dims dims = dataset_dims(dataset);
  Handle file_space = dataset_space(dataset);
  Dims start(dims.size(), 0);
  Dims count = dims;
  start[0] = index;
  count[0] = 1;
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "selecting a slab of " + object_name(dataset));
  return {std::move(file_space), simple_space(count)};
}

}  // namespace

void write_slab(hid_t dataset, hid_t memory_type, hsize_t index, const void* data) {
  auto [file_space, memory_space] = slab_spaces(dataset, index);
  if (H5Sget_select_npoints(file_space.get()) == 0) return;
  check(H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data), "writing " + object_name(dataset));
}

void read_slab(hid_t dataset, hid_t memory_type, hsize_t index, void* data) {
  auto [file_space, memory_space] = slab_spaces(dataset, index);
  if (H5Sget_select_npoints(file_space.get()) == 0) return;
  check(H5Dread(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data), "reading " + object_name(dataset));
}

namespace {

std::pair<Handle, Handle> row_block_spaces(hid_t dataset, hsize_t first, hsize_t count) {
  Dims dims = dataset_dims(dataset);
  if (dims.empty() || first + count > dims[0])
    fail(fmt::format("rows {} to {} of {}, which has {}", first, first + count, object_name(dataset), dims.empty() ? 0 : dims[0]));
  Handle file_space = dataset_space(dataset);
  Dims start(dims.size(), 0);
  Dims block = dims;
  start[0] = first;
  block[0] = count;
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr),
        "selecting rows of " + object_name(dataset));
  return {std::move(file_space), simple_space(block)};
}

}  // namespace

void write_row_block(hid_t dataset, hid_t memory_type, hsize_t first, hsize_t count, const void* data) {
  if (count == 0) return;
  auto [file_space, memory_space] = row_block_spaces(dataset, first, count);
  if (H5Sget_select_npoints(file_space.get()) == 0) return;
  check(H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data), "writing " + object_name(dataset));
}

void read_row_block(hid_t dataset, hid_t memory_type, hsize_t first, hsize_t count, void* data) {
  if (count == 0) return;
  auto [file_space, memory_space] = row_block_spaces(dataset, first, count);
  if (H5Sget_select_npoints(file_space.get()) == 0) return;
  check(H5Dread(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data), "reading " + object_name(dataset));
}

std::vector<char> pack_strings(std::span<const std::string> values, std::size_t width) {
  std::vector<char> packed(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::string cut = truncate_utf8(values[i], width);
    std::memcpy(packed.data() + i * width, cut.data(), cut.size());
  }
  return packed;
}

std::vector<std::string> unpack_strings(const std::vector<char>& packed, std::size_t width) {
  std::size_t count = width == 0 ? 0 : packed.size() / width;
  std::vector<std::string> values(count);
  for (std::size_t i = 0; i < count; ++i) {
    const char* start = packed.data() + i * width;
    values[i].assign(start, std::find(start, start + width, '\0'));
  }
  return values;
}

std::vector<std::string> read_strings(hid_t dataset) {
  std::size_t width = dataset_type_size(dataset);
  Handle memory_type = string_type(width);
  std::vector<char> packed(element_count(dataset_dims(dataset)) * width);
  read_whole(dataset, memory_type.get(), packed.data());
  return unpack_strings(packed, width);
}

void write_strings(hid_t dataset, std::span<const std::string> values) {
  std::size_t width = dataset_type_size(dataset);
  Handle memory_type = string_type(width);
  std::vector<char> packed = pack_strings(values, width);
  write_whole(dataset, memory_type.get(), packed.data());
}

void create_text_dataset(hid_t parent, const std::string& name, const std::string& text) {
  Handle type = string_type(text.size());
  Handle dataset = create_dataset(parent, name, type.get(), {1}, nullptr);
  std::string padded = text.empty() ? std::string(1, '\0') : text;
  check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()), "writing dataset " + name);
}

void write_text_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type = string_type(value.size());
  Handle space = own_dataspace(H5Screate(H5S_SCALAR), "making a scalar dataspace");
  Handle attribute = own_attribute(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                                   "creating attribute " + name);
  std::string padded = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attribute.get(), type.get(), padded.data()), "writing attribute " + name);
}

namespace {

std::optional<Handle> open_attribute(hid_t object, const std::string& name) {
  htri_t exists = H5Aexists(object, name.c_str());
  if (exists < 0) fail("looking for attribute " + name);
  if (exists == 0) return std::nullopt;
  return own_attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), "opening attribute " + name);
}

}  // namespace

std::optional<std::string> read_text_attribute(hid_t object, const std::string& name) {
  std::optional<Handle> attribute = open_attribute(object, name);
  if (!attribute) return std::nullopt;
  Handle type = own_datatype(H5Aget_type(attribute->get()), "reading the type of attribute " + name);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    throw Error(fmt::format("attribute {}: expected a fixed-length string", name));
  std::size_t width = H5Tget_size(type.get());
  Handle memory_type = string_type(width);
  std::vector<char> packed(width);
  check(H5Aread(attribute->get(), memory_type.get(), packed.data()), "reading attribute " + name);
  return unpack_strings(packed, width).at(0);
}

void write_int_attribute(hid_t object, const std::string& name, long long value) {
  Handle space = own_dataspace(H5Screate(H5S_SCALAR), "making a scalar dataspace");
  Handle attribute = own_attribute(H5Acreate2(object, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                                   "creating attribute " + name);
  check(H5Awrite(attribute.get(), H5T_NATIVE_LLONG, &value), "writing attribute " + name);
}

std::optional<long long> read_int_attribute(hid_t object, const std::string& name) {
  std::optional<Handle> attribute = open_attribute(object, name);
  if (!attribute) return std::nullopt;
  Handle type = own_datatype(H5Aget_type(attribute->get()), "reading the type of attribute " + name);
  if (H5Tget_class(type.get()) != H5T_INTEGER) throw Error(fmt::format("attribute {}: expected an integer", name));
  long long value = 0;
  check(H5Aread(attribute->get(), H5T_NATIVE_LLONG, &value), "reading attribute " + name);
  return value;
}

}  // namespace stancesweep::results::h5
