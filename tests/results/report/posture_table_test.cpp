// The standing posture in the store (/posture, the query table `posture`) and
// in the report (results/report/posture_table.h): written through the real
// results::Store, read back, shown beside the specified posture.
#include "results/report/posture_table.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <string>

#include "results/layout.h"
#include "results/store.h"
#include "tests/results/report/report_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results::report {
namespace {

constexpr double kDeg = M_PI / 180.0;

// method.md 2.2's angles for every coordinate named so; the optimised posture
// moves hip flexion and the pelvis, the knee stays.
ConfigPosture posture_for(const std::vector<std::string>& coordinates, bool optimised) {
  ConfigPosture p;
  for (const std::string& c : coordinates) {
    const bool translation = c == "pelvis_tx" || c == "pelvis_ty" || c == "pelvis_tz";
    double specified = 0.0;
    if (c == "pelvis_tilt") specified = -1.2 * kDeg;
    if (c.rfind("hip_flexion", 0) == 0) specified = 6.8 * kDeg;
    if (c.rfind("knee_angle", 0) == 0) specified = -16 * kDeg;
    double standing = specified;
    if (c == "pelvis_tilt") standing = -6.86 * kDeg;
    if (c.rfind("hip_flexion", 0) == 0) standing = optimised ? 9.85 * kDeg : specified;
    if (c == "pelvis_ty") standing = 0.9229;
    p.specified_q.push_back(specified);
    p.q.push_back(standing);
    p.units.push_back(translation ? "m" : "rad");
  }
  p.optimised = optimised;
  if (optimised) {
    p.objective_specified_Nm2 = 1943.6;
    p.objective_Nm2 = 1528.1;
    p.note = "6 iterations; chosen: hip flexion, hip adduction";
  }
  return p;
}

TEST(PostureTable, TheStoreKeepsEachConfigurationsPostureAndTheReportShowsItBesideTheSpecifiedOne) {
  const std::string folder = test::temp_dir("posture-table");
  test::SyntheticStudy study = test::make_synthetic_study(folder, {{300}, "[0.0, 0.1]", false, ""});
  StudyDefinition& d = study.definition;
  if (d.coordinate_names.empty())  // the synthetic study keeps no coordinates without trajectories
    d.coordinate_names = {"pelvis_tilt", "pelvis_ty", "hip_flexion_r", "knee_angle_r", "mtp_angle_r"};
  d.muscle_groups = {};  // made for the synthetic study's own coordinates, not these
  for (const ConfigDefinition& c : d.configs) d.postures.push_back(posture_for(d.coordinate_names, c.muscle_model == "srs"));
  const std::string path = folder + "/posture.h5";
  Store::create(path, d).close();
  // Plain types only, for h5py and MATLAB: no compound, variable-length or enum datasets.
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  for (const char* name : {"specified", "standing", "difference", "optimised", "note", "coordinate_units", "config_id"}) {
    const std::string object = std::string(layout::kPostureGroup) + "/" + name;
    hid_t dataset = H5Dopen2(file, object.c_str(), H5P_DEFAULT);
    ASSERT_GE(dataset, 0) << object;
    hid_t type = H5Dget_type(dataset);
    const H5T_class_t type_class = H5Tget_class(type);
    EXPECT_TRUE(type_class == H5T_FLOAT || type_class == H5T_INTEGER || type_class == H5T_STRING) << object;
    if (type_class == H5T_STRING) {
      EXPECT_FALSE(H5Tis_variable_str(type)) << object;
    }
    H5Tclose(type);
    H5Dclose(dataset);
  }
  H5Fclose(file);

  // Read back exactly (the values are written once, at creation).
  const Store store = Store::open(path, Store::Access::ReadOnly);
  const StudyDefinition back = store.definition();
  ASSERT_EQ(back.postures.size(), d.configs.size());
  for (std::size_t r = 0; r < d.configs.size(); ++r) {
    EXPECT_EQ(back.postures[r].specified_q, d.postures[r].specified_q);
    EXPECT_EQ(back.postures[r].q, d.postures[r].q);
    EXPECT_EQ(back.postures[r].units, d.postures[r].units);
    EXPECT_EQ(back.postures[r].optimised, d.postures[r].optimised);
    EXPECT_EQ(back.postures[r].note, d.postures[r].note);
    EXPECT_TRUE(std::isnan(d.postures[r].objective_Nm2) ? std::isnan(back.postures[r].objective_Nm2)
                                                          : back.postures[r].objective_Nm2 == d.postures[r].objective_Nm2);
  }
  // The query table: one row per configuration and coordinate, the difference computed.
  const Table t = store.table("posture");
  ASSERT_EQ(t.rows(), d.configs.size() * d.coordinate_names.size());
  std::size_t found = 0;
  for (std::size_t row = 0; row < t.rows(); ++row)
    if (t.strings("coordinate")[row] == "pelvis_tilt") {
      ++found;
      EXPECT_EQ(t.strings("unit")[row], "rad");
      EXPECT_DOUBLE_EQ(t.doubles("difference")[row], -5.66 * kDeg);  // -6.86 - (-1.2) deg, to rounding
    }
  EXPECT_EQ(found, d.configs.size());

  // The report: one table per distinct posture, angles in degrees.
  const std::string html = posture_html(read_study_view(store));
  EXPECT_NE(html.find("<section id=\"posture\"><h2>Standing posture: specified vs optimised</h2>"), std::string::npos);
  EXPECT_NE(html.find("Configurations srs-base, srs-k300: optimised posture. Sum of squared joint torques 1943.6"), std::string::npos)
      << html;
  EXPECT_NE(html.find("Configurations hill-base, hill-k300: standing equilibrium (not optimised)"), std::string::npos) << html;
  EXPECT_NE(html.find("<tr><td class=\"text\">hip_flexion_r</td><td class=\"text\">deg</td><td>6.80</td><td>9.85</td><td>3.05</td></tr>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<tr><td class=\"text\">pelvis_ty</td><td class=\"text\">m</td><td>0.0000</td><td>0.9229</td><td>0.9229</td></tr>"),
            std::string::npos);
  EXPECT_EQ(html.find(">mtp_angle_r<"), std::string::npos);  // 0 in both: left out

  // A store without postures (the dry physics, older stores): no group, an empty table, no section.
  d.postures.clear();
  const std::string bare = folder + "/bare.h5";
  Store::create(bare, d).close();
  const Store without = Store::open(bare, Store::Access::ReadOnly);
  EXPECT_TRUE(without.definition().postures.empty());
  EXPECT_EQ(without.table("posture").rows(), 0u);
  EXPECT_EQ(posture_html(read_study_view(without)), "");
}

TEST(PostureTable, APostureCountThatDoesNotMatchTheConfigurationsIsRefused) {
  const std::string folder = test::temp_dir("posture-mismatch");
  test::SyntheticStudy study = test::make_synthetic_study(folder, {{300}, "[0.0]", false, ""});
  study.definition.postures.push_back(posture_for(study.definition.coordinate_names, false));
  EXPECT_THROW(Store::create(folder + "/bad.h5", study.definition), std::invalid_argument);
}

}  // namespace
}  // namespace stancesweep::results::report
