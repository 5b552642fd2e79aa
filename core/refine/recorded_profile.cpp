#include "core/refine/recorded_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/refine/gauss_legendre.h"
#include "core/simulate/stability.h"

namespace stancesweep::refine {

namespace {

// Displacements closer than this are the same task (runner/plan/plan.h).
constexpr double kSameDisplacement_m = 1e-9;

// The integral of S over [a, b] with T linear in D between two falls after the move, by 4 panels
// of 5-point Gauss-Legendre: S(T) is smooth there, the rule's error far below 1e-12 m.
double integral_between_falls(const Sample& a, const Sample& b) {
  return (b.displacement_m - a.displacement_m) *
         gauss_legendre(0.0, 1.0, 4, [&](double f) { return simulate::stability_index(a.time_to_fall_s + f * (b.time_to_fall_s - a.time_to_fall_s)); });
}

// The fields of one CSV line, with RFC 4180 quoting ("a ""b"", c" is one field).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += line[++i];
      else if (c == '"') quoted = false;
      else fields.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

}  // namespace

RecordedProfile::RecordedProfile(std::vector<RecordedTask> tasks) : tasks_(std::move(tasks)) {
  if (tasks_.size() < 2) throw std::invalid_argument("recorded profile: fewer than two tasks");
  std::sort(tasks_.begin(), tasks_.end(),
            [](const RecordedTask& a, const RecordedTask& b) { return a.sample.displacement_m < b.sample.displacement_m; });
  for (std::size_t i = 1; i < tasks_.size(); ++i)
    if (tasks_[i].sample.displacement_m - tasks_[i - 1].sample.displacement_m < kSameDisplacement_m)
      throw std::invalid_argument("recorded profile: a displacement is recorded twice");
}

RecordedTask RecordedProfile::at(double d) const {
  if (!(d >= from_m() - kSameDisplacement_m && d <= to_m() + kSameDisplacement_m))
    throw std::out_of_range("recorded profile: displacement outside the recorded range");
  auto b = std::lower_bound(tasks_.begin(), tasks_.end(), d - kSameDisplacement_m,
                            [](const RecordedTask& t, double x) { return t.sample.displacement_m < x; });
  if (std::abs(b->sample.displacement_m - d) < kSameDisplacement_m) return *b;
  const RecordedTask& a = *(b - 1);
  double f = (d - a.sample.displacement_m) / (b->sample.displacement_m - a.sample.displacement_m);
  RecordedTask out = f < 0.5 ? a : *b;
  out.sample.displacement_m = d;
  out.wall_time_s = a.wall_time_s + f * (b->wall_time_s - a.wall_time_s);
  if (outcome_of(a.sample) == outcome_of(b->sample) && outcome_of(a.sample) == Outcome::FallsAfterMove) {
    out.sample.time_to_fall_s = a.sample.time_to_fall_s + f * (b->sample.time_to_fall_s - a.sample.time_to_fall_s);
    out.sample.stability_index = simulate::stability_index(out.sample.time_to_fall_s);
  }
  return out;
}

double RecordedProfile::overall(double from, double to) const {
  if (!(from >= from_m() - kSameDisplacement_m && to <= to_m() + kSameDisplacement_m && from <= to))
    throw std::out_of_range("recorded profile: integral outside the recorded range");
  // The answer is piecewise: between recorded neighbours, or between a recorded one and an end.
  std::vector<double> cuts{from};
  for (const RecordedTask& t : tasks_)
    if (t.sample.displacement_m > from && t.sample.displacement_m < to) cuts.push_back(t.sample.displacement_m);
  cuts.push_back(to);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    Sample a = at(cuts[i]).sample, b = at(cuts[i + 1]).sample;
    if (outcome_of(a) == outcome_of(b) && outcome_of(a) == Outcome::FallsAfterMove) {
      sum += integral_between_falls(a, b);
    } else if (outcome_of(a) == outcome_of(b)) {
      sum += (b.displacement_m - a.displacement_m) * a.stability_index;
    } else {
      // The answer switches halfway between the recorded neighbours around this piece.
      auto above = std::lower_bound(tasks_.begin(), tasks_.end(), b.displacement_m - kSameDisplacement_m,
                                    [](const RecordedTask& t, double x) { return t.sample.displacement_m < x; });
      double half = std::clamp(0.5 * ((above - 1)->sample.displacement_m + above->sample.displacement_m), a.displacement_m, b.displacement_m);
      sum += (half - a.displacement_m) * a.stability_index + (b.displacement_m - half) * b.stability_index;
    }
  }
  return sum;
}

