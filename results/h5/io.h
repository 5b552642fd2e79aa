#pragma once
// The few HDF5 operations the store is built from. Every dataset but the row
// tables that grow (create_row_table) is created with its final size, chunked
// with a Fletcher32 checksum per chunk, allocated early and filled at
// allocation, so later writes of uncompressed datasets overwrite raw data in
// place (see schemas/results-layout.md).
#include <hdf5.h>

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "results/h5/handle.h"

namespace stancesweep::results::h5 {

using Dims = std::vector<hsize_t>;

// The page size whose writes SIGKILL cannot cut, and the allocation size from
// which the store's files place objects on page boundaries.
inline constexpr std::size_t kPageBytes = 4096;
inline constexpr std::size_t kAlignmentThreshold = 2048;

// Fixed-length, NUL-padded UTF-8 strings of `bytes` bytes (at least 1).
Handle string_type(std::size_t bytes);

Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool has_object(hid_t parent, const std::string& name);

// Checksummed chunks; Compressed adds shuffle + deflate (chunks then change
// size, so move, when rewritten).
enum class Storage { Checksummed, Compressed };
// Empty `dims` makes a scalar (which cannot be chunked, so has no checksum).
Handle create_dataset(hid_t parent, const std::string& name, hid_t file_type, const Dims& dims, const void* fill_value,
                      Storage storage = Storage::Checksummed);
// The same, uncompressed, but not filled: each chunk is allocated when it is
// first written (the caller writes in pieces it can report on, or leaves
// chunks to later commits), and a chunk never written reads as the fill value.
Handle create_unfilled_dataset(hid_t parent, const std::string& name, hid_t file_type, const Dims& dims, const void* fill_value);
Handle open_dataset(hid_t parent, const std::string& name);
// A table of rows that grows at its end (the trajectories' samples): `per_row`
// the shape of one row, `chunk_rows` rows per chunk, compressed (shuffle +
// deflate) and checksummed; it starts with no rows. Writers write whole chunks
// only, so HDF5 never reads a chunk back to merge a partial write into it.
Handle create_row_table(hid_t parent, const std::string& name, hid_t file_type, const Dims& per_row, hsize_t chunk_rows,
                        const void* fill_value);
// Sets the first dimension to `rows` (growing, or dropping chunks beyond it).
void set_row_count(hid_t dataset, hsize_t rows);

Dims dataset_dims(hid_t dataset);
H5T_class_t dataset_type_class(hid_t dataset);
bool dataset_is_variable_string(hid_t dataset);
std::size_t dataset_type_size(hid_t dataset);
hsize_t dataset_storage_bytes(hid_t dataset);
// How a dataset is stored: its chunk shape (empty when contiguous) and filters.
struct StorageInfo {
  Dims chunk;
  bool compressed = false;   // deflate
  bool checksummed = false;  // Fletcher32
};
StorageInfo storage_info(hid_t dataset);
// The raw bytes a dataset's storage must hold, unless compressed: its elements,
// or for a chunked dataset every chunk (edge chunks at full size) plus its checksum.
hsize_t expected_storage_bytes(hid_t dataset, const StorageInfo& storage);
std::size_t element_count(const Dims& dims);

void write_whole(hid_t dataset, hid_t memory_type, const void* data);
void read_whole(hid_t dataset, hid_t memory_type, void* data);
// 1-D datasets: one value per listed row, in the order given.
void write_rows(hid_t dataset, hid_t memory_type, std::span<const hsize_t> rows, const void* data);
// 1-D datasets: `count` values from row `first` on.
void write_range(hid_t dataset, hid_t memory_type, hsize_t first, hsize_t count, const void* data);
// N-D datasets: the whole slab at `index` of the first dimension.
void write_slab(hid_t dataset, hid_t memory_type, hsize_t index, const void* data);
void read_slab(hid_t dataset, hid_t memory_type, hsize_t index, void* data);
// N-D datasets: `count` whole rows of the first dimension from `first` on.
void write_row_block(hid_t dataset, hid_t memory_type, hsize_t first, hsize_t count, const void* data);
void read_row_block(hid_t dataset, hid_t memory_type, hsize_t first, hsize_t count, void* data);

std::vector<char> pack_strings(std::span<const std::string> values, std::size_t width);
std::vector<std::string> unpack_strings(const std::vector<char>& packed, std::size_t width);

// Fixed-length string datasets of any width (the width is read from the file).
std::vector<std::string> read_strings(hid_t dataset);
void write_strings(hid_t dataset, std::span<const std::string> values);
// A one-element dataset holding one text exactly as long as the text (stores
// of format version 1 hold such texts as scalars; read_strings reads both).
void create_text_dataset(hid_t parent, const std::string& name, const std::string& text);

void write_text_attribute(hid_t object, const std::string& name, const std::string& value);
std::optional<std::string> read_text_attribute(hid_t object, const std::string& name);
void write_int_attribute(hid_t object, const std::string& name, long long value);
std::optional<long long> read_int_attribute(hid_t object, const std::string& name);

}  // namespace stancesweep::results::h5
