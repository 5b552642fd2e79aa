// Everything committed reads back bit for bit; pending rows read as documented.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "core/common/input_error.h"
#include "results/overall.h"
#include "results/layout.h"
#include "results/store.h"
#include "results/verify.h"
#include "tests/results/store_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

using test::same_bits;

std::string fresh_store(const std::string& name) { return test::temp_dir(name) + "/study.h5"; }

void expect_same_trajectory(const simulate::Trajectory& a, const simulate::Trajectory& b, std::int64_t id) {
  EXPECT_EQ(a.samples, b.samples) << id;
  EXPECT_TRUE(same_bits(a.time_s, b.time_s)) << id;
  EXPECT_TRUE(same_bits(a.q, b.q)) << id;
  EXPECT_TRUE(same_bits(a.u, b.u)) << id;
  EXPECT_TRUE(same_bits(a.com_m, b.com_m)) << id;
  EXPECT_TRUE(same_bits(a.com_velocity_m_per_s, b.com_velocity_m_per_s)) << id;
  EXPECT_TRUE(same_bits(a.platform_m, b.platform_m)) << id;
  EXPECT_TRUE(same_bits(a.bos_m, b.bos_m)) << id;
  EXPECT_EQ(a.bos_vertices, b.bos_vertices) << id;
  EXPECT_TRUE(same_bits(a.contact_force_N, b.contact_force_N)) << id;
  EXPECT_TRUE(same_bits(a.cop_m, b.cop_m)) << id;
  EXPECT_TRUE(same_bits(a.muscle_force_N, b.muscle_force_N)) << id;
}

void expect_same_task(const TaskResult& a, const TaskResult& b) {
  EXPECT_EQ(a.ok, b.ok) << a.task_id;
  EXPECT_EQ(a.error, b.error) << a.task_id;
  EXPECT_TRUE(same_bits(a.time_to_fall_s, b.time_to_fall_s)) << a.task_id;
  EXPECT_TRUE(same_bits(a.stability_index, b.stability_index)) << a.task_id;
  EXPECT_EQ(a.fell, b.fell) << a.task_id;
  EXPECT_TRUE(same_bits(a.wall_time_s, b.wall_time_s)) << a.task_id;
  EXPECT_EQ(a.integrator_steps, b.integrator_steps) << a.task_id;
  EXPECT_EQ(a.fall_mode, b.fall_mode) << a.task_id;
  EXPECT_EQ(a.fall_coordinate, b.fall_coordinate) << a.task_id;
  EXPECT_TRUE(same_bits(a.fall_coordinate_excursion, b.fall_coordinate_excursion)) << a.task_id;
  EXPECT_EQ(a.fall_side, b.fall_side) << a.task_id;
  EXPECT_TRUE(same_bits(a.fall_platform_m, b.fall_platform_m)) << a.task_id;
  EXPECT_TRUE(same_bits(a.feedback_onset_s, b.feedback_onset_s)) << a.task_id;
  EXPECT_TRUE(same_bits(a.peak_excitation, b.peak_excitation)) << a.task_id;
  // A result without per-coordinate values (a failed task) reads back as NaN in every coordinate.
  const std::size_t coordinates = test::make_study().coordinate_names.size();
  auto as_stored = [&](const std::vector<double>& v) { return v.empty() ? std::vector<double>(coordinates, NAN) : v; };
  EXPECT_TRUE(same_bits(a.coordinate_excursion, as_stored(b.coordinate_excursion))) << a.task_id;
  EXPECT_TRUE(same_bits(a.coordinate_excursion_time_s, as_stored(b.coordinate_excursion_time_s))) << a.task_id;
}

void expect_same_level(const LevelResult& a, const LevelResult& b) {
  EXPECT_EQ(a.ok, b.ok) << a.level_id;
  EXPECT_EQ(a.opt_status, b.opt_status) << a.level_id;
  EXPECT_EQ(a.error, b.error) << a.level_id;
  EXPECT_EQ(a.iterations, b.iterations) << a.level_id;
  for (auto [x, y] : {std::pair{a.objective, b.objective}, {a.max_constraint_violation, b.max_constraint_violation},
                      {a.max_activation, b.max_activation}, {a.wall_time_s, b.wall_time_s},
                      {a.hip_stiffness_srs, b.hip_stiffness_srs},
                      {a.knee_stiffness_srs, b.knee_stiffness_srs},
                      {a.ankle_stiffness_srs, b.ankle_stiffness_srs},
                      {a.hip_stiffness_hill, b.hip_stiffness_hill},
                      {a.knee_stiffness_hill, b.knee_stiffness_hill},
                      {a.ankle_stiffness_hill, b.ankle_stiffness_hill}})
    EXPECT_TRUE(same_bits(x, y)) << a.level_id;
  EXPECT_TRUE(same_bits(a.activations, b.activations)) << a.level_id;
  EXPECT_TRUE(same_bits(a.tendon_forces_N, b.tendon_forces_N)) << a.level_id;
}

