// Every byte of a result is checked: a byte flipped in the raw data of a real
// store (the tasks table, the levels table, a trajectory, the activations) is
// reported by `verify` and by the commands that read it, naming the dataset,
// with exit code 2 and no crash.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <optional>
#include <sstream>
#include <vector>
#include <fstream>

#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

std::string shell_quoted(const std::string& s) { return "'" + s + "'"; }

// The quick example with the dry physics: a store written by the real sweep.
const std::string& real_store() {
  static const std::string path = [] {
    std::string p = test::temp_dir("checksum-real") + "/quick.h5";
    test::CommandResult r = test::run_stancesweep("run " + shell_quoted(test::source_path("examples/quick.toml")) + " -o " + shell_quoted(p) +
                                                  " --dry-physics --threads 1");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return p;
  }();
  return path;
}

// A copy of the real store with one byte of a chunk of `dataset` flipped: the
// chunk numbered `chunk`, or with `row` given the one holding that row.
std::string with_flipped_byte(const std::string& name, const char* dataset, hsize_t chunk, std::optional<hsize_t> row = {}) {
  static int copies = 0;
  std::string path = test::temp_dir(name + std::to_string(++copies)) + "/damaged.h5";
  std::filesystem::copy_file(real_store(), path);
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(file, dataset, H5P_DEFAULT);
  haddr_t address = HADDR_UNDEF;
  hsize_t size = 0;
  unsigned mask = 0;
  hid_t space = H5Dget_space(d);
  if (row) {
    hid_t dcpl = H5Dget_create_plist(d);
    std::vector<hsize_t> chunk_dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    H5Pget_chunk(dcpl, static_cast<int>(chunk_dims.size()), chunk_dims.data());
    H5Pclose(dcpl);
    std::vector<hsize_t> coords(chunk_dims.size(), 0);
    coords[0] = *row / chunk_dims[0] * chunk_dims[0];
    EXPECT_GE(H5Dget_chunk_info_by_coord(d, coords.data(), &mask, &address, &size), 0) << dataset;
  } else {
    EXPECT_GE(H5Dget_chunk_info(d, space, chunk, nullptr, &mask, &address, &size), 0) << dataset;
  }
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(file);
  EXPECT_GT(size, 4u) << dataset;
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(address + size / 2));
  char byte = 0;
  f.get(byte);
  f.seekp(static_cast<std::streamoff>(address + size / 2));
  f.put(static_cast<char>(byte ^ 0x04));
  return path;
}

void expect_damage_named(const test::CommandResult& r, const std::string& dataset, const std::string& command) {
  EXPECT_EQ(r.exit_code, 2) << command << ": " << r.out << r.err;
  EXPECT_NE(r.err.find(dataset), std::string::npos) << command << ": " << r.err;
  EXPECT_NE(r.err.find("checksum"), std::string::npos) << command << ": " << r.err;
}

