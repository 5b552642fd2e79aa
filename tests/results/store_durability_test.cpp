// Commits touch raw data only, one writer at a time, and a writer killed with
// SIGKILL at any instant leaves every earlier batch intact and nothing
// half-committed counted as done.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/ptrace.h>
#include <sys/syscall.h>
#include <sys/user.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "core/common/input_error.h"
#include "results/layout.h"
#include "results/store.h"
#include "results/verify.h"
#include "results/write_lock.h"
#include "tests/results/store_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

using test::same_bits;

// [offset, offset + bytes) of every dataset's raw data in the file: the
// dataset itself when contiguous, each chunk when chunked; with the dataset's
// name and whether its chunks are compressed (those move when rewritten).
struct Extent {
  std::string dataset;
  bool compressed;
  haddr_t offset;
  hsize_t bytes;
  bool operator==(const Extent&) const = default;
};
using Extents = std::vector<Extent>;

bool is_compressed(hid_t dataset) {
  hid_t dcpl = H5Dget_create_plist(dataset);
  bool compressed = false;
  for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
    unsigned flags = 0;
    std::size_t values = 0;
    compressed |= H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &values, nullptr, 0, nullptr, nullptr) == H5Z_FILTER_DEFLATE;
  }
  H5Pclose(dcpl);
  return compressed;
}

herr_t add_extent(hid_t group, const char* name, const H5L_info_t*, void* out) {
  auto& extents = *static_cast<Extents*>(out);
  hid_t object = H5Oopen(group, name, H5P_DEFAULT);
  if (H5Iget_type(object) == H5I_DATASET) {
    bool compressed = is_compressed(object);
    haddr_t contiguous = H5Dget_offset(object);
    hsize_t bytes = H5Dget_storage_size(object);
    if (contiguous != HADDR_UNDEF) {
      if (bytes > 0) extents.push_back({name, false, contiguous, bytes});
    } else {
      hid_t space = H5Dget_space(object);
      hsize_t chunks = 0;
      H5Dget_num_chunks(object, space, &chunks);
      for (hsize_t i = 0; i < chunks; ++i) {
        haddr_t address = 0;
        hsize_t size = 0;
        unsigned mask = 0;
        H5Dget_chunk_info(object, space, i, nullptr, &mask, &address, &size);
        extents.push_back({name, compressed, address, size});
      }
      H5Sclose(space);
    }
  }
  H5Oclose(object);
  return 0;
}

Extents raw_data_extents(const std::string& path) {
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0);
  Extents extents;
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, add_extent, &extents);
  H5Fclose(file);
  return extents;
}

Extents uncompressed(const Extents& extents) {
  Extents kept;
  for (const Extent& e : extents)
    if (!e.compressed) kept.push_back(e);
  return kept;
}

// The bytes of `file` with every raw-data extent blanked: HDF5's metadata.
std::string metadata_bytes(std::string file, const Extents& extents) {
  for (const Extent& e : extents) std::memset(file.data() + e.offset, 0, e.bytes);
  return file;
}

// From format 4 a new store's task result columns and excursions hold no
// chunk: the first commit to write a row of a chunk allocates it.
bool allocated_by_commits(const std::string& dataset) {
  if (dataset.rfind("coordinate_excursions/excursion", 0) == 0) return true;
  if (dataset.rfind("tasks/", 0) != 0) return false;
  std::vector<std::string> results = layout::column_names(layout::tasks(), layout::ColumnRole::Result);
  return std::find(results.begin(), results.end(), dataset.substr(6)) != results.end();
}

// Every extent of `before` is in `after` unchanged; what `after` adds is a
// chunk of a dataset allocated by commits.
void expect_only_new_result_chunks(const Extents& before, const Extents& after) {
  for (const Extent& e : before)
    EXPECT_NE(std::find(after.begin(), after.end(), e), after.end()) << "the first commit moved a chunk of " << e.dataset;
  for (const Extent& e : after) {
    if (std::find(before.begin(), before.end(), e) == before.end()) {
      EXPECT_TRUE(allocated_by_commits(e.dataset)) << "the first commit allocated a chunk of " << e.dataset;
    }
  }
}