// Every task of srs-k150 fails, every other succeeds: one configuration has
// no overall stability, the others do.
std::vector<TaskResult> results_with_one_failing_config(const StudyDefinition& study) {
  std::vector<TaskResult> out = test::results_for_tasks(study);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].ok = study.tasks[i].config_id != "srs-k150";
    if (out[i].ok) out[i].error.clear();
    if (out[i].ok && std::isnan(out[i].stability_index)) out[i].stability_index = 0.5;
  }
  return out;
}

OverallStability expected_overall(const StudyDefinition& study, const std::vector<TaskResult>& results, const std::string& config) {
  std::vector<std::pair<double, double>> curve;
  for (std::size_t i = 0; i < study.tasks.size(); ++i) {
    if (study.tasks[i].config_id != config) continue;
    if (!results[i].ok) return {};
    curve.emplace_back(study.tasks[i].displacement_m, results[i].stability_index);
  }
  std::sort(curve.begin(), curve.end());
  std::vector<double> d, s;
  for (auto [x, y] : curve) {
    d.push_back(x);
    s.push_back(y);
  }
  return overall_stability(d, s);
}

void commit_in_scrambled_batches(Store& store, const std::vector<TaskResult>& results, std::size_t batch) {
  std::vector<TaskResult> order(results.rbegin(), results.rend());
  for (std::size_t start = 0; start < order.size(); start += batch)
    store.commit_tasks(std::span(order).subspan(start, std::min(batch, order.size() - start)));
}

TEST(StoreRoundTrip, EveryTableAndTrajectoryReadsBackAsCommitted) {
  StudyDefinition study = test::make_study();
  std::string path = fresh_store("round-trip");
  std::vector<LevelResult> levels = test::results_for_levels(study);
  std::vector<TaskResult> tasks = results_with_one_failing_config(study);
  {
    Store store = Store::create(path, study);
    store.commit_levels(levels);
    commit_in_scrambled_batches(store, tasks, 5);
    store.close();
  }
  Store store = Store::open(path, Store::Access::ReadOnly);
  StudyDefinition back = store.definition();
  EXPECT_EQ(back.provenance.spec_text, study.provenance.spec_text);
  EXPECT_EQ(back.provenance.effective_toml, study.provenance.effective_toml);
  EXPECT_EQ(back.provenance.spec_sha256, study.provenance.spec_sha256);
  EXPECT_EQ(back.provenance.overrides, study.provenance.overrides);
  EXPECT_EQ(back.provenance.model_sha256, study.provenance.model_sha256);
  EXPECT_EQ(back.provenance.tool_version, study.provenance.tool_version);
  EXPECT_EQ(back.muscle_names, study.muscle_names);
  EXPECT_EQ(back.coordinate_names, study.coordinate_names);
  // Per task and coordinate as a query table: task_id, then one column per coordinate.
  Table excursions = store.table("coordinate_excursions");
  ASSERT_EQ(excursions.column_names(), (std::vector<std::string>{"task_id", "knee_angle_r", "pelvis_tx", "lumbar_extension"}));
  std::size_t with_values = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    EXPECT_EQ(excursions.ints("task_id")[i], study.tasks[i].task_id);
    if (tasks[i].coordinate_excursion.empty()) {  // none given: NaN
      EXPECT_TRUE(std::isnan(excursions.doubles("knee_angle_r")[i]));
      continue;
    }
    ++with_values;
    EXPECT_TRUE(same_bits(excursions.doubles("lumbar_extension")[i], tasks[i].coordinate_excursion[2]));
    EXPECT_TRUE(same_bits(store.table("excursion_times").doubles("pelvis_tx")[i], tasks[i].coordinate_excursion_time_s[1]));
  }
  EXPECT_GT(with_values, tasks.size() / 2);
  EXPECT_EQ(back.trajectory_layout.coordinate_names, study.trajectory_layout.coordinate_names);
  EXPECT_EQ(back.trajectory_layout.max_samples, study.trajectory_layout.max_samples);
  ASSERT_EQ(back.tasks.size(), study.tasks.size());
  for (std::size_t i = 0; i < study.tasks.size(); ++i) {
    TaskRecord record = store.task(study.tasks[i].task_id);
    EXPECT_EQ(record.definition.config_id, study.tasks[i].config_id);
    EXPECT_EQ(record.state.status, tasks[i].ok ? RowStatus::Done : RowStatus::Failed);
    EXPECT_EQ(record.state.commit_count, 1);
    expect_same_task(record.result, tasks[i]);
    expect_same_trajectory(store.trajectory(study.tasks[i].task_id), tasks[i].trajectory, study.tasks[i].task_id);
  }
  for (std::size_t i = 0; i < study.levels.size(); ++i) {
    LevelRecord record = store.level(study.levels[i].level_id);
    EXPECT_EQ(record.state.status, levels[i].ok ? RowStatus::Done : RowStatus::Failed);
    expect_same_level(record.result, levels[i]);
  }
  for (const OverallRecord& o : store.overall()) {
    OverallStability want = expected_overall(study, tasks, o.config_id);
    EXPECT_EQ(std::isnan(o.stability.area_m), o.config_id == "srs-k150") << o.config_id;
    EXPECT_TRUE(same_bits(o.stability.area_m, want.area_m)) << o.config_id;
    EXPECT_TRUE(same_bits(o.stability.forward_m, want.forward_m)) << o.config_id;
    EXPECT_TRUE(same_bits(o.stability.backward_m, want.backward_m)) << o.config_id;
    EXPECT_TRUE(same_bits(o.stability.normalized, want.normalized)) << o.config_id;
  }
  StoreMetadata meta = store.metadata();
  EXPECT_EQ(meta.format_version, layout::kFormatVersion);
  EXPECT_EQ(meta.tool_version, "0.1.0-test");
  EXPECT_FALSE(meta.created_utc.empty());
  EXPECT_GE(meta.updated_utc, meta.created_utc);
}

