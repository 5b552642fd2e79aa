// Progress: the snapshot's rate and ETA, the JSON fields, the live line.
#include "runner/execute/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

namespace stancesweep::test {
namespace {

execute::ProgressSnapshot halfway() {
  // 4 of 10 session tasks committed in 2 s: 2 tasks/s, 6 left, ETA 3 s.
  return execute::make_snapshot(2.0, {3, 2, 0, 1}, {100, 60, 35, 5}, 10, 4);
}

TEST(Progress, RateAndEtaComeFromThisSessionsCommits) {
  execute::ProgressSnapshot s = halfway();
  EXPECT_DOUBLE_EQ(s.tasks_per_s, 2.0);
  ASSERT_TRUE(s.eta_s.has_value());
  EXPECT_DOUBLE_EQ(*s.eta_s, 3.0);
  EXPECT_FALSE(execute::make_snapshot(1.0, {}, {}, 10, 0).eta_s.has_value());
}

TEST(Progress, JsonHasTheDocumentedFields) {
  nlohmann::json j = nlohmann::json::parse(execute::progress_json(halfway(), "progress"));
  EXPECT_EQ(j["event"], "progress");
  EXPECT_DOUBLE_EQ(j["elapsed_s"].get<double>(), 2.0);
  EXPECT_EQ(j["levels"]["total"], 3);
  EXPECT_EQ(j["levels"]["done"], 2);
  EXPECT_EQ(j["levels"]["failed"], 1);
  EXPECT_EQ(j["levels"]["pending"], 0);
  EXPECT_EQ(j["tasks"]["total"], 100);
  EXPECT_EQ(j["tasks"]["done"], 60);
  EXPECT_EQ(j["tasks"]["pending"], 35);
  EXPECT_EQ(j["tasks"]["failed"], 5);
  EXPECT_EQ(j["session_tasks"]["planned"], 10);
  EXPECT_EQ(j["session_tasks"]["committed"], 4);
  EXPECT_DOUBLE_EQ(j["tasks_per_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["eta_s"].get<double>(), 3.0);
  EXPECT_FALSE(j.contains("outcome"));
  nlohmann::json summary = nlohmann::json::parse(execute::progress_json(execute::make_snapshot(1.0, {}, {}, 10, 0), "summary", "interrupted"));
  EXPECT_EQ(summary["outcome"], "interrupted");
  EXPECT_TRUE(summary["eta_s"].is_null());
}

TEST(Progress, TheLiveLineShowsStagesRateEtaAndFailures) {
  EXPECT_EQ(execute::progress_text(halfway()), "levels 3/3 (1 failed) | tasks 65/100 (5 failed) | 2.0 tasks/s | ETA 3 s");
  execute::ProgressSnapshot long_run = execute::make_snapshot(10.0, {1, 1, 0, 0}, {9000, 100, 8900, 0}, 9000, 100);
  EXPECT_EQ(execute::progress_text(long_run), "levels 1/1 | tasks 100/9000 | 10.0 tasks/s | ETA 14 min 50 s");
}

std::vector<nlohmann::json> lines_of(std::FILE* file) {
  std::rewind(file);
  std::vector<nlohmann::json> lines;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, file)) lines.push_back(nlohmann::json::parse(buffer));
  return lines;
}

// A file is not a terminal: JSON lines, at most one a second, then the summary.
TEST(Progress, OffATerminalItWritesAJsonLineASecondAndASummary) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  auto reporter = execute::make_progress_reporter(file);
  for (double t : {0.0, 0.3, 0.9, 1.0, 1.5, 2.2}) reporter->update(execute::make_snapshot(t, {}, {}, 10, 1));
  reporter->finish(execute::make_snapshot(2.5, {}, {}, 10, 10), "finished");
  std::vector<nlohmann::json> lines = lines_of(file);
  std::fclose(file);
  ASSERT_EQ(lines.size(), 4u);  // at 0, 1.0 and 2.2 s, then the summary
  EXPECT_DOUBLE_EQ(lines[1]["elapsed_s"].get<double>(), 1.0);
  EXPECT_EQ(lines[3]["event"], "summary");
  EXPECT_EQ(lines[3]["outcome"], "finished");
}

}  // namespace
}  // namespace stancesweep::test