void commit_everything_and_one_task_again(const std::string& path, const StudyDefinition& study) {
  Store store = Store::open(path, Store::Access::ReadWrite);
  store.commit_levels(test::results_for_levels(study));
  store.commit_tasks(test::results_for_tasks(study));
  TaskResult again = test::result_for(study, study.tasks[2]);
  store.commit_tasks(std::span(&again, 1));
}

// Without trajectories every dataset is uncompressed: its checksummed chunks
// keep their size, so once a chunk exists a commit overwrites it in place and
// nothing else. The first commit to a task result chunk allocates it (a new
// chunk, and the chunk index that finds it) and moves nothing.
TEST(StoreDurability, CommitsChangeOnlyRawData) {
  test::StudyShape shape;
  shape.keep_trajectories = false;
  StudyDefinition study = test::make_study(shape);
  std::string path = test::temp_dir("raw-data-only") + "/study.h5";
  Store::create(path, study).close();
  std::string created = test::read_text(path);
  Extents at_creation = raw_data_extents(path);
  ASSERT_GT(at_creation.size(), 30u);
  for (const Extent& e : at_creation) EXPECT_FALSE(allocated_by_commits(e.dataset)) << e.dataset << " was written at creation";
  {
    Store store = Store::open(path, Store::Access::ReadWrite);
    store.close();
  }
  EXPECT_EQ(test::read_text(path), created) << "opening for writing and closing changed the file";
  commit_everything_and_one_task_again(path, study);
  std::string first = test::read_text(path);
  Extents extents = raw_data_extents(path);
  expect_only_new_result_chunks(at_creation, extents);
  ASSERT_GT(extents.size(), at_creation.size()) << "the result chunks were not written";
  commit_everything_and_one_task_again(path, study);
  std::string committed = test::read_text(path);
  ASSERT_EQ(committed.size(), first.size()) << "a commit changed the file's size";
  EXPECT_NE(committed, first);
  EXPECT_TRUE(raw_data_extents(path) == extents) << "a commit moved a chunk";
  EXPECT_TRUE(metadata_bytes(committed, extents) == metadata_bytes(first, extents)) << "a commit changed HDF5 metadata";
}

// Compressed trajectory chunks change size, so a commit writes them anew;
// every other chunk stays where it was.
TEST(StoreDurability, CommitsMoveOnlyTrajectoryChunks) {
  StudyDefinition study = test::make_study();
  std::string path = test::temp_dir("raw-data-trajectories") + "/study.h5";
  Store::create(path, study).close();
  std::string created = test::read_text(path);
  Extents before = raw_data_extents(path);
  {
    Store store = Store::open(path, Store::Access::ReadWrite);
    store.close();
  }
  EXPECT_EQ(test::read_text(path), created) << "opening for writing and closing changed the file";
  commit_everything_and_one_task_again(path, study);
  Extents first = raw_data_extents(path);
  Extents first_uncompressed = uncompressed(first);
  expect_only_new_result_chunks(uncompressed(before), first_uncompressed);
  commit_everything_and_one_task_again(path, study);
  Extents after = raw_data_extents(path);
  EXPECT_FALSE(first == before) << "the trajectories were not written";
  EXPECT_TRUE(uncompressed(after) == first_uncompressed) << "a commit moved an uncompressed chunk";
}