TEST(StoreRoundTrip, GenericTablesCarryTheInterfaceColumns) {
  StudyDefinition study = test::make_study();
  std::string path = fresh_store("generic-tables");
  Store store = Store::create(path, study);
  store.commit_levels(test::results_for_levels(study));
  const std::map<std::string, std::vector<std::string>> required{
      {"configs", {"config_id", "muscle_model", "level_id", "target_stiffness_Nm_per_rad", "is_base"}},
      {"levels", {"level_id", "target_stiffness_Nm_per_rad", "opt_status", "achieved_hip_stiffness", "achieved_knee_stiffness",
                  "achieved_ankle_stiffness", "max_activation", "iterations"}},
      {"tasks", {"task_id", "config_id", "muscle_model", "target_stiffness_Nm_per_rad", "displacement", "status", "time_to_fall",
                 "stability_index", "fell", "sim_wall_time", "integrator_steps", "error"}},
      {"overall", {"config_id", "muscle_model", "target_stiffness_Nm_per_rad", "overall_stability", "overall_stability_forward",
                   "overall_stability_backward", "overall_stability_normalized"}},
      {"activations", {"level_id", "soleus_r", "gasmed_r", "vasti_r"}},
  };
  for (const auto& [name, columns] : required) {
    Table t = store.table(name);
    for (const std::string& c : columns) EXPECT_NE(t.find(c), nullptr) << name << "." << c;
  }
  Table activations = store.table("activations");
  LevelResult k150 = test::result_for(study, study.levels[1]);
  EXPECT_EQ(activations.strings("level_id")[1], "k150");
  EXPECT_EQ(activations.doubles("gasmed_r")[1], k150.activations[1]);
  EXPECT_EQ(store.table("tendon_forces").doubles("vasti_r")[1], k150.tendon_forces_N[2]);
  Table configs = store.table("configs");
  EXPECT_EQ(configs.ints("is_base")[0], 1);
  EXPECT_TRUE(std::isnan(configs.doubles("target_stiffness_Nm_per_rad")[0]));
  EXPECT_EQ(configs.doubles("target_stiffness_Nm_per_rad")[1], 150.0);
  EXPECT_THROW(store.table("nonsense"), InputError);
}