std::map<std::string, RecordedProfile> read_recorded_profiles(std::istream& csv, const std::string& source) {
  static const std::vector<std::string> kNeeded{"config_id", "displacement", "time_to_fall", "stability_index", "fell", "sim_wall_time"};
  std::map<std::string, std::vector<RecordedTask>> tasks;
  std::vector<std::size_t> at(kNeeded.size());
  std::ptrdiff_t status = -1;
  std::string header;
  std::size_t header_fields = 0, line_number = 0;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(source + ":" + std::to_string(line_number) + ": " + what);
  };
  for (std::string line; std::getline(csv, line);) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> fields = csv_fields(line);
    if (header.empty() || line == header) {
      if (!header.empty()) continue;
      header = line;
      header_fields = fields.size();
      for (std::size_t k = 0; k < kNeeded.size(); ++k) {
        auto it = std::find(fields.begin(), fields.end(), kNeeded[k]);
        if (it == fields.end()) fail("no column " + kNeeded[k] + " in the header (expected the columns of `stancesweep query --table tasks --format csv`)");
        at[k] = static_cast<std::size_t>(it - fields.begin());
      }
      auto it = std::find(fields.begin(), fields.end(), "status");
      status = it == fields.end() ? -1 : it - fields.begin();
      continue;
    }
    if (fields.size() != header_fields) fail("expected " + std::to_string(header_fields) + " fields, found " + std::to_string(fields.size()));
    if (status >= 0 && fields[static_cast<std::size_t>(status)] != "done") continue;
    auto number = [&](std::size_t k) {
      const std::string& text = fields[at[k]];
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != text.size() || text.empty()) fail(kNeeded[k] + " '" + text + "' is not a number");
      return v;
    };
    const std::string& fell = fields[at[4]];
    if (fell != "true" && fell != "false") fail("fell '" + fell + "' is not true or false");
    RecordedTask t{{number(1), number(3), number(2), fell == "true"}, number(5)};
    if (!std::isfinite(t.sample.displacement_m)) fail("displacement is not finite");
    std::vector<RecordedTask>& of = tasks[fields[at[0]]];
    bool seen = std::any_of(of.begin(), of.end(), [&](const RecordedTask& r) {
      return std::abs(r.sample.displacement_m - t.sample.displacement_m) < kSameDisplacement_m;
    });
    if (!seen) of.push_back(t);
  }
  if (header.empty()) fail("no header line");
  std::map<std::string, RecordedProfile> out;
  for (auto& [config, list] : tasks) {
    if (list.size() < 2) fail("configuration " + config + " has fewer than two done tasks");
    out.emplace(config, RecordedProfile(std::move(list)));
  }
  return out;
}

Replay replay(const RecordedProfile& profile, std::span<const double> grid, const Tolerances& tolerances, int max_rounds) {
  Replay r;
  std::vector<double> tried;
  for (double d : grid) {
    r.samples.push_back(profile.at(d).sample);
    tried.push_back(d);
  }
  for (; r.rounds < max_rounds; ++r.rounds) {
    std::vector<double> next = next_displacements(r.samples, tried, tolerances);
    if (next.empty()) break;
    for (double d : next) {
      RecordedTask t = profile.at(d);
      r.samples.push_back(t.sample);
      tried.push_back(d);
      r.wall_time_s += t.wall_time_s;
      ++(d > 0 ? r.added_forward : r.added_backward);
    }
    r.added += next.size();
  }
  r.assessment = assess(r.samples);
  return r;
}

}  // namespace stancesweep::refine
