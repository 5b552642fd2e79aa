// `stancesweep export` (a task's trajectory as .mot, .sto or CSV) and
// `stancesweep export-model` (the stance model as .osim): files read back with
// our own readers and compared with the store.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/common/input_error.h"
#include "core/model/osim_reader.h"
#include "results/store.h"
#include "runner/cli/motion_file.h"
#include "tests/runner/execute/execute_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

std::string shell_quoted(const std::string& s) { return "'" + s + "'"; }

// A dry sweep with trajectories: 2 configurations x 3 displacements, hill only.
struct ExportStudy {
  std::string dir, spec, store;
};

const ExportStudy& dry_study() {
  static const ExportStudy s = [] {
    ExportStudy e;
    e.dir = temp_dir("export-dry");
    DryStudy study{{300}, {-0.1, 0.0, 0.1}, "[muscles]\nmodels = [\"hill\"]\n\n[output]\ntrajectories = true\n"};
    e.spec = write_dry_spec(e.dir, "study.toml", study);
    e.store = e.dir + "/store.h5";
    CommandResult r = run_stancesweep("run " + shell_quoted(e.spec) + " -o " + shell_quoted(e.store) + " --dry-physics --threads 2");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return e;
  }();
  return s;
}

results::TaskDefinition task_at(const results::Store& store, const std::string& config, double d) {
  for (const results::TaskDefinition& t : store.definition().tasks)
    if (t.config_id == config && std::abs(t.displacement_m - d) < 1e-12) return t;
  ADD_FAILURE() << "no task " << config << "@" << d;
  return {};
}