// The static optimisation's per-muscle and per-coordinate diagnostics read back
// bit for bit (reopened from the file), and as query tables: muscle positions
// as text, the near-toe-end flags by the optimiser's rule (within 1 % of 0.33).
TEST(StoreRoundTrip, LevelDiagnosticsReadBackPerMuscleAndPerCoordinate) {
  StudyDefinition study = test::make_study();
  std::string path = fresh_store("level-diagnostics");
  std::vector<LevelResult> levels = test::results_for_levels(study);
  // Within 1 % of 0.33 is 0.3267 to 0.3333: 0.3300 and 0.3332 are, 0.3260 is not.
  levels[1].detail.normalised_tendon_force = {0.3300, 0.3260, 0.3332};
  levels[1].detail.muscle_position = {3, 1, 0};
  levels[2].detail = {};  // a level without them: NaN
  {
    Store store = Store::create(path, study);
    store.commit_levels(levels);
  }
  const Store store = Store::open(path, Store::Access::ReadOnly);
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const optimize::LevelDetail& back = store.level(levels[l].level_id).result.detail;
    const optimize::LevelDetail& given = levels[l].detail;
    if (l == 2) {
      ASSERT_EQ(back.normalised_tendon_force.size(), 3u);
      EXPECT_TRUE(std::isnan(back.normalised_tendon_force[0]) && std::isnan(back.muscle_position[2]) &&
                  std::isnan(back.equilibrium_price[0]) && std::isnan(back.stiffness_price[0]));
      continue;
    }
    EXPECT_TRUE(same_bits(back.normalised_tendon_force, given.normalised_tendon_force)) << l;
    EXPECT_TRUE(same_bits(back.muscle_position, given.muscle_position)) << l;
    EXPECT_TRUE(same_bits(back.equilibrium_price, given.equilibrium_price)) << l;
    EXPECT_TRUE(same_bits(back.stiffness_price, given.stiffness_price)) << l;
  }
  const Table positions = store.table("muscle_positions");
  ASSERT_EQ(positions.column_names(), (std::vector<std::string>{"level_id", "soleus_r", "gasmed_r", "vasti_r"}));
  EXPECT_EQ(positions.strings("soleus_r")[1], "kink");
  EXPECT_EQ(positions.strings("gasmed_r")[1], "lower bound");
  EXPECT_EQ(positions.strings("vasti_r")[1], "inside");
  EXPECT_EQ(positions.strings("vasti_r")[2], "");
  const Table toe = store.table("near_toe_end");
  EXPECT_EQ(toe.doubles("soleus_r")[1], 1.0);
  EXPECT_EQ(toe.doubles("gasmed_r")[1], 0.0);
  EXPECT_EQ(toe.doubles("vasti_r")[1], 1.0);
  EXPECT_TRUE(std::isnan(toe.doubles("vasti_r")[2]));
  EXPECT_EQ(store.table("normalised_tendon_forces").doubles("gasmed_r")[1], 0.3260);
  const Table equilibrium = store.table("equilibrium_prices");
  ASSERT_EQ(equilibrium.column_names(), (std::vector<std::string>{"level_id", "knee_angle_r", "pelvis_tx", "lumbar_extension"}));
  EXPECT_EQ(equilibrium.doubles("lumbar_extension")[0], levels[0].detail.equilibrium_price[2]);
  EXPECT_TRUE(std::isnan(equilibrium.doubles("pelvis_tx")[0]));
  EXPECT_EQ(store.table("stiffness_prices").doubles("knee_angle_r")[1], levels[1].detail.stiffness_price[0]);
  EXPECT_TRUE(std::isnan(store.table("stiffness_prices").doubles("knee_angle_r")[0]));  // the base level targets nothing
}

// A level's diagnostics have one value per muscle or coordinate, or none.
TEST(StoreRoundTrip, LevelDiagnosticsOfTheWrongLengthAreRefused) {
  StudyDefinition study = test::make_study();
  Store store = Store::create(fresh_store("level-diagnostics-length"), study);
  LevelResult r = test::result_for(study, study.levels[0]);
  r.detail.equilibrium_price.pop_back();
  EXPECT_THROW(store.commit_levels(std::span(&r, 1)), std::invalid_argument);
  EXPECT_EQ(store.level("base").state.status, RowStatus::Pending);
}

