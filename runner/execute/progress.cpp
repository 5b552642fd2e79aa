#include "runner/execute/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace stancesweep::execute {

namespace {

// A JSON line a second is plenty for a log, and little for a sweep of hours.
constexpr double kJsonInterval_s = 1.0;

nlohmann::ordered_json counts_json(const results::StageCounts& c) {
  return {{"total", c.total}, {"done", c.done}, {"failed", c.failed}, {"pending", c.pending}};
}

std::string stage_text(const char* stage, const results::StageCounts& c) {
  std::string text = fmt::format("{} {}/{}", stage, c.done + c.failed, c.total);
  if (c.failed > 0) text += fmt::format(" ({} failed)", c.failed);
  return text;
}

std::string duration_text(double seconds) {
  auto s = static_cast<long long>(std::llround(seconds));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02} s", s / 60, s % 60);
  return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
}

std::string counts_and_rate(const ProgressSnapshot& s) {
  return fmt::format("{} | {} | {:.1f} tasks/s", stage_text("levels", s.levels), stage_text("tasks", s.tasks), s.tasks_per_s);
}

// Redraws one line in place ("\r", clear to the end of the line).
class LiveLine final : public ProgressReporter {
 public:
  explicit LiveLine(std::FILE* out) : out_(out) {}
  void update(const ProgressSnapshot& snapshot) override {
    std::fputs(fmt::format("\r{}\x1b[K", progress_text(snapshot)).c_str(), out_);
    std::fflush(out_);
  }
  void finish(const ProgressSnapshot& snapshot, std::string_view outcome) override {
    std::fputs(fmt::format("\r{}: {} | {}\x1b[K\n", outcome, counts_and_rate(snapshot), duration_text(snapshot.elapsed_s)).c_str(), out_);
    std::fflush(out_);
  }

 private:
  std::FILE* out_;
};

class JsonLines final : public ProgressReporter {
 public:
  explicit JsonLines(std::FILE* out) : out_(out) {}
  void update(const ProgressSnapshot& snapshot) override {
    if (snapshot.elapsed_s < next_line_s_) return;
    next_line_s_ = snapshot.elapsed_s + kJsonInterval_s;
    write(progress_json(snapshot, "progress"));
  }
  void finish(const ProgressSnapshot& snapshot, std::string_view outcome) override { write(progress_json(snapshot, "summary", outcome)); }

 private:
  void write(const std::string& line) {
    std::fputs((line + "\n").c_str(), out_);
    std::fflush(out_);
  }
  std::FILE* out_;
  double next_line_s_ = 0.0;
};

}  // namespace

ProgressSnapshot make_snapshot(double elapsed_s, const results::StageCounts& levels, const results::StageCounts& tasks,
                               std::size_t session_tasks_planned, std::size_t session_tasks_committed) {
  ProgressSnapshot s{elapsed_s, levels, tasks, session_tasks_planned, session_tasks_committed, 0.0, std::nullopt};
  if (elapsed_s > 0) s.tasks_per_s = static_cast<double>(session_tasks_committed) / elapsed_s;
  if (s.tasks_per_s > 0) s.eta_s = static_cast<double>(session_tasks_planned - session_tasks_committed) / s.tasks_per_s;
  return s;
}

std::string progress_json(const ProgressSnapshot& s, std::string_view event, std::string_view outcome) {
  nlohmann::ordered_json j = {{"event", event},
                      {"elapsed_s", s.elapsed_s},
                      {"levels", counts_json(s.levels)},
                      {"tasks", counts_json(s.tasks)},
                      {"session_tasks", {{"planned", s.session_tasks_planned}, {"committed", s.session_tasks_committed}}},
                      {"tasks_per_s", s.tasks_per_s},
                      {"eta_s", s.eta_s ? nlohmann::ordered_json(*s.eta_s) : nlohmann::ordered_json(nullptr)}};
  if (!outcome.empty()) j["outcome"] = outcome;
  return j.dump();
}

std::string progress_text(const ProgressSnapshot& s) {
  return fmt::format("{} | ETA {}", counts_and_rate(s), s.eta_s ? duration_text(*s.eta_s) : "unknown");
}

std::unique_ptr<ProgressReporter> make_progress_reporter(std::FILE* out) {
  if (::isatty(::fileno(out))) return std::make_unique<LiveLine>(out);
  return std::make_unique<JsonLines>(out);
}

}  // namespace stancesweep::execute
