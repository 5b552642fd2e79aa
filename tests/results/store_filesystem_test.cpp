// A full disk, a file-size limit and a read-only folder each give a clear
// error and never lose what is already committed. Run as root, the tests mount
// small tmpfs file systems in a mount namespace private to the test process
// (they vanish with it); otherwise the parts that need mounting are skipped.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "core/common/input_error.h"
#include "results/store.h"
#include "results/write_lock.h"
#include "tests/results/store_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

namespace fs = std::filesystem;

bool private_mount_namespace() {
  static const bool ready = ::geteuid() == 0 && ::unshare(CLONE_NEWNS) == 0 &&
                            ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0;
  return ready;
}

// A fresh tmpfs of `size` (e.g. "2m"), or nothing when mounting is not possible.
std::optional<std::string> small_file_system(const std::string& name, const std::string& size) {
  if (!private_mount_namespace()) return std::nullopt;
  std::string dir = test::temp_dir(name);
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) != 0) return std::nullopt;
  return dir;
}

bool remount_read_only(const std::string& dir) { return ::mount(nullptr, dir.c_str(), nullptr, MS_REMOUNT | MS_RDONLY, nullptr) == 0; }

std::size_t files_in(const std::string& dir) { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {})); }

// 17 levels x 2 models x 21 displacements with 226-sample trajectories: ~10 MB.
// Base and 16 knee levels x 2 muscle models x displacements -reach..reach in
// `step`: by default the thesis protocol's 714 tasks.
StudyDefinition big_study(int steps = 10, double step_m = 0.05, int max_samples = 226) {
  test::StudyShape shape;
  shape.knee_targets_Nm_per_rad.clear();
  for (int k = 150; k <= 900; k += 50) shape.knee_targets_Nm_per_rad.push_back(k);
  shape.displacements_m.clear();
  for (int i = -steps; i <= steps; ++i) shape.displacements_m.push_back(step_m * i);
  shape.max_samples = max_samples;
  return test::make_study(shape);
}