TEST(StoreRoundTrip, MuscleGroupsReadBackInLevelOrderWithTheirPosture) {
  StudyDefinition study = test::make_study();
  // Handed over in another level order (as a merge gathers them): stored in the levels' order.
  MuscleGroupsDefinition given = study.muscle_groups;
  std::reverse(study.muscle_groups.level_ids.begin(), study.muscle_groups.level_ids.end());
  std::vector<std::uint8_t>& m = study.muscle_groups.membership;
  m.assign(m.size(), 0);
  for (std::size_t l = 0; l < study.levels.size(); ++l) m[l * 6 + (l == study.levels.size() - 1 ? 0 : 2)] = 1;  // base: soleus flexes
  std::vector<double>& q = study.muscle_groups.posture_q;
  for (std::size_t l = 0; l < study.levels.size(); ++l) q[l * 3 + 1] = 0.01 * double(study.levels.size() - 1 - l);
  std::string path = fresh_store("muscle-groups");
  Store::create(path, study).close();
  MuscleGroupsDefinition read = Store::open(path, Store::Access::ReadOnly).definition().muscle_groups;
  EXPECT_EQ(read.group_names, given.group_names);
  EXPECT_EQ(read.level_ids, given.level_ids);
  EXPECT_EQ(read.min_moment_arm_m, 1e-3);
  EXPECT_TRUE(same_bits(read.posture_q, given.posture_q));
  EXPECT_EQ(read.members(0, 0, study.muscle_names), std::vector<std::string>{"soleus_r"}) << "base, put first";
  EXPECT_EQ(read.members(1, 0, study.muscle_names), std::vector<std::string>{"vasti_r"});
}

TEST(StoreRoundTrip, MuscleGroupsOfTheWrongShapeAreInputErrors) {
  StudyDefinition study = test::make_study();
  study.muscle_groups.membership.pop_back();
  EXPECT_THROW(Store::create(fresh_store("muscle-groups-shape"), study), InputError);
}

TEST(StoreRoundTrip, PendingRowsReadAsTheirFillValues) {
  StudyDefinition study = test::make_study();
  std::string path = fresh_store("pending");
  Store store = Store::create(path, study);
  TaskRecord task = store.task(study.tasks[0].task_id);
  EXPECT_EQ(task.state.status, RowStatus::Pending);
  EXPECT_EQ(task.state.commit_count, 0);
  EXPECT_TRUE(std::isnan(task.result.time_to_fall_s));
  EXPECT_TRUE(task.result.error.empty());
  EXPECT_EQ(store.trajectory(study.tasks[0].task_id).samples, 0u);
  LevelRecord level = store.level("base");
  EXPECT_EQ(level.state.status, RowStatus::Pending);
  EXPECT_TRUE(std::all_of(level.result.activations.begin(), level.result.activations.end(), [](double a) { return std::isnan(a); }));
  for (const OverallRecord& o : store.overall()) EXPECT_TRUE(std::isnan(o.stability.area_m));
  EXPECT_TRUE(store.metadata().updated_utc.empty());
}

// The storage a dataset of a store holds, and its element width.
struct Stored {
  hsize_t bytes = 0;
  std::size_t element_bytes = 0;
};
Stored stored(const std::string& path, const std::string& dataset) {
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
  hid_t type = H5Dget_type(d);
  Stored s{H5Dget_storage_size(d), H5Tget_size(type)};
  H5Tclose(type);
  H5Dclose(d);
  H5Fclose(file);
  return s;
}

