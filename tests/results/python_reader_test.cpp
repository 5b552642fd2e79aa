// tools/python/stancesweep_store.py reads a store these tests wrote, with
// Debian's python3-h5py and python3-pandas, while a writer holds the store.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "results/layout.h"
#include "results/store.h"
#include "tests/results/store_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

using Json = nlohmann::json;

// NaN becomes null; other doubles keep their bits through JSON's shortest form.
Json number(double v) { return std::isnan(v) ? Json(nullptr) : Json(v); }

template <typename T>
Json column(const std::vector<T>& values) {
  Json out = Json::array();
  for (const T& v : values) {
    if constexpr (std::is_same_v<T, double>) out.push_back(number(v));
    else out.push_back(v);
  }
  return out;
}

Json expected_table(const Table& t, const std::vector<std::string>& checked) {
  Json out{{"columns", t.column_names()}, {"rows", t.rows()}, {"values", Json::object()}};
  for (const std::string& name : checked) {
    const Column& c = t.column(name);
    if (c.kind == ColumnKind::Float64) out["values"][name] = column(t.doubles(name));
    else if (c.kind == ColumnKind::String) out["values"][name] = column(t.strings(name));
    else if (c.kind == ColumnKind::Bool) out["values"][name] = Json(std::vector<bool>(t.ints(name).begin(), t.ints(name).end()));
    else out["values"][name] = column(t.ints(name));
  }
  return out;
}

Json expected_trajectory(const StudyDefinition& study, std::int64_t task_id, const simulate::Trajectory& t) {
  const simulate::TrajectoryLayout& layout = study.trajectory_layout;
  return {{"task_id", task_id},
          {"samples", t.samples},
          {"coordinate_names", layout.coordinate_names},
          {"muscle_names", layout.muscle_names},
          {"max_bos_vertices", layout.max_bos_vertices},
          {"time", column(t.time_s)},
          {"q", column(t.q)},
          {"bos_vertices", t.bos_vertices},
          {"muscle_force", column(t.muscle_force_N)},
          {"contact_force", column(t.contact_force_N)}};
}

std::string foreign_hdf5_file(const std::string& dir) {
  std::string path = dir + "/other.h5";
  hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(H5Gcreate2(file, "tasks", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Fclose(file);
  return path;
}

TEST(PythonReader, ReadsEveryTableAndATrajectoryWhileAWriterHoldsTheStore) {
  std::string dir = test::temp_dir("python-reader");
  StudyDefinition study = test::make_study();
  std::string path = dir + "/study.h5";
  Store store = Store::create(path, study);
  store.commit_levels(test::results_for_levels(study));
  std::vector<TaskResult> tasks = test::results_for_tasks(study);
  tasks.resize(tasks.size() - 3);  // the last three stay pending
  store.commit_tasks(tasks);

  Json expected;
  expected["tables"]["configs"] = expected_table(store.table("configs"), {"config_id", "target_stiffness_Nm_per_rad", "is_base"});
  expected["tables"]["levels"] = expected_table(store.table("levels"), {"level_id", "status", "opt_status", "achieved_knee_stiffness"});
  expected["tables"]["tasks"] = expected_table(store.table("tasks"), {"task_id", "status", "stability_index", "fell", "error",
                                                                      "commit_count"});
  expected["tables"]["overall"] = expected_table(store.table("overall"), {"config_id", "overall_stability_normalized"});
  expected["tables"]["activations"] = expected_table(store.table("activations"), {"level_id", "soleus_r", "vasti_r"});
  expected["tables"]["tendon_forces"] = expected_table(store.table("tendon_forces"), {"gasmed_r"});
  std::int64_t pending = study.tasks.back().task_id;
  expected["trajectories"] = {expected_trajectory(study, tasks[4].task_id, tasks[4].trajectory),
                              expected_trajectory(study, pending, simulate::Trajectory{})};
  const Provenance& p = study.provenance;
  expected["metadata"] = {{"spec_sha256", p.spec_sha256}, {"spec_text", p.spec_text}, {"effective_toml", p.effective_toml},
                          {"overrides", p.overrides},     {"model_sha256", p.model_sha256}, {"tool_version", p.tool_version},
                          {"format_version", layout::kFormatVersion},          {"updated_utc", store.metadata().updated_utc}};
  const MuscleGroupsDefinition& g = study.muscle_groups;
  for (std::size_t l = 0; l < g.level_ids.size(); ++l)
    for (std::size_t k = 0; k < g.group_names.size(); ++k) expected["muscle_groups"][g.level_ids[l]][g.group_names[k]] = g.members(l, k, study.muscle_names);
  expected["foreign_file"] = foreign_hdf5_file(dir);
  expected["format_v1_store"] = test::source_path("tests/data/format_v1.h5");  // opened read-only
  expected["format_v2_store"] = test::source_path("tests/data/format_v2.h5");
  expected["format_v3_store"] = test::source_path("tests/data/format_v3.h5");
  test::write_text(dir + "/expected.json", expected.dump(1));

  std::string command = "PYTHONPATH='" + test::source_path("tools/python") + "' /usr/bin/python3 -B '" +
                        test::source_path("tests/results/store_reader_check.py") + "' '" + path + "' '" + dir +
                        "/expected.json' >'" + dir + "/out.txt' 2>&1";
  int status = std::system(command.c_str());
  EXPECT_EQ(status, 0) << test::read_text(dir + "/out.txt");
  EXPECT_NE(test::read_text(dir + "/out.txt").find("every check passed"), std::string::npos) << test::read_text(dir + "/out.txt");
  EXPECT_TRUE(store.writable()) << "the writer held the store throughout";
}

}  // namespace
}  // namespace stancesweep::results