TEST(StoreChecksums, AnIntactStoreVerifies) {
  test::CommandResult r = test::run_stancesweep("verify " + shell_quoted(real_store()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("intact"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("every chunk's checksum matches"), std::string::npos) << r.out;
}

TEST(StoreChecksums, AFlippedByteInATableIsReportedByVerifyAndQuery) {
  for (const char* dataset : {"/tasks/time_to_fall", "/tasks/status", "/levels/objective", "/activations/activation"}) {
    std::string path = with_flipped_byte("checksum-table", dataset, 0);
    expect_damage_named(test::run_stancesweep("verify " + shell_quoted(path)), dataset, "verify");
    expect_damage_named(test::run_stancesweep("query " + shell_quoted(path) + " --table tasks"), dataset, "query");
  }
}

// status reads the summary, not the tables (verify reads everything).
TEST(StoreChecksums, AFlippedByteInTheSummaryIsReportedByVerifyAndStatus) {
  std::string path = with_flipped_byte("checksum-summary", "/study/summary", 0);
  expect_damage_named(test::run_stancesweep("verify " + shell_quoted(path)), "/study/summary", "verify");
  expect_damage_named(test::run_stancesweep("status " + shell_quoted(path)), "/study/summary", "status");
}

// Each task's first sample row and sample count in the samples table.
std::vector<std::pair<hsize_t, hsize_t>> sample_rows(const std::string& path) {
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  std::vector<std::int64_t> offsets(30), counts(30);
  for (auto [name, out] : {std::pair{"/trajectories/sample_offset", &offsets}, std::pair{"/trajectories/sample_count", &counts}}) {
    hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
    EXPECT_GE(H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out->data()), 0) << name;
    H5Dclose(d);
  }
  H5Fclose(file);
  std::vector<std::pair<hsize_t, hsize_t>> rows;
  for (std::size_t i = 0; i < offsets.size(); ++i) rows.emplace_back(offsets[i], counts[i]);
  return rows;
}

TEST(StoreChecksums, AFlippedByteInATrajectoryIsReportedByVerifyAndExport) {
  // Row 3 of the tasks table: hill-base at D = 0.1 m (rows are in plan order).
  // A chunk of the samples table holds samples of several tasks (in commit
  // order): verify names the committed tasks whose samples it holds; a task
  // with no sample in that chunk still exports.
  const std::vector<std::pair<hsize_t, hsize_t>> rows = sample_rows(real_store());
  const hsize_t damaged_chunk = rows[3].first / 256;
  auto in_damaged_chunk = [&](std::size_t task) {
    return rows[task].second > 0 && rows[task].first / 256 <= damaged_chunk && (rows[task].first + rows[task].second - 1) / 256 >= damaged_chunk;
  };
  std::size_t other = 0;
  while (other < rows.size() && (in_damaged_chunk(other) || rows[other].second == 0)) ++other;
  ASSERT_LT(other, rows.size()) << "every task has samples in the chunk of row 3";
  // Its natural key, from the tasks table (the CSV's line other + 1 after the header).
  test::CommandResult keys =
      test::run_stancesweep("query " + shell_quoted(real_store()) + " --table tasks --columns config_id,displacement --format csv");
  ASSERT_EQ(keys.exit_code, 0) << keys.err;
  std::istringstream lines(keys.out);
  std::string line;
  for (std::size_t i = 0; i <= other + 1; ++i) std::getline(lines, line);
  const std::string other_config = line.substr(0, line.find(',')), other_displacement = line.substr(line.find(',') + 1);
  for (const char* dataset : {"/trajectories/q", "/trajectories/time", "/trajectories/bos_vertices"}) {
    std::string path = with_flipped_byte("checksum-trajectory", dataset, 0, rows[3].first);
    test::CommandResult verify = test::run_stancesweep("verify " + shell_quoted(path));
    expect_damage_named(verify, dataset, "verify");
    EXPECT_NE(verify.err.find("(samples of task row"), std::string::npos) << verify.err;
    EXPECT_TRUE(verify.err.find(" 3,") != std::string::npos || verify.err.find(" 3 of 30") != std::string::npos) << verify.err;
    std::string out = std::filesystem::path(path).parent_path() / "motion.csv";
    expect_damage_named(
        test::run_stancesweep("export " + shell_quoted(path) + " --config hill-base --displacement 0.1 --format csv -o " + shell_quoted(out)),
        dataset, "export");
    EXPECT_FALSE(std::filesystem::exists(out)) << "a damaged trajectory was exported";
    // The damage is local: a task with no sample in the damaged chunk still reads.
    std::string intact_out = std::filesystem::path(path).parent_path() / "other.csv";
    test::CommandResult intact = test::run_stancesweep("export " + shell_quoted(path) + " --config " + other_config + " --displacement " +
                                                       other_displacement + " --format csv -o " + shell_quoted(intact_out));
    EXPECT_EQ(intact.exit_code, 0) << other_displacement << ": " << intact.err;
  }
}

}  // namespace
}  // namespace stancesweep::results