// A new store writes no task result column nor the excursions: every row is
// pending, and a chunk never written reads as the fill value. A failed task's
// error, at the full width of the column, is stored and read back whole
// beside pending rows that still read empty.
TEST(StoreRoundTrip, UnwrittenResultColumnsReadAsFillAndFailedErrorsReadInFull) {
  StudyDefinition study = test::make_study();
  std::string path = fresh_store("unwritten-results");
  Store::create(path, study).close();
  for (const std::string& name : layout::column_names(layout::tasks(), layout::ColumnRole::Result))
    EXPECT_EQ(stored(path, "tasks/" + name).bytes, 0u) << "tasks/" << name << " was written at creation";
  EXPECT_EQ(stored(path, "coordinate_excursions/excursion").bytes, 0u);
  EXPECT_GT(stored(path, "tasks/status").bytes, 0u);  // pending, written in place by phase 2
  {
    Store store = Store::open(path, Store::Access::ReadOnly);
    for (const TaskRecord& t : store.tasks()) {
      EXPECT_TRUE(t.result.error.empty());
      EXPECT_TRUE(std::isnan(t.result.time_to_fall_s));
      EXPECT_EQ(t.result.integrator_steps, 0);
      ASSERT_EQ(t.result.coordinate_excursion.size(), study.coordinate_names.size());
      EXPECT_TRUE(std::isnan(t.result.coordinate_excursion.front()));
    }
  }
  TaskResult failed = test::result_for(study, study.tasks[1]);
  failed.ok = false;
  failed.error = std::string(510, 'y') + "\u00e9";  // exactly the column's 512 bytes, ending in a two-byte character
  ASSERT_EQ(failed.error.size(), 512u);
  {
    Store store = Store::open(path, Store::Access::ReadWrite);
    store.commit_tasks(std::span(&failed, 1));
  }
  EXPECT_GT(stored(path, "tasks/error").bytes, 0u);
  Store store = Store::open(path, Store::Access::ReadOnly);
  EXPECT_EQ(store.task(failed.task_id).state.status, RowStatus::Failed);
  EXPECT_EQ(store.task(failed.task_id).result.error, failed.error);
  EXPECT_TRUE(same_bits(store.task(failed.task_id).result.stability_index, failed.stability_index));
  const std::vector<std::string> errors = store.table("tasks").strings("error");
  for (std::size_t row = 0; row < errors.size(); ++row) {
    if (study.tasks[row].task_id != failed.task_id) {
      EXPECT_TRUE(errors[row].empty()) << "row " << row;
    }
  }
  EXPECT_TRUE(verify_store(path).intact);
}

// The tasks' plan texts are as wide on disk as their longest value.
TEST(StoreRoundTrip, TaskPlanTextsAreAsWideAsTheirLongestValue) {
  StudyDefinition study = test::make_study();
  std::string path = fresh_store("narrow-plan-texts");
  Store::create(path, study).close();
  std::size_t longest = 0;
  for (const ConfigDefinition& c : study.configs) longest = std::max(longest, c.config_id.size());
  EXPECT_EQ(stored(path, "tasks/config_id").element_bytes, longest);
  EXPECT_LT(longest, layout::column_spec(layout::tasks(), "config_id").string_bytes);
  Store store = Store::open(path, Store::Access::ReadOnly);
  const std::vector<TaskRecord> tasks = store.tasks();
  ASSERT_EQ(tasks.size(), study.tasks.size());
  for (std::size_t row = 0; row < tasks.size(); ++row) EXPECT_EQ(tasks[row].definition.config_id, study.tasks[row].config_id);
}

TEST(StoreRoundTrip, OmittedTendonForcesAreStoredAsNaN) {
  StudyDefinition study = test::make_study();
  Store store = Store::create(fresh_store("no-tendon-forces"), study);
  LevelResult r = test::result_for(study, study.levels[0]);
  r.tendon_forces_N.clear();
  store.commit_levels(std::span(&r, 1));
  std::vector<double> stored = store.level("base").result.tendon_forces_N;
  ASSERT_EQ(stored.size(), 3u);
  EXPECT_TRUE(std::all_of(stored.begin(), stored.end(), [](double f) { return std::isnan(f); }));
}

TEST(StoreRoundTrip, LongErrorsAreCutWithoutSplittingACharacter) {
  StudyDefinition study = test::make_study();
  Store store = Store::create(fresh_store("long-error"), study);
  TaskResult r = test::result_for(study, study.tasks[0]);
  r.ok = false;
  r.error = std::string(511, 'x') + "\u00e9\u00e9";  // the first two-byte character straddles byte 512
  store.commit_tasks(std::span(&r, 1));
  EXPECT_EQ(store.task(r.task_id).result.error, std::string(511, 'x'));
}

TEST(StoreRoundTrip, RecommittingARowReplacesItAndCountsIt) {
  StudyDefinition study = test::make_study();
  Store store = Store::create(fresh_store("recommit"), study);
  TaskResult r = test::result_for(study, study.tasks[0]);
  r.ok = false;
  store.commit_tasks(std::span(&r, 1));
  r.ok = true;
  r.error.clear();
  r.time_to_fall_s = 1.25;
  store.commit_tasks(std::span(&r, 1));
  TaskRecord back = store.task(r.task_id);
  EXPECT_EQ(back.state.status, RowStatus::Done);
  EXPECT_EQ(back.state.commit_count, 2);
  EXPECT_EQ(back.result.time_to_fall_s, 1.25);
}

