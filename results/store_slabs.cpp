// Trajectory slabs (one per task) and matrix rows (one per level): the
// datasets a commit writes a block at a time.
#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "core/common/input_error.h"
#include "results/store_io.h"

namespace stancesweep::results {

namespace {

std::size_t values_per_sample(const layout::TrajectoryField& field) {
  std::size_t n = 1;
  for (std::size_t d : field.per_sample) n *= d;
  return n;
}

std::string dataset_of(std::string_view field) { return fmt::format("{}/{}", layout::kTrajectoriesGroup, field); }

}  // namespace

void require_fitting_trajectory(const StoreContents& c, std::int64_t task_id, const simulate::Trajectory& t) {
  auto refuse = [task_id](const std::string& problem) {
    throw std::invalid_argument(fmt::format("task {}: trajectory {}", task_id, problem));
  };
  if (!c.keep_trajectories) {
    if (t.samples != 0) refuse("given, but this store keeps no trajectories");
    return;
  }
  const simulate::TrajectoryLayout& layout = c.trajectory_layout;
  if (t.samples > static_cast<std::size_t>(layout.max_samples))
    refuse(fmt::format("has {} samples, the store holds at most {}", t.samples, layout.max_samples));
  for (const layout::TrajectoryField& f : layout::trajectory_fields(layout))
    if ((t.*f.values).size() != t.samples * values_per_sample(f))
      refuse(fmt::format("{} holds {} values, expected {}", f.name, (t.*f.values).size(), t.samples * values_per_sample(f)));
  if (!layout.muscle_forces && !t.muscle_force_N.empty()) refuse("has muscle forces, but the store does not record them");
  if (t.bos_vertices.size() != t.samples)
    refuse(fmt::format("bos_vertices holds {} values, expected {}", t.bos_vertices.size(), t.samples));
  for (int v : t.bos_vertices)
    if (v < 0 || v > layout.max_bos_vertices) refuse(fmt::format("uses {} BOS vertices, at most {} fit", v, layout.max_bos_vertices));
}

namespace {

std::uint64_t chunk_aligned(std::uint64_t rows) {
  constexpr std::uint64_t k = layout::kSampleChunkRows;
  return (rows + k - 1) / k * k;
}

std::uint64_t values_per_row(const StoreContents& c) {
  std::uint64_t n = 0;
  for (const layout::TrajectoryField& f : layout::trajectory_fields(c.trajectory_layout)) n += values_per_sample(f);
  return n;
}

// Format 3 and before: a task's slot of every trajectory dataset, padded with NaN.
void write_slot(StoreFile& file, const StoreContents& c, std::size_t task_row, const simulate::Trajectory& t) {
  const auto max_samples = static_cast<std::size_t>(c.trajectory_layout.max_samples);
  std::vector<double> padded;
  for (const layout::TrajectoryField& f : layout::trajectory_fields(c.trajectory_layout)) {
    const std::vector<double>& values = t.*f.values;
    padded.assign(max_samples * values_per_sample(f), kNotANumber);
    std::copy(values.begin(), values.end(), padded.begin());
    h5::write_slab(file.dataset(dataset_of(f.name)), H5T_NATIVE_DOUBLE, task_row, padded.data());
  }
  std::vector<int> vertices(max_samples, 0);
  std::copy(t.bos_vertices.begin(), t.bos_vertices.end(), vertices.begin());
  h5::write_slab(file.dataset(dataset_of(layout::kBosVertices)), H5T_NATIVE_INT, task_row, vertices.data());
}

// The samples table's first free row: a chunk boundary past the samples of
// every committed task. Rows beyond it may hold what a writer killed in
// phase 1 left (only pending tasks point there); the next append overwrites
// their chunks whole and cuts the table to its own end.
std::uint64_t next_free_row(StoreFile& file, StoreContents& c) {
  if (c.next_sample_row) return *c.next_sample_row;
  const std::size_t tasks = c.tasks.rows();
  std::vector<std::int64_t> offsets(tasks), counts(tasks);
  h5::read_whole(file.dataset(dataset_of(layout::kSampleOffset)), H5T_NATIVE_INT64, offsets.data());
  h5::read_whole(file.dataset(dataset_of(layout::kSampleCount)), H5T_NATIVE_INT64, counts.data());
  std::uint64_t end = 0;
  for (std::size_t row = 0; row < tasks; ++row) {
    if (c.task_status(row) == RowStatus::Pending) continue;
    if (offsets[row] < 0 || counts[row] < 0)
      throw InputError({file.path(), 0, "/" + dataset_of(layout::kSampleOffset)},
                       fmt::format("row {} says samples from {}, {} of them: not a place in the samples table", row, offsets[row], counts[row]));
    end = std::max(end, static_cast<std::uint64_t>(offsets[row]) + static_cast<std::uint64_t>(counts[row]));
  }
  c.next_sample_row = chunk_aligned(end);
  return *c.next_sample_row;
}

// Format 4: the batch's samples appended task after task from the first free
// row, as whole chunks (the last one's rest NaN, 0 vertices), so no chunk
// holding another commit's samples is written and HDF5 never reads a chunk to
// merge a write into it.
void append_samples(StoreFile& file, StoreContents& c, std::span<const simulate::Trajectory* const> trajectories,
                    std::vector<std::int64_t>& offsets) {
  std::uint64_t first = next_free_row(file, c), rows = 0;
  for (const simulate::Trajectory* t : trajectories) {
    offsets.push_back(static_cast<std::int64_t>(first + rows));
    rows += t->samples;
  }
  if (rows == 0) return;
  const std::uint64_t written = chunk_aligned(rows);
  auto resize = [&](const std::string& name) {
    hid_t dataset = file.dataset(dataset_of(name));
    h5::set_row_count(dataset, first + written);
    return dataset;
  };
  std::vector<double> block;
  for (const layout::TrajectoryField& f : layout::trajectory_fields(c.trajectory_layout)) {
    const std::size_t width = values_per_sample(f);
    block.assign(written * width, kNotANumber);
    auto at = block.begin();
    for (const simulate::Trajectory* t : trajectories) at = std::copy((t->*f.values).begin(), (t->*f.values).end(), at);
    h5::write_row_block(resize(std::string(f.name)), H5T_NATIVE_DOUBLE, first, written, block.data());
  }
  std::vector<int> vertices(written, 0);
  auto at = vertices.begin();
  for (const simulate::Trajectory* t : trajectories) at = std::copy(t->bos_vertices.begin(), t->bos_vertices.end(), at);
  h5::write_row_block(resize(layout::kBosVertices), H5T_NATIVE_INT, first, written, vertices.data());
  c.next_sample_row = first + written;
}

}  // namespace

std::uint64_t trajectory_reserve_bytes(const StoreContents& c, std::size_t tasks, std::uint64_t samples) {
  if (!c.keep_trajectories || tasks == 0) return 0;
  constexpr std::uint64_t kChunkOverhead = 64;        // deflate's worst-case growth is far below this per chunk
  constexpr std::uint64_t kAllocatorSlack = 1 << 20;  // HDF5 allocates raw data in blocks
  const std::uint64_t fields = layout::trajectory_fields(c.trajectory_layout).size() + 1;
  if (c.trajectory_slots) {
    const auto slot = static_cast<std::uint64_t>(c.trajectory_layout.max_samples);
    return tasks * (slot * (4 + values_per_row(c) * 8 * 1001 / 1000) + fields * kChunkOverhead) + kAllocatorSlack;
  }
  // Whole chunks, each possibly placed on a page boundary (the file's alignment).
  const std::uint64_t rows = chunk_aligned(samples), chunks = rows / layout::kSampleChunkRows;
  return rows * (4 + values_per_row(c) * 8 * 1001 / 1000) + chunks * fields * (kChunkOverhead + h5::kPageBytes) + kAllocatorSlack;
}

void write_trajectories(StoreFile& file, StoreContents& c, std::span<const std::size_t> task_rows,
                        std::span<const simulate::Trajectory* const> trajectories) {
  if (!c.keep_trajectories || task_rows.empty()) return;
  Table written(layout::kTrajectoriesGroup);
  auto& counts = std::get<std::vector<std::int64_t>>(written.add_column(layout::kSampleCount, ColumnKind::Int64, task_rows.size()).values);
  for (std::size_t i = 0; i < task_rows.size(); ++i) counts[i] = static_cast<std::int64_t>(trajectories[i]->samples);
  if (c.trajectory_slots) {
    for (std::size_t i = 0; i < task_rows.size(); ++i) write_slot(file, c, task_rows[i], *trajectories[i]);
  } else {
    auto& offsets = std::get<std::vector<std::int64_t>>(written.add_column(layout::kSampleOffset, ColumnKind::Int64, 0).values);
    append_samples(file, c, trajectories, offsets);
  }
  file.write_rows(layout::kTrajectoriesGroup, task_rows, written);
}

simulate::Trajectory read_trajectory(StoreFile& file, const StoreContents& c, std::size_t task_row) {
  const auto max_samples = static_cast<std::size_t>(c.trajectory_layout.max_samples);
  std::int64_t samples = 0;
  h5::read_slab(file.dataset(dataset_of(layout::kSampleCount)), H5T_NATIVE_INT64, task_row, &samples);
  if (samples < 0 || static_cast<std::size_t>(samples) > max_samples)
    throw InputError({file.path(), 0, "/" + dataset_of(layout::kSampleCount)},
                     fmt::format("row {} says {} samples, the store holds at most {}", task_row, samples, max_samples));
  simulate::Trajectory t;
  if (c.trajectory_slots) {
    t.samples = static_cast<std::size_t>(samples);
    for (const layout::TrajectoryField& f : layout::trajectory_fields(c.trajectory_layout)) {
      std::vector<double>& values = t.*f.values;
      values.resize(max_samples * values_per_sample(f));
      h5::read_slab(file.dataset(dataset_of(f.name)), H5T_NATIVE_DOUBLE, task_row, values.data());
      values.resize(t.samples * values_per_sample(f));
    }
    t.bos_vertices.resize(max_samples);
    h5::read_slab(file.dataset(dataset_of(layout::kBosVertices)), H5T_NATIVE_INT, task_row, t.bos_vertices.data());
    t.bos_vertices.resize(t.samples);
    return t;
  }
  // A pending task has no samples, whatever a writer killed while writing them left in its row.
  if (c.task_status(task_row) == RowStatus::Pending) return t;
  std::int64_t offset = 0;
  h5::read_slab(file.dataset(dataset_of(layout::kSampleOffset)), H5T_NATIVE_INT64, task_row, &offset);
  // The committed rows lie within every sample dataset; a damaged offset may not.
  auto samples_of = [&](std::string_view name) {
    hid_t dataset = file.dataset(dataset_of(name));
    const hsize_t rows = h5::dataset_dims(dataset).at(0);
    if (offset < 0 || static_cast<std::uint64_t>(offset) + static_cast<std::uint64_t>(samples) > rows)
      throw InputError({file.path(), 0, "/" + dataset_of(layout::kSampleOffset)},
                       fmt::format("row {} says samples {} to {}, but {} has {} rows", task_row, offset, offset + samples,
                                   dataset_of(name), rows));
    return dataset;
  };
  t.samples = static_cast<std::size_t>(samples);
  for (const layout::TrajectoryField& f : layout::trajectory_fields(c.trajectory_layout)) {
    std::vector<double>& values = t.*f.values;
    values.resize(t.samples * values_per_sample(f));
    h5::read_row_block(samples_of(f.name), H5T_NATIVE_DOUBLE, static_cast<hsize_t>(offset), t.samples, values.data());
  }
  t.bos_vertices.resize(t.samples);
  h5::read_row_block(samples_of(layout::kBosVertices), H5T_NATIVE_INT, static_cast<hsize_t>(offset), t.samples, t.bos_vertices.data());
  return t;
}

}  // namespace stancesweep::results

namespace stancesweep::results {

void write_matrix_row(StoreFile& file, const std::string& dataset, std::size_t row, const std::vector<double>& values) {
  if (values.empty()) return;
  h5::write_slab(file.dataset(dataset), H5T_NATIVE_DOUBLE, row, values.data());
}

void write_updated(StoreFile& file, const std::string& utc) {
  h5::write_strings(file.dataset(fmt::format("{}/{}", layout::kStudyGroup, layout::kUpdated)), std::span(&utc, 1));
}

}  // namespace stancesweep::results
