// The rooms' include rules (docs/architecture.md): core/ includes only core/;
// results/ includes no runner/ and, of core/, only what it stores or draws.
// Read from the source tree, so a new include that breaks a rule fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

namespace fs = std::filesystem;

struct Include {
  std::string file;    // relative to the source tree
  std::string target;  // as written between the quotes
};

// Every project include ("...") of the C++ files under `room`; with `system`,
// the <...> ones as well.
std::vector<Include> includes_of(const std::string& room, bool system = false) {
  const fs::path root = source_path("");
  const std::regex include(system ? R"re(^\s*#\s*include\s*["<]([^">]+)[">])re" : R"re(^\s*#\s*include\s*"([^"]+)")re");
  std::vector<Include> out;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(root / room)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
    std::ifstream in(e.path());
    std::smatch m;
    for (std::string line; std::getline(in, line);)
      if (std::regex_search(line, m, include)) out.push_back({fs::relative(e.path(), root).string(), m[1].str()});
  }
  return out;
}

bool starts_with_any(const std::string& s, const std::vector<std::string>& prefixes) {
  for (const std::string& p : prefixes)
    if (s.starts_with(p)) return true;
  return false;
}

TEST(IncludeRules, CoreIncludesOnlyCore) {
  std::vector<Include> all = includes_of("core");
  ASSERT_GT(all.size(), 100u);  // the scan found the tree
  for (const Include& i : all) EXPECT_TRUE(i.target.starts_with("core/")) << i.file << " includes " << i.target;
}

TEST(IncludeRules, ResultsIncludesNoRunnerAndOfCoreOnlyWhatItStoresOrDraws) {
  // The metric types and their descriptor tables, the refinement and overall
  // stability it derives, and the trajectory type it stores.
  const std::vector<std::string> allowed{"results/", "core/common/", "core/refine/", "core/optimize/level_metrics.h",
                                         "core/simulate/task_metrics.h", "core/simulate/trajectory.h"};
  std::vector<Include> all = includes_of("results");
  ASSERT_GT(all.size(), 50u);
  for (const Include& i : all) EXPECT_TRUE(starts_with_any(i.target, allowed)) << i.file << " includes " << i.target;
}

TEST(IncludeRules, TheReportReadsTheStoreOnlyNeverTheModelOrSimbody) {
  // The muscle groups come from the store; posing the model is core's (core/study/muscle_groups.h).
  const std::vector<std::string> forbidden{"core/model/", "core/multibody/", "core/path/", "core/rig/", "core/study/",
                                           "core/common/simbody.h", "Simbody.h", "SimTK", "simbody/"};
  std::vector<Include> all = includes_of("results/report", true);
  ASSERT_GT(all.size(), 20u);
  for (const Include& i : all) EXPECT_FALSE(starts_with_any(i.target, forbidden)) << i.file << " includes " << i.target;
}

TEST(IncludeRules, CoreStudyKnowsNoSpecificationOrPlan) {
  for (const Include& i : includes_of("core/study"))
    EXPECT_FALSE(i.target.starts_with("runner/")) << i.file << " includes " << i.target;
}

}  // namespace
}  // namespace stancesweep::test