TEST(StoreRoundTrip, ABadBatchIsRefusedWholeAndWritesNothing) {
  StudyDefinition study = test::make_study();
  Store store = Store::create(fresh_store("bad-batch"), study);
  std::vector<TaskResult> batch = {test::result_for(study, study.tasks[0]), test::result_for(study, study.tasks[1])};
  batch[1].task_id = 42;
  EXPECT_THROW(store.commit_tasks(batch), std::invalid_argument);
  batch[1] = batch[0];
  EXPECT_THROW(store.commit_tasks(batch), std::invalid_argument);
  batch[1] = test::result_for(study, study.tasks[1]);
  batch[1].trajectory.q.pop_back();
  EXPECT_THROW(store.commit_tasks(batch), std::invalid_argument);
  batch[1] = test::result_for(study, study.tasks[1]);
  batch[1].trajectory.bos_vertices[0] = 5;  // the layout holds 4
  EXPECT_THROW(store.commit_tasks(batch), std::invalid_argument);
  LevelResult level = test::result_for(study, study.levels[0]);
  level.activations.pop_back();
  EXPECT_THROW(store.commit_levels(std::span(&level, 1)), std::invalid_argument);
  EXPECT_EQ(store.task_counts().done + store.task_counts().failed, 0u);
  EXPECT_EQ(store.level_counts().pending, study.levels.size());
  EXPECT_TRUE(store.metadata().updated_utc.empty());
}

TEST(StoreRoundTrip, AStoreWithoutTrajectoriesRefusesOne) {
  test::StudyShape shape;
  shape.keep_trajectories = false;
  StudyDefinition study = test::make_study(shape);
  Store store = Store::create(fresh_store("no-trajectories"), study);
  TaskResult r = test::result_for(test::make_study(), study.tasks[0]);
  EXPECT_THROW(store.commit_tasks(std::span(&r, 1)), std::invalid_argument);
  r.trajectory = {};
  store.commit_tasks(std::span(&r, 1));
  EXPECT_EQ(store.trajectory(r.task_id).samples, 0u);
  EXPECT_FALSE(store.definition().keep_trajectories);
}

TEST(StoreRoundTrip, ReadOnlyStoresRefuseCommits) {
  StudyDefinition study = test::make_study();
  std::string path = fresh_store("read-only-commit");
  Store::create(path, study).close();
  Store store = Store::open(path, Store::Access::ReadOnly);
  TaskResult r = test::result_for(study, study.tasks[0]);
  EXPECT_FALSE(store.writable());
  EXPECT_THROW(store.commit_tasks(std::span(&r, 1)), std::logic_error);
}

TEST(StoreRoundTrip, CreateRefusesAnExistingFile) {
  StudyDefinition study = test::make_study();
  std::string path = fresh_store("exists");
  test::write_text(path, "precious");
  try {
    Store::create(path, study);
    FAIL() << "created over an existing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::read_text(path), "precious");
}

TEST(StoreRoundTrip, InconsistentDefinitionsAreInputErrors) {
  std::string dir = test::temp_dir("bad-definitions");
  auto refused = [&](StudyDefinition study, const std::string& expected) {
    try {
      Store::create(dir + "/s.h5", study);
      ADD_FAILURE() << "accepted: " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir + "/s.h5"));
  };
  StudyDefinition duplicate = test::make_study();
  duplicate.tasks[1].task_id = duplicate.tasks[0].task_id;
  refused(duplicate, "appears twice");
  StudyDefinition orphan = test::make_study();
  orphan.configs[0].level_id = "k999";
  refused(orphan, "k999");
  StudyDefinition long_id = test::make_study();
  long_id.levels[0].level_id = std::string(257, 'k');
  refused(long_id, "1 to 256 bytes");
  StudyDefinition same_grid_point = test::make_study();
  same_grid_point.tasks[1].displacement_m = same_grid_point.tasks[0].displacement_m;
  refused(same_grid_point, "same displacement");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 0) << "a temporary file was left behind";
}