std::vector<std::string> lines_of(const std::string& text, std::size_t count) {
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string line; lines.size() < count && std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::size_t label_index(const cli::MotionTable& m, const std::string& label) {
  for (std::size_t i = 0; i < m.labels.size(); ++i)
    if (m.labels[i] == label) return i;
  ADD_FAILURE() << "no column " << label;
  return 0;
}

TEST(ExportCommand, MotWritesOpenSimsHeaderAndTheStoredTrajectoryInDegrees) {
  const ExportStudy& s = dry_study();
  std::string out = s.dir + "/k300.mot";
  CommandResult r = run_stancesweep("export " + shell_quoted(s.store) + " --task hill-k300@0.1 --format mot -o " + shell_quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;

  results::Store store = results::Store::open(s.store, results::Store::Access::ReadOnly);
  results::TaskDefinition task = task_at(store, "hill-k300", 0.1);
  simulate::Trajectory tr = store.trajectory(task.task_id);
  ASSERT_GT(tr.samples, 0u);
  const std::vector<std::string>& names = store.definition().trajectory_layout.coordinate_names;

  // The header structure OpenSim's Storage writes for a .mot: name, version,
  // nRows, nColumns (time included), inDegrees, endheader, then the labels.
  std::vector<std::string> head = lines_of(read_text(out), 7);
  ASSERT_EQ(head.size(), 7u);
  EXPECT_EQ(head[0], "hill-k300@0.1");
  EXPECT_EQ(head[1], "version=1");
  EXPECT_EQ(head[2], "nRows=" + std::to_string(tr.samples));
  EXPECT_EQ(head[3], "nColumns=" + std::to_string(names.size() + 2));
  EXPECT_EQ(head[4], "inDegrees=yes");
  EXPECT_EQ(head[5], "endheader");
  EXPECT_EQ(head[6].substr(0, 5), "time\t");

  cli::MotionTable m = cli::read_motion_file(out);
  ASSERT_EQ(m.rows.size(), tr.samples);
  ASSERT_EQ(m.labels.size(), names.size() + 2);
  EXPECT_EQ(m.labels.back(), "platform_tx");
  model::Model model = model::read_osim_file(source_path("models/gait2354.osim"));
  const std::size_t n = names.size();
  for (std::size_t i = 0; i < n; ++i) {
    const model::Coordinate& c = model.coordinates[*model.find_coordinate(names[i])];
    EXPECT_EQ(m.labels[i + 1], names[i]);
    double scale = c.motion == model::MotionType::Rotational ? 180.0 / M_PI : 1.0;
    for (std::size_t k = 0; k < tr.samples; ++k)
      // Written with 17 significant digits: only the degree conversion rounds (a few ulp).
      ASSERT_NEAR(m.rows[k][i + 1], tr.q[k * n + i] * scale, 1e-12 * std::max(1.0, std::abs(tr.q[k * n + i] * scale))) << names[i];
  }
  for (std::size_t k = 0; k < tr.samples; ++k) {
    EXPECT_EQ(m.rows[k][0], tr.time_s[k]);  // exact: 17 significant digits read back to the same double
    EXPECT_EQ(m.rows[k].back(), tr.platform_m[k]);
  }
}

TEST(ExportCommand, StoHoldsOpenSimStateNamesValuesAndSpeedsInRadians) {
  const ExportStudy& s = dry_study();
  std::string out = s.dir + "/base.sto";
  CommandResult r = run_stancesweep("export " + shell_quoted(s.store) + " --config hill-base --displacement -0.1 --format sto -o " + shell_quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  results::Store store = results::Store::open(s.store, results::Store::Access::ReadOnly);
  simulate::Trajectory tr = store.trajectory(task_at(store, "hill-base", -0.1).task_id);
  const std::vector<std::string>& names = store.definition().trajectory_layout.coordinate_names;
  const std::size_t n = names.size();

  cli::MotionTable m = cli::read_motion_file(out);
  EXPECT_FALSE(m.in_degrees);
  ASSERT_EQ(m.rows.size(), tr.samples);
  ASSERT_EQ(m.labels.size(), 2 * n + 2);
  std::size_t knee = label_index(m, "/jointset/knee_r/knee_angle_r/value");
  std::size_t knee_speed = label_index(m, "/jointset/knee_r/knee_angle_r/speed");
  std::size_t platform = label_index(m, "/jointset/platform_slider/platform_tx/value");
  std::size_t c = std::find(names.begin(), names.end(), "knee_angle_r") - names.begin();
  ASSERT_LT(c, n);
  for (std::size_t k = 0; k < tr.samples; ++k) {
    EXPECT_EQ(m.rows[k][knee], tr.q[k * n + c]);  // exact: SI values are written unconverted with 17 digits
    EXPECT_EQ(m.rows[k][knee_speed], tr.u[k * n + c]);
    EXPECT_EQ(m.rows[k][platform], tr.platform_m[k]);
  }
}

TEST(ExportCommand, CsvAndStdoutGiveTheMotsColumnsInSiUnits) {
  const ExportStudy& s = dry_study();
  CommandResult r = run_stancesweep("export " + shell_quoted(s.store) + " --task hill-base@0 --format csv -o -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  results::Store store = results::Store::open(s.store, results::Store::Access::ReadOnly);
  simulate::Trajectory tr = store.trajectory(task_at(store, "hill-base", 0.0).task_id);
  const std::vector<std::string>& names = store.definition().trajectory_layout.coordinate_names;
  std::istringstream in(r.out);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header.substr(0, 5 + names[0].size()), "time," + names[0]);
  EXPECT_EQ(header.substr(header.size() - 12), ",platform_tx");
  std::istringstream row(first);
  std::string cell;
  std::vector<double> values;
  while (std::getline(row, cell, ',')) values.push_back(std::stod(cell));
  ASSERT_EQ(values.size(), names.size() + 2);
  EXPECT_EQ(values[0], tr.time_s[0]);
  EXPECT_EQ(values[1], tr.q[0]);  // radians: no conversion in CSV
}

TEST(ExportCommand, NamesTheTaskItCannotFind) {
  const ExportStudy& s = dry_study();
  CommandResult r = run_stancesweep("export " + shell_quoted(s.store) + " --task hill-k300@0.3 -o " + shell_quoted(s.dir + "/x.mot"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no task at D = 0.3 m"), std::string::npos) << r.err;
  r = run_stancesweep("export " + shell_quoted(s.store) + " --task srs-k300@0.1 -o " + shell_quoted(s.dir + "/x.mot"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no configuration 'srs-k300'"), std::string::npos) << r.err;
  r = run_stancesweep("export " + shell_quoted(s.store) + " -o " + shell_quoted(s.dir + "/x.mot"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--task"), std::string::npos) << r.err;
}

TEST(MotionFile, RefusesAHeaderThatDisagreesWithItsRows) {
  const std::string good = "m\nversion=1\nnRows=2\nnColumns=2\ninDegrees=yes\nendheader\ntime\tq\n0\t1\n0.1\t2\n";
  EXPECT_EQ(cli::read_motion_text(good, "good.mot").rows.size(), 2u);
  EXPECT_THROW(cli::read_motion_text("m\nversion=1\nnRows=3\nnColumns=2\ninDegrees=yes\nendheader\ntime\tq\n0\t1\n", "rows.mot"),
               InputError);
  EXPECT_THROW(cli::read_motion_text("m\nnRows=1\nnColumns=2\nendheader\ntime\tq\n0\t1\n", "degrees.mot"), InputError);
  EXPECT_THROW(cli::read_motion_text("m\nnRows=1\nnColumns=2\ninDegrees=no\ntime\tq\n0\t1\n", "end.mot"), InputError);
}

// The real physics: the model stands on the platform at the sweep's posture,
// and every column of an exported motion is one of its coordinates.
TEST(ExportModelCommand, WritesTheStanceModelOnThePlatformThatTheMotionsDrive) {
  const ExportStudy& s = dry_study();
  std::string osim = s.dir + "/stance.osim";
  CommandResult r = run_stancesweep("export-model " + shell_quoted(s.spec) + " -o " + shell_quoted(osim));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  model::Model m = model::read_osim_file(osim);
  model::Model original = model::read_osim_file(source_path("models/gait2354.osim"));
  EXPECT_EQ(m.bodies.size(), original.bodies.size() + 1);
  ASSERT_TRUE(m.find_joint("platform_slider"));
  const model::Joint& slider = m.joints[*m.find_joint("platform_slider")];
  EXPECT_EQ(slider.type, model::JointType::Slider);
  EXPECT_EQ(m.bodies[slider.child_body].name, "platform");
  EXPECT_EQ(slider.parent_body, 0);
  // Every original joint still connects the same bodies (frame indices moved with the new body).
  for (const model::Joint& j : original.joints) {
    const model::Joint& k = m.joints[*m.find_joint(j.name)];
    EXPECT_EQ(m.bodies[k.parent_body].name, original.bodies[j.parent_body].name) << j.name;
    EXPECT_EQ(m.bodies[k.child_body].name, original.bodies[j.child_body].name) << j.name;
  }
  // Rig: 8 foot spheres and the platform's half-space, knee and back bushings, knee and lumbar limits.
  EXPECT_EQ(m.contact_geometries.size(), 9u);
  ASSERT_EQ(m.hunt_crossley_forces.size(), 1u);
  EXPECT_EQ(m.bushings.size(), 3u);
  EXPECT_EQ(m.coordinate_limits.size(), 3u);
  EXPECT_TRUE(m.coordinates[*m.find_coordinate("mtp_angle_r")].locked);
  // The standing posture: knees flexed about 16 deg (the stance preset), pelvis lowered onto the platform.
  EXPECT_NEAR(m.coordinates[*m.find_coordinate("knee_angle_r")].default_value, -16.0 * M_PI / 180.0, 1e-9);
  EXPECT_LT(m.coordinates[*m.find_coordinate("pelvis_ty")].default_value, 1.2);

  std::string mot = s.dir + "/for-model.mot";
  ASSERT_EQ(run_stancesweep("export " + shell_quoted(s.store) + " --task hill-base@0 -o " + shell_quoted(mot)).exit_code, 0);
  cli::MotionTable motion = cli::read_motion_file(mot);
  for (std::size_t i = 1; i < motion.labels.size(); ++i) EXPECT_TRUE(m.find_coordinate(motion.labels[i])) << motion.labels[i];
}

}  // namespace
}  // namespace stancesweep::test