TEST(StoreDurability, ASecondWriterInTheSameProcessIsRefused) {
  StudyDefinition study = test::make_study();
  std::string path = test::temp_dir("second-writer-same-process") + "/study.h5";
  Store writer = Store::create(path, study);
  try {
    Store::open(path, Store::Access::ReadWrite);
    FAIL() << "two writers";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another process is writing this store"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_TRUE(has_active_writer(path));
  writer.close();
  EXPECT_FALSE(has_active_writer(path));
  EXPECT_NO_THROW(Store::open(path, Store::Access::ReadWrite));
}

// Runs `body` in a child process; its exit status is 0 when body returns true.
template <typename Body>
pid_t fork_child(Body body) {
  pid_t pid = ::fork();
  if (pid == 0) {
    bool ok = false;
    try {
      ok = body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
    }
    std::_Exit(ok ? 0 : 1);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(StoreDurability, AWriterInAnotherProcessIsRefusedButReadersAreNot) {
  StudyDefinition study = test::make_study();
  std::string path = test::temp_dir("second-writer") + "/study.h5";
  Store::create(path, study).close();
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  pid_t child = fork_child([&] {
    Store writer = Store::open(path, Store::Access::ReadWrite);
    char byte = 'r';
    if (::write(ready[1], &byte, 1) != 1) return false;
    ::pause();  // holds the store until killed
    return true;
  });
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  EXPECT_THROW(Store::open(path, Store::Access::ReadWrite), InputError);
  EXPECT_TRUE(has_active_writer(path));
  EXPECT_EQ(Store::open(path, Store::Access::ReadOnly).task_counts().total, study.tasks.size());
  ::kill(child, SIGKILL);
  wait_for(child);
  EXPECT_FALSE(has_active_writer(path)) << "the kernel releases the lock of a killed writer";
  EXPECT_NO_THROW(Store::open(path, Store::Access::ReadWrite));
  ::close(ready[0]);
  ::close(ready[1]);
}

// ---- The kill test ----

// Every knee target of the method's protocol: 17 levels, 34 configurations,
// 21 displacements, 714 tasks.
StudyDefinition protocol_study() {
  test::StudyShape shape;
  shape.knee_targets_Nm_per_rad.clear();
  for (int k = 150; k <= 900; k += 50) shape.knee_targets_Nm_per_rad.push_back(k);
  shape.displacements_m.clear();
  for (int i = -10; i <= 10; ++i) shape.displacements_m.push_back(0.05 * i);
  return test::make_study(shape);
}

constexpr std::size_t kBatch = 7;

// The child's side: commit what is pending, batch by batch, and after each
// commit returns report the batch's ids on the pipe (one atomic write each).
bool commit_pending(const std::string& path, const StudyDefinition& study, int report_fd) {
  Store store = Store::open(path, Store::Access::ReadWrite);
  std::vector<LevelResult> levels;
  for (const LevelDefinition& l : study.levels)
    if (store.level(l.level_id).state.status == RowStatus::Pending) levels.push_back(test::result_for(study, l));
  store.commit_levels(levels);
  std::vector<TaskResult> pending;
  for (const TaskDefinition& t : study.tasks)
    if (store.task(t.task_id).state.status == RowStatus::Pending) pending.push_back(test::result_for(study, t));
  for (std::size_t start = 0; start < pending.size(); start += kBatch) {
    std::size_t n = std::min(kBatch, pending.size() - start);
    store.commit_tasks(std::span(pending).subspan(start, n));
    std::int64_t record[kBatch + 1] = {static_cast<std::int64_t>(n)};
    for (std::size_t i = 0; i < n; ++i) record[i + 1] = pending[start + i].task_id;
    if (::write(report_fd, record, sizeof record) != static_cast<ssize_t>(sizeof record)) return false;
  }
  return true;
}

std::set<std::int64_t> read_reports(int fd) {
  std::set<std::int64_t> ids;
  std::int64_t record[kBatch + 1];
  while (::read(fd, record, sizeof record) == static_cast<ssize_t>(sizeof record))
    for (std::int64_t i = 0; i < record[0]; ++i) ids.insert(record[i + 1]);
  return ids;
}

struct KillHistory {
  std::set<std::int64_t> reported;   // commits that returned before a kill
  std::set<std::int64_t> seen_done;  // done or failed at an earlier check
  std::size_t reported_commits = 0;  // newly committed tasks the child had reported
  std::size_t in_flight_commits = 0; // newly committed tasks of the batch a kill interrupted
};

// `status` may answer from the summary only when it tells what the tables
// say and nothing is left to put right.
void check_status(const std::string& path, const Store& store, const std::string& when) {
  StoreStatus status = Store::status(path);
  const StageCounts levels = store.level_counts(), tasks = store.task_counts();
  EXPECT_EQ(status.levels.done, levels.done) << when;
  EXPECT_EQ(status.levels.failed, levels.failed) << when;
  EXPECT_EQ(status.tasks.done, tasks.done) << when;
  EXPECT_EQ(status.tasks.failed, tasks.failed) << when;
  EXPECT_EQ(status.tasks.pending, tasks.pending) << when;
  if (status.from_summary) {
    EXPECT_TRUE(store.health_problems().empty()) << when << ": the summary is current but the store needs repairs";
  } else {
    EXPECT_EQ(status.problems, store.health_problems()) << when;
  }
}

// What must hold after any kill.
void check_after_kill(const std::string& path, const StudyDefinition& study, KillHistory& history) {
  Store store = Store::open(path, Store::Access::ReadOnly);  // must open: the metadata cannot be damaged
  check_status(path, store, "after a kill");
  for (const TaskDefinition& t : study.tasks) {
    TaskRecord r = store.task(t.task_id);
    bool was_reported = history.reported.count(t.task_id) > 0;
    if (r.state.status == RowStatus::Pending) {
      EXPECT_FALSE(was_reported) << "task " << t.task_id << " was committed before a kill but is pending";
      EXPECT_EQ(r.state.commit_count, 0) << t.task_id;
      continue;
    }
    TaskResult want = test::result_for(study, t);
    EXPECT_EQ(r.state.status, want.ok ? RowStatus::Done : RowStatus::Failed) << t.task_id;
    EXPECT_TRUE(same_bits(r.result.stability_index, want.stability_index)) << "half-committed task counted as done: " << t.task_id;
    EXPECT_TRUE(same_bits(r.result.time_to_fall_s, want.time_to_fall_s)) << t.task_id;
    EXPECT_EQ(r.result.integrator_steps, want.integrator_steps) << t.task_id;
    simulate::Trajectory trajectory = store.trajectory(t.task_id);
    EXPECT_TRUE(same_bits(trajectory.q, want.trajectory.q) && trajectory.bos_vertices == want.trajectory.bos_vertices) << t.task_id;
    // A kill may fall between a batch's status and commit_count writes (the
    // count stays 0 until the next writer sets it to 1), never after a report.
    EXPECT_LE(r.state.commit_count, 1) << "task " << t.task_id << " was committed twice";
    if (was_reported) {
      EXPECT_EQ(r.state.commit_count, 1) << t.task_id;
    }
    if (history.seen_done.insert(t.task_id).second) (was_reported ? history.reported_commits : history.in_flight_commits)++;
  }
}

// How long a child takes to commit the whole study from scratch, so the kills
// can be spread over a whole run whatever the machine's speed.
std::chrono::microseconds uninterrupted_run(const StudyDefinition& study) {
  std::string path = test::temp_dir("sigkill-timing") + "/study.h5";
  Store::create(path, study).close();
  auto start = std::chrono::steady_clock::now();
  pid_t child = fork_child([&] { return commit_pending(path, study, ::open("/dev/null", O_WRONLY)); });
  EXPECT_EQ(wait_for(child), 0);
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start);
}

TEST(StoreDurability, SurvivesSigkillAtRandomInstants) {
  StudyDefinition study = protocol_study();
  std::chrono::microseconds run = uninterrupted_run(study);
  std::string path = test::temp_dir("sigkill") + "/study.h5";
  Store::create(path, study).close();
  std::mt19937 random(20240501);
  // Up to a third of a full run: 25 kills then cover the study several times
  // over while most of it is still pending when each child starts.
  std::uniform_int_distribution<long> delay_us(0, run.count() / 3);
  KillHistory history;
  constexpr int kKills = 25;
  for (int round = 0; round < kKills; ++round) {
    int report[2];
    ASSERT_EQ(::pipe(report), 0);
    pid_t child = fork_child([&] { return commit_pending(path, study, report[1]); });
    ::close(report[1]);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(random)));
    ::kill(child, SIGKILL);
    wait_for(child);
    history.reported.merge(read_reports(report[0]));
    ::close(report[0]);
    check_after_kill(path, study, history);
    if (HasFailure()) FAIL() << "after kill " << round;
  }
  std::printf("uninterrupted run %.1f ms; %d kills; %zu tasks committed and reported before a kill, %zu committed by a batch "
              "the kill interrupted\n",
              static_cast<double>(run.count()) / 1e3, kKills, history.reported_commits, history.in_flight_commits);
  EXPECT_GT(history.reported_commits, 0u);

  pid_t last = fork_child([&] { return commit_pending(path, study, ::open("/dev/null", O_WRONLY)); });
  EXPECT_EQ(wait_for(last), 0);
  Store store = Store::open(path, Store::Access::ReadWrite);  // a writer open puts commit counts right
  EXPECT_EQ(store.task_counts().pending, 0u);
  EXPECT_EQ(store.level_counts().pending, 0u);
  for (const TaskRecord& r : store.tasks()) EXPECT_EQ(r.state.commit_count, 1) << "task " << r.definition.task_id << " ran twice";
  EXPECT_TRUE(store.health_problems().empty());
}

