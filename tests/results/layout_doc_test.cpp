// schemas/results-layout.md documents every dataset and attribute a store holds.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <fmt/format.h>

#include <optional>
#include <set>

#include "results/h5/io.h"
#include "results/layout.h"
#include "results/store.h"
#include "tests/results/store_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

struct Names {
  std::set<std::string> datasets, groups;
};

herr_t add_name(hid_t group, const char* name, const H5L_info_t*, void* out) {
  H5O_info_t info;
  H5Oget_info_by_name(group, name, &info, H5P_DEFAULT);
  auto* names = static_cast<Names*>(out);
  (info.type == H5O_TYPE_DATASET ? names->datasets : names->groups).insert(name);
  return 0;
}

herr_t add_attribute(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

std::vector<std::string> attributes_of(hid_t file, const char* object) {
  std::vector<std::string> names;
  hid_t id = H5Oopen(file, object, H5P_DEFAULT);
  H5Aiterate2(id, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, add_attribute, &names);
  H5Oclose(id);
  return names;
}

TEST(LayoutDocument, NamesEveryDatasetAndAttributeOfAStore) {
  StudyDefinition study = test::make_study();  // with trajectories and muscle forces: every optional dataset
  for (std::size_t c = 0; c < study.configs.size(); ++c)  // and /posture
    study.postures.push_back({{-0.28, 0.0, 0.0}, {-0.28, 0.08, 0.0}, {"rad", "m", "rad"}, c % 2 == 0, 1943.6, 1528.1, "note"});
  std::string path = test::temp_dir("layout-doc") + "/study.h5";
  Store::create(path, study).close();
  std::string doc = test::read_text(test::source_path("schemas/results-layout.md"));
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  Names names;
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, add_name, &names);
  for (const std::string& attribute : attributes_of(file, "/")) EXPECT_NE(doc.find("`@" + attribute + "`"), std::string::npos) << attribute;
  for (const std::string& attribute : attributes_of(file, "study"))
    EXPECT_NE(doc.find("`study@" + attribute + "`"), std::string::npos) << attribute;
  for (const std::string& attribute : attributes_of(file, "trajectories"))
    if (attribute != layout::kUnitsAttribute && attribute != layout::kDescriptionAttribute) {
      EXPECT_NE(doc.find("`trajectories@" + attribute + "`"), std::string::npos) << attribute;
    }
  H5Fclose(file);
  EXPECT_GT(names.datasets.size(), 60u);
  for (const std::string& dataset : names.datasets) EXPECT_NE(doc.find("`" + dataset + "`"), std::string::npos) << dataset;
  for (const std::string& group : names.groups) EXPECT_NE(doc.find("## `" + group + "`"), std::string::npos) << group;
}

// The document's type column for a store column: "float64, m", "bool", "string[256]".
std::string documented_type(const layout::ColumnSpec& c) {
  switch (c.kind) {
    case ColumnKind::Float64: return c.unit.empty() ? "float64" : "float64, " + std::string(c.unit);
    case ColumnKind::Int64: return "int64";
    case ColumnKind::Bool: return "bool";
    case ColumnKind::String: return "string[" + std::to_string(c.string_bytes) + "]";
  }
  return "?";
}

TEST(LayoutDocument, ListsEveryColumnWithItsTypeAndUnit) {
  std::string doc = test::read_text(test::source_path("schemas/results-layout.md"));
  for (const layout::TableSpec* table : layout::row_tables())
    for (const layout::ColumnSpec& c : table->columns) {
      std::string row = fmt::format("| `{}/{}` | {} |", table->name, c.name, documented_type(c));
      EXPECT_NE(doc.find(row), std::string::npos) << row;
    }
}

std::optional<std::string> text_attribute(hid_t file, const std::string& object, const char* name) {
  hid_t id = H5Oopen(file, object.c_str(), H5P_DEFAULT);
  std::optional<std::string> value = h5::read_text_attribute(id, name);
  H5Oclose(id);
  return value;
}

TEST(StoreFormat2, EveryDatasetAndGroupHasUnitsAndADescription) {
  StudyDefinition study = test::make_study();
  std::string path = test::temp_dir("layout-attributes") + "/study.h5";
  Store::create(path, study).close();
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  Names names;
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, add_name, &names);
  std::set<std::string> objects = names.datasets;
  objects.insert(names.groups.begin(), names.groups.end());
  for (const std::string& object : objects) {
    std::optional<std::string> units = text_attribute(file, object, layout::kUnitsAttribute);
    std::optional<std::string> description = text_attribute(file, object, layout::kDescriptionAttribute);
    EXPECT_TRUE(units.has_value()) << object;
    ASSERT_TRUE(description.has_value()) << object;
    EXPECT_FALSE(description->empty()) << object;
  }
  EXPECT_EQ(text_attribute(file, "tasks/com_excursion_max_m", layout::kUnitsAttribute), "m");
  EXPECT_EQ(text_attribute(file, "tasks/time_to_fall", layout::kUnitsAttribute), "s");
  EXPECT_EQ(text_attribute(file, "tasks/stability_index", layout::kUnitsAttribute), "");
  EXPECT_EQ(text_attribute(file, "levels/target_stiffness_Nm_per_rad", layout::kUnitsAttribute), "Nm/rad");
  EXPECT_EQ(text_attribute(file, "trajectories/com", layout::kUnitsAttribute), "m");
  H5Fclose(file);
}

TEST(StoreFormat2, HasTheTargetJointStiffnessAndExcursionColumnsAndLongStatuses) {
  StudyDefinition study = test::make_study();
  study.levels[1].target_joint = "knee";
  std::string path = test::temp_dir("layout-format2") + "/study.h5";
  Store store = Store::create(path, study);
  LevelResult level;
  level.level_id = study.levels[1].level_id;
  level.ok = true;
  level.opt_status = "Maximum_Iterations_Exceeded (Ipopt: maximum iterations exceeded; the nearest feasible stiffness was kept)";
  level.activations.assign(study.muscle_names.size(), 0.5);
  store.commit_levels(std::span<const LevelResult>(&level, 1));
  EXPECT_EQ(store.metadata().format_version, layout::kFormatVersion);
  Table levels = store.table("levels");
  EXPECT_EQ(levels.strings("opt_status")[1], level.opt_status);  // longer than format 1's 64 bytes, not cut
  EXPECT_EQ(levels.strings("target_joint")[1], "knee");
  EXPECT_EQ(levels.doubles("target_stiffness_Nm_per_rad")[1], study.levels[1].target_stiffness_Nm_per_rad);
  for (const char* table : {"configs", "tasks", "overall"}) {
    Table t = store.table(table);
    EXPECT_NE(t.find("target_joint"), nullptr) << table;
    EXPECT_NE(t.find("target_stiffness_Nm_per_rad"), nullptr) << table;
    EXPECT_EQ(t.find("target_knee_stiffness"), nullptr) << table;
  }
  EXPECT_NE(store.table("tasks").find("com_excursion_max_m"), nullptr);
}

}  // namespace
}  // namespace stancesweep::results