// Two runs of one study, one interrupted and resumed with its batches in a
// different order, must store the same bits everywhere except timing data
// (here the wall times come from the same inputs, so they match as well).
TEST(StoreRoundTrip, InterruptedAndUninterruptedRunsStoreIdenticalResults) {
  StudyDefinition study = test::make_study();
  std::vector<TaskResult> tasks = test::results_for_tasks(study);
  std::vector<LevelResult> levels = test::results_for_levels(study);
  std::string straight = fresh_store("straight"), resumed = fresh_store("resumed");
  {
    Store a = Store::create(straight, study);
    a.commit_levels(levels);
    a.commit_tasks(tasks);
  }
  {
    Store b = Store::create(resumed, study);
    b.commit_levels(std::span(levels).subspan(1));
    commit_in_scrambled_batches(b, std::vector<TaskResult>(tasks.begin() + 7, tasks.end()), 4);
  }
  {
    Store b = Store::open(resumed, Store::Access::ReadWrite);
    b.commit_levels(std::span(levels).first(1));
    b.commit_tasks(std::span(tasks).first(7));
  }
  Store a = Store::open(straight, Store::Access::ReadOnly), b = Store::open(resumed, Store::Access::ReadOnly);
  for (const std::string& name : Store::table_names()) {
    Table ta = a.table(name), tb = b.table(name);
    ASSERT_EQ(ta.column_names(), tb.column_names()) << name;
    for (const std::string& column : ta.column_names()) {
      const Column& ca = ta.column(column);
      if (ca.kind == ColumnKind::Float64) EXPECT_TRUE(same_bits(ta.doubles(column), tb.doubles(column))) << name << "." << column;
      else EXPECT_TRUE(ca.values == tb.column(column).values) << name << "." << column;
    }
  }
  for (const TaskDefinition& t : study.tasks) expect_same_trajectory(a.trajectory(t.task_id), b.trajectory(t.task_id), t.task_id);
}

// More rows than one creation block (65,536): the progress callback hears of
// every block in order, from 0 to all rows, and every row reads back as planned
// and pending.
TEST(StoreCreation, ReportsProgressBlockByBlockAndWritesEveryRow) {
  test::StudyShape shape;
  shape.keep_trajectories = false;
  shape.displacements_m.clear();
  for (int i = 0; i < 11'000; ++i) shape.displacements_m.push_back(-0.5 + i * 1e-4);
  StudyDefinition study = test::make_study(shape);  // 2 models x 3 levels x 11,000 = 66,000 tasks
  ASSERT_GT(study.tasks.size(), std::size_t{1} << 16);
  std::vector<std::pair<std::uint64_t, std::uint64_t>> calls;
  std::string path = fresh_store("store-create-progress");
  Store store = Store::create(path, study, [&](std::uint64_t written, std::uint64_t total) { calls.emplace_back(written, total); });
  ASSERT_GE(calls.size(), 3u);
  EXPECT_EQ(calls.front().first, 0u);
  EXPECT_EQ(calls.back().first, study.tasks.size());
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_EQ(calls[i].second, study.tasks.size());
    if (i > 0) {
      EXPECT_GE(calls[i].first, calls[i - 1].first);
    }
  }
  std::vector<TaskRecord> tasks = store.tasks();
  ASSERT_EQ(tasks.size(), study.tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    ASSERT_EQ(tasks[i].definition.task_id, study.tasks[i].task_id) << i;
    ASSERT_EQ(tasks[i].definition.config_id, study.tasks[i].config_id) << i;
    ASSERT_EQ(tasks[i].definition.displacement_m, study.tasks[i].displacement_m) << i;
    ASSERT_EQ(tasks[i].state.status, RowStatus::Pending) << i;
    ASSERT_EQ(tasks[i].state.commit_count, 0) << i;
    ASSERT_TRUE(std::isnan(tasks[i].result.time_to_fall_s)) << i;
    ASSERT_EQ(tasks[i].result.error, "") << i;
  }
}

// A callback that throws abandons the creation: the exception passes through
// and neither the store nor its temporary file is left behind.
TEST(StoreCreation, AProgressCallbackThatThrowsLeavesNoFile) {
  struct Stop {};
  test::StudyShape shape;
  shape.keep_trajectories = false;
  shape.displacements_m.clear();
  for (int i = 0; i < 11'000; ++i) shape.displacements_m.push_back(-0.5 + i * 1e-4);
  StudyDefinition study = test::make_study(shape);
  std::string path = fresh_store("store-create-interrupted");
  EXPECT_THROW(Store::create(path, study,
                             [](std::uint64_t written, std::uint64_t) {
                               if (written > 0) throw Stop{};
                             }),
               Stop);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(std::filesystem::path(path).parent_path()));
}

}  // namespace
}  // namespace stancesweep::results