// ---- Killed before each write ----
//
// Random kills mostly land in fsync, where nothing can tear. Here a traced
// child is stopped at the entry of each of its pwrite calls in turn (the
// store's only way of changing the file) and killed there, so every state a
// kill can leave between two writes is checked.

#if defined(__x86_64__)

struct KillPoint {
  bool reached = false;  // the child was killed before write `index`
  int writes = 0;        // pwrite calls seen
};

// Runs `body` in a traced child and kills it on entry to pwrite number
// `kill_before` (0-based); a negative value lets it run to the end.
template <typename Body>
KillPoint run_until_write(int kill_before, Body body) {
  pid_t child = ::fork();
  if (child == 0) {
    ::ptrace(PTRACE_TRACEME, 0, nullptr, nullptr);
    ::raise(SIGSTOP);
    std::_Exit(body() ? 0 : 1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ::ptrace(PTRACE_SETOPTIONS, child, nullptr, PTRACE_O_TRACESYSGOOD | PTRACE_O_EXITKILL);
  KillPoint point;
  bool at_entry = true;  // syscall stops alternate: entry, exit
  while (::ptrace(PTRACE_SYSCALL, child, nullptr, nullptr) == 0 && ::waitpid(child, &status, 0) == child && WIFSTOPPED(status)) {
    if (WSTOPSIG(status) != (SIGTRAP | 0x80)) continue;
    user_regs_struct regs{};
    ::ptrace(PTRACE_GETREGS, child, nullptr, &regs);
    if (at_entry && regs.orig_rax == SYS_pwrite64 && point.writes++ == kill_before) {
      point.reached = true;
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      return point;
    }
    at_entry = !at_entry;
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the traced child failed";
  return point;
}

bool ptrace_allowed() {
  pid_t child = ::fork();
  if (child == 0) std::_Exit(::ptrace(PTRACE_TRACEME, 0, nullptr, nullptr) == 0 ? 0 : 1);
  return WEXITSTATUS(wait_for(child)) == 0;
}

// Batch A (tasks 6, 8, 10, 12) and batch B (7, 9, 11, 13) are interleaved, so
// their statuses take one write per task; then batch C recommits tasks 0-1.
const std::vector<std::vector<std::size_t>> kKillBatches{{6, 8, 10, 12}, {7, 9, 11, 13}, {0, 1}};

bool commit_three_batches(const std::string& path, const StudyDefinition& study) {
  Store store = Store::open(path, Store::Access::ReadWrite);
  for (const std::vector<std::size_t>& batch : kKillBatches) {
    std::vector<TaskResult> results;
    for (std::size_t i : batch) results.push_back(test::result_for(study, study.tasks[i]));
    store.commit_tasks(results);
  }
  return true;
}

// What tasks 0-5 hold before the child runs: failed, with other numbers.
TaskResult earlier_result(const StudyDefinition& study, std::size_t i) {
  TaskResult r = test::result_for(study, study.tasks[i]);
  r.ok = false;
  r.stability_index = -1.0;
  for (double& q : r.trajectory.q) q += 1.0;
  return r;
}

struct Observed {
  bool partial_batch = false;  // some but not all tasks of a batch done
  bool recommit_pending = false;
};

void check_after_write_kill(const std::string& path, const StudyDefinition& study, int write, Observed& seen) {
  Store store = Store::open(path, Store::Access::ReadOnly);
  check_status(path, store, "kill before write " + std::to_string(write));
  std::size_t done_in_a = 0;
  for (std::size_t i = 0; i < 14; ++i) {
    const TaskDefinition& t = study.tasks[i];
    TaskRecord r = store.task(t.task_id);
    if (r.state.status == RowStatus::Pending) {
      EXPECT_TRUE(i < 2 || i >= 6) << "kill before write " << write << ": task " << i << " was committed earlier";
      seen.recommit_pending |= i < 2;
      continue;
    }
    done_in_a += i >= 6 && i % 2 == 0;
    bool earlier = i < 6 && r.state.status == RowStatus::Failed;
    TaskResult want = earlier ? earlier_result(study, i) : test::result_for(study, t);
    EXPECT_EQ(r.state.status, want.ok ? RowStatus::Done : RowStatus::Failed) << "kill before write " << write << ": task " << i;
    EXPECT_TRUE(same_bits(r.result.stability_index, want.stability_index))
        << "kill before write " << write << ": task " << i << " counts as committed with results it was not committed with";
    simulate::Trajectory trajectory = store.trajectory(t.task_id);
    EXPECT_TRUE(same_bits(trajectory.q, want.trajectory.q) && same_bits(trajectory.cop_m, want.trajectory.cop_m))
        << "kill before write " << write << ": task " << i << " has a half-written trajectory";
  }
  seen.partial_batch |= done_in_a > 0 && done_in_a < 4;
}

// Resuming after the kill: the tasks still pending are committed, and every
// trajectory then reads back as committed (whatever the killed writer appended
// to the samples table is written over or left unused), the file intact.
void resume_after_write_kill(const std::string& path, const StudyDefinition& study, int write) {
  {
    Store store = Store::open(path, Store::Access::ReadWrite);
    std::vector<TaskResult> rest;
    for (std::size_t i = 0; i < 14; ++i)
      if (store.task(study.tasks[i].task_id).state.status == RowStatus::Pending) rest.push_back(test::result_for(study, study.tasks[i]));
    store.commit_tasks(rest);
  }
  Store store = Store::open(path, Store::Access::ReadOnly);
  for (std::size_t i = 0; i < 14; ++i) {
    TaskRecord r = store.task(study.tasks[i].task_id);
    ASSERT_NE(r.state.status, RowStatus::Pending) << "resumed after a kill before write " << write << ": task " << i;
    TaskResult want = i < 6 && r.state.status == RowStatus::Failed ? earlier_result(study, i) : test::result_for(study, study.tasks[i]);
    simulate::Trajectory trajectory = store.trajectory(study.tasks[i].task_id);
    EXPECT_TRUE(trajectory.samples == want.trajectory.samples && same_bits(trajectory.q, want.trajectory.q) &&
                same_bits(trajectory.time_s, want.trajectory.time_s) && trajectory.bos_vertices == want.trajectory.bos_vertices)
        << "resumed after a kill before write " << write << ": task " << i;
  }
  VerifyReport report = verify_store(path);
  EXPECT_TRUE(report.intact) << "resumed after a kill before write " << write << ": " << report.damaged_object << ": " << report.problem;
}

TEST(StoreDurability, KilledBeforeEachWriteOfACommitNothingHalfCommittedCounts) {
  if (!ptrace_allowed()) GTEST_SKIP() << "ptrace is not permitted here";
  StudyDefinition study = test::make_study();
  std::string path = test::temp_dir("kill-before-each-write") + "/study.h5";
  {
    Store store = Store::create(path, study);
    std::vector<TaskResult> first;
    for (std::size_t i = 0; i < 6; ++i) first.push_back(earlier_result(study, i));
    store.commit_tasks(first);
  }
  const std::string pristine = test::read_text(path);
  KillPoint full = run_until_write(-1, [&] { return commit_three_batches(path, study); });
  ASSERT_GT(full.writes, 20) << "the commits should need many writes";
  Observed seen;
  for (int write = 0; write < full.writes; ++write) {
    test::write_text(path, pristine);
    KillPoint point = run_until_write(write, [&] { return commit_three_batches(path, study); });
    ASSERT_TRUE(point.reached) << write;
    check_after_write_kill(path, study, write, seen);
    resume_after_write_kill(path, study, write);
    if (HasFailure()) FAIL() << "after a kill before write " << write << " of " << full.writes;
  }
  std::printf("killed before each of %d writes\n", full.writes);
  // The batch's rows share one checksummed chunk of the status column, which
  // HDF5 writes in one pwrite: a kill leaves all of the batch done or none.
  EXPECT_FALSE(seen.partial_batch) << "a kill left part of a batch within one status chunk done";
  EXPECT_TRUE(seen.recommit_pending) << "no kill fell inside a recommit";
}

#endif

}  // namespace
}  // namespace stancesweep::results