std::string error_of(auto&& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The committed first half of a small study, for checks that it survives.
void commit_half(const std::string& path, const StudyDefinition& study) {
  Store store = Store::create(path, study);
  std::vector<TaskResult> tasks = test::results_for_tasks(study);
  tasks.resize(tasks.size() / 2);
  store.commit_tasks(tasks);
}

void expect_half_committed(const std::string& path, const StudyDefinition& study) {
  Store store = Store::open(path, Store::Access::ReadOnly);
  for (std::size_t i = 0; i < study.tasks.size(); ++i) {
    TaskRecord r = store.task(study.tasks[i].task_id);
    EXPECT_EQ(r.state.status != RowStatus::Pending, i < study.tasks.size() / 2) << i;
    if (i < study.tasks.size() / 2) {
      EXPECT_TRUE(test::same_bits(r.result.stability_index, test::result_for(study, study.tasks[i]).stability_index)) << i;
    }
  }
}

TEST(StoreFileSystem, AFullDiskFailsAtCreationAndLeavesNothingBehind) {
  std::optional<std::string> dir = small_file_system("full-disk", "2m");
  if (!dir) GTEST_SKIP() << "needs root to mount a small tmpfs";
  std::string message = error_of([&] { Store::create(*dir + "/big.h5", big_study()); });
  EXPECT_NE(message.find(*dir + "/big.h5"), std::string::npos) << message;
  EXPECT_NE(message.find("cannot create the store: not enough free space"), std::string::npos) << message;
  EXPECT_EQ(files_in(*dir), 0u);
}

TEST(StoreFileSystem, ExtendingOntoAFullDiskKeepsTheCommittedStore) {
  // Room for the small store and its first commit's reservation (a megabyte of allocator slack
  // plus its chunks' pages), not for the rebuilt wider one once the filler is in.
  std::optional<std::string> dir = small_file_system("full-disk-extend", "4m");
  if (!dir) GTEST_SKIP() << "needs root to mount a small tmpfs";
  StudyDefinition small = test::make_study();
  std::string path = *dir + "/study.h5";
  commit_half(path, small);
  test::StudyShape wider;
  wider.knee_targets_Nm_per_rad = {150, 200, 250, 300, 350, 400, 450, 500, 550, 600, 650, 700, 750, 800, 850, 900};
  wider.displacements_m = {-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3};
  wider.max_samples = 6;
  std::string filler = *dir + "/filler";
  test::write_text(filler, std::string(3'500'000, 'f'));  // leaves too little room for the rebuilt store
  std::string message = error_of([&] { Store::extend(path, test::make_study(wider)); });
  EXPECT_NE(message.find("cannot extend the store"), std::string::npos) << message;
  EXPECT_EQ(files_in(*dir), 2u) << "a temporary file was left behind";
  expect_half_committed(path, small);
}

// Creation past a file-size limit fails with the operating system's reason.
// Commits write compressed trajectories past the file's end, so at a limit of
// the store's size a commit fails too, before writing anything: the store
// keeps opening with its earlier results, and commits once the limit is gone.
TEST(StoreFileSystem, AFileSizeLimitFailsCreationAndCommitsCleanly) {
  std::string dir = test::temp_dir("file-size-limit");
  StudyDefinition study = test::make_study();
  std::string path = dir + "/study.h5";
  commit_half(path, study);
  auto limit = static_cast<rlim_t>(fs::file_size(path));
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // over-limit writes then fail with EFBIG instead of killing the process
    rlimit rl{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    // About 68,000 tasks: a new store writes its plan columns at creation, not the results or
    // trajectories, so its size at creation is set by the plan.
    std::string create_error = error_of([&] { Store::create(dir + "/big.h5", big_study(1000, 0.001, 6)); });
    bool ok = create_error.find("File too large") != std::string::npos;
    std::string commit_error = "(no error)";
    try {
      Store store = Store::open(path, Store::Access::ReadWrite);
      store.commit_tasks(test::results_for_tasks(study));
    } catch (const std::exception& e) {
      commit_error = e.what();
    }
    ok = ok && commit_error.find("cannot commit: File too large") != std::string::npos;
    std::string report = create_error + "\n" + commit_error;
    if (::write(pipe_fds[1], report.data(), report.size()) < 0) ok = false;
    std::_Exit(ok ? 0 : 1);
  }
  ::close(pipe_fds[1]);
  std::string report(4096, '\0');
  report.resize(static_cast<std::size_t>(std::max<ssize_t>(0, ::read(pipe_fds[0], report.data(), report.size()))));
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "creation error, then commit error:\n" << report;
  EXPECT_NE(report.find(dir + "/big.h5: cannot create the store"), std::string::npos) << report;
  EXPECT_EQ(files_in(dir), 1u) << "a temporary file was left behind";
  EXPECT_EQ(fs::file_size(path), limit) << "the failed commit left a partial reservation";
  expect_half_committed(path, study);
  Store store = Store::open(path, Store::Access::ReadWrite);
  store.commit_tasks(test::results_for_tasks(study));
  EXPECT_EQ(store.task_counts().pending, 0u);
}

// Through the binary, so the whole process is seen to its end: the error is
// reported with exit code 2 and the process ends normally (HDF5's exit handler
// once crashed on the file whose close had failed), leaving no file behind.
// SIGXFSZ is left at its default, which would kill the process: stancesweep
// ignores it itself.
TEST(StoreFileSystem, AFileSizeLimitDuringCreationIsExitTwoWithoutACrash) {
  std::string dir = test::temp_dir("file-size-limit-cli");
  std::string spec = dir + "/spec.toml";
  test::write_text(spec, "[model]\nfile = \"" + test::source_path("models/gait2354.osim") +
                             "\"\n[coactivation]\nlevels_Nm_per_rad = [300, 600]\n[perturbation]\ndisplacements_m = [-0.2, -0.1, 0.0, 0.1, 0.2]\n");
  std::string command = "ulimit -f 50; exec '" + std::string(STANCESWEEP_EXECUTABLE) + "' run '" + spec + "' -o '" + dir +
                        "/store.h5' --dry-physics 2>'" + dir + "/stderr.txt'";
  int status = std::system(("sh -c \"" + command + "\"").c_str());
  std::string err = test::read_text(dir + "/stderr.txt");
  std::filesystem::remove(dir + "/stderr.txt");
  ASSERT_TRUE(WIFEXITED(status)) << err;
  // sh reports a child ended by a signal as 128 + the signal.
  EXPECT_EQ(WEXITSTATUS(status), 2) << err;
  EXPECT_NE(err.find(dir + "/store.h5: cannot create the store"), std::string::npos) << err;
  EXPECT_NE(err.find("File too large (HDF5: file write failed)"), std::string::npos) << err;
  EXPECT_EQ(files_in(dir), 1u) << "a store or a temporary file was left behind";
}

// A process that no longer exists (its id reaped, so free until reused).
pid_t dead_process() {
  pid_t child = ::fork();
  if (child == 0) std::_Exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

// kill -9 during creation or extension leaves a temporary file; the next
// build beside the store removes it once its process is gone and nobody holds
// its lock, and leaves every other file alone.
TEST(StoreFileSystem, ALaterBuildRemovesTheTemporaryFilesOfDeadProcessesOnly) {
  std::string dir = test::temp_dir("leftovers");
  std::string path = dir + "/study.h5";
  std::string dead = dir + "/study.h5.creating-" + std::to_string(dead_process()) + "-0";
  std::string dead_extending = dir + "/study.h5.extending-" + std::to_string(dead_process()) + "-3";
  std::string alive = dir + "/study.h5.creating-" + std::to_string(::getpid()) + "-7";
  std::string locked = dir + "/study.h5.extending-" + std::to_string(dead_process()) + "-1";  // e.g. a builder on another machine
  std::string other_store = dir + "/other.h5.creating-" + std::to_string(dead_process()) + "-0";
  std::string not_ours = dir + "/study.h5.creating-notes";
  for (const std::string& f : {dead, dead_extending, alive, locked, other_store, not_ours}) test::write_text(f, "partial");
  WriteLock holder = WriteLock::acquire(locked);
  Store::create(path, test::make_study()).close();
  EXPECT_FALSE(fs::exists(dead)) << "a dead process's temporary file was left";
  EXPECT_FALSE(fs::exists(dead_extending));
  for (const std::string& f : {alive, locked, other_store, not_ours}) EXPECT_TRUE(fs::exists(f)) << f << " was removed";
}

// Without root, a folder without write permission stands in for a read-only
// file system (root ignores folder permissions, so it needs the mount).
TEST(StoreFileSystem, AFolderWithoutWritePermissionRefusesNewStores) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions; the read-only mount test covers this";
  std::string dir = test::temp_dir("no-write-permission");
  StudyDefinition study = test::make_study();
  commit_half(dir + "/study.h5", study);
  ASSERT_EQ(::chmod(dir.c_str(), 0555), 0);
  std::string create_error = error_of([&] { Store::create(dir + "/new.h5", study); });
  EXPECT_NE(create_error.find(dir + "/new.h5: cannot create the store"), std::string::npos) << create_error;
  EXPECT_NE(create_error.find("Permission denied"), std::string::npos) << create_error;
  expect_half_committed(dir + "/study.h5", study);
  ::chmod(dir.c_str(), 0755);
}

TEST(StoreFileSystem, AReadOnlyFolderStillReadsButRefusesWriting) {
  std::optional<std::string> dir = small_file_system("read-only", "8m");
  if (!dir) GTEST_SKIP() << "needs root to mount a read-only file system";
  StudyDefinition study = test::make_study();
  std::string path = *dir + "/study.h5";
  commit_half(path, study);
  ASSERT_TRUE(remount_read_only(*dir));
  expect_half_committed(path, study);
  std::string write_error = error_of([&] { Store::open(path, Store::Access::ReadWrite); });
  EXPECT_NE(write_error.find(path + ": cannot open the store for writing: Read-only file system"), std::string::npos) << write_error;
  std::string create_error = error_of([&] { Store::create(*dir + "/new.h5", study); });
  EXPECT_NE(create_error.find(*dir + "/new.h5: cannot create the store"), std::string::npos) << create_error;
  EXPECT_NE(create_error.find("Read-only file system"), std::string::npos) << create_error;
}

}  // namespace
}  // namespace stancesweep::results
