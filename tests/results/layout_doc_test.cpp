// schemas/results-layout.md documents every dataset and attribute a store holds.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <set>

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
  std::string path = test::temp_dir("layout-doc") + "/study.h5";
  Store::create(path, study).close();
  std::string doc = test::read_text(test::source_path("schemas/results-layout.md"));
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  Names names;
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, add_name, &names);
  for (const std::string& attribute : attributes_of(file, "/")) EXPECT_NE(doc.find("`@" + attribute + "`"), std::string::npos) << attribute;
  for (const std::string& attribute : attributes_of(file, "study"))
    EXPECT_NE(doc.find("`study@" + attribute + "`"), std::string::npos) << attribute;
  H5Fclose(file);
  EXPECT_GT(names.datasets.size(), 60u);
  for (const std::string& dataset : names.datasets) EXPECT_NE(doc.find("`" + dataset + "`"), std::string::npos) << dataset;
  for (const std::string& group : names.groups) EXPECT_NE(doc.find("## `" + group + "`"), std::string::npos) << group;
}

}  // namespace
}  // namespace stancesweep::results
