// How fast the results store commits task results, in batches (target: well
// above 20,000 tasks/s). Each iteration creates a fresh store (untimed) and
// commits every task of it in batches of the benchmark's argument; the rate is
// reported as items_per_second. Every commit is durable (two fsyncs), so the
// rate depends on the disk: STANCESWEEP_BENCH_DIR picks the folder (default:
// the system temporary folder).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "results/store.h"

namespace {

using namespace stancesweep;
namespace fs = std::filesystem;

constexpr std::size_t kDisplacements = 101;

// Two muscle models x `levels` levels x 101 displacements.
results::StudyDefinition bench_study(std::size_t levels, bool trajectories) {
  results::StudyDefinition study;
  study.provenance = {"bench.toml", "[bench]\n", "[bench]\n", "0", {}, "model.osim", "0", "bench"};
  study.muscle_names = {"m1", "m2", "m3"};
  for (std::size_t l = 0; l < levels; ++l) {
    std::string level = fmt::format("k{}", 100 + l);
    study.levels.push_back({level, false, 100.0 + static_cast<double>(l), "knee"});
    for (std::string model : {"hill", "srs"}) {
      std::string config = fmt::format("{}-{}", model, level);
      study.configs.push_back({config, model, level});
      for (std::size_t d = 0; d < kDisplacements; ++d)
        study.tasks.push_back({static_cast<std::int64_t>(study.tasks.size() + 1), config, -0.5 + 0.01 * static_cast<double>(d)});
    }
  }
  study.keep_trajectories = trajectories;
  // The gait2354 shape at 100 Hz over 2.25 s.
  study.trajectory_layout = {std::vector<std::string>(23, "q"), {}, 8, 226, false};
  for (std::size_t i = 0; i < 23; ++i) study.trajectory_layout.coordinate_names[i] = fmt::format("q{}", i);
  return study;
}

simulate::Trajectory full_trajectory(const simulate::TrajectoryLayout& layout) {
  simulate::Trajectory t;
  t.samples = static_cast<std::size_t>(layout.max_samples);
  std::size_t n = t.samples, c = layout.coordinate_names.size(), v = static_cast<std::size_t>(layout.max_bos_vertices);
  t.time_s.assign(n, 0.5);
  t.q.assign(n * c, 0.1);
  t.u.assign(n * c, 0.2);
  t.com_m.assign(n * 3, 0.3);
  t.com_velocity_m_per_s.assign(n * 3, 0.4);
  t.platform_m.assign(n, 0.05);
  t.bos_m.assign(n * v * 2, 0.1);
  t.bos_vertices.assign(n, static_cast<int>(v));
  t.contact_force_N.assign(n * 3, 400.0);
  t.cop_m.assign(n * 3, 0.02);
  return t;
}

std::vector<results::TaskResult> trivial_results(const results::StudyDefinition& study) {
  std::vector<results::TaskResult> out;
  for (const results::TaskDefinition& task : study.tasks) {
    results::TaskResult r;
    r.task_id = task.task_id;
    r.ok = true;
    r.time_to_fall_s = 2.0;
    r.stability_index = 1.0;
    r.wall_time_s = 0.001;
    r.integrator_steps = 100;
    if (study.keep_trajectories) r.trajectory = full_trajectory(study.trajectory_layout);
    out.push_back(std::move(r));
  }
  return out;
}

std::string bench_store_path() {
  const char* folder = std::getenv("STANCESWEEP_BENCH_DIR");
  fs::path dir = folder ? fs::path(folder) : fs::temp_directory_path();
  return (dir / fmt::format("store-commit-bench-{}.h5", ::getpid())).string();
}

void commit_in_batches(benchmark::State& state, std::size_t levels, bool trajectories) {
  const auto batch = static_cast<std::size_t>(state.range(0));
  results::StudyDefinition study = bench_study(levels, trajectories);
  std::vector<results::TaskResult> all = trivial_results(study);
  std::string path = bench_store_path();
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove(path);
    results::Store store = results::Store::create(path, study);
    state.ResumeTiming();
    for (std::size_t start = 0; start < all.size(); start += batch)
      store.commit_tasks(std::span(all).subspan(start, std::min(batch, all.size() - start)));
  }
  fs::remove(path);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * all.size()));
}

// 100 levels: 20,200 tasks without trajectories.
void BM_CommitTrivialTasks(benchmark::State& state) { commit_in_batches(state, 100, false); }
// 5 levels: 1,010 tasks, each with a full gait2354-sized trajectory (~90 kB).
void BM_CommitTasksWithTrajectories(benchmark::State& state) { commit_in_batches(state, 5, true); }

}  // namespace

BENCHMARK(BM_CommitTrivialTasks)->Arg(1)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CommitTasksWithTrajectories)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
