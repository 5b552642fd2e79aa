// The refinement of the displacement axis replayed on recorded S(D) profiles
// (core/refine/recorded_profile.h): per configuration, how many simulations the
// rule asks for (per direction), in how many rounds, what they cost in recorded
// wall time, and how far its refined overall stability lies from the profile's
// own integral, for given tolerances. A rule is measured on real physics in
// milliseconds; docs/performance.md, "Refinement of the displacement axis".
//
//   build/tools/bench/refinement_replay PROFILE.csv... [--margin-tolerance M]
//       [--os-tolerance M] [--grid FROM:TO:STEP]
//
// PROFILE.csv: `stancesweep query STORE --table tasks --columns config_id,displacement,status,
// time_to_fall,stability_index,fell,sim_wall_time --format csv` of dense sweeps (several files or
// queries one after another are joined). Default grid: the thesis protocol's -0.5:0.5:0.05.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/refine/recorded_profile.h"

namespace {

using namespace stancesweep::refine;

double number_argument(const std::string& option, const char* text) {
  char* end = nullptr;
  double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) throw std::invalid_argument(option + ": '" + text + "' is not a number");
  return v;
}

std::vector<double> grid_of(const std::string& spec) {
  std::size_t a = spec.find(':'), b = spec.rfind(':');
  if (a == std::string::npos || a == b) throw std::invalid_argument("--grid: expected FROM:TO:STEP, got '" + spec + "'");
  double from = number_argument("--grid", spec.substr(0, a).c_str()), to = number_argument("--grid", spec.substr(a + 1, b - a - 1).c_str()),
         step = number_argument("--grid", spec.substr(b + 1).c_str());
  if (!(step > 0) || to < from) throw std::invalid_argument("--grid: expected FROM <= TO and STEP > 0");
  std::vector<double> g;
  for (long k = 0; from + k * step <= to + 1e-9; ++k) g.push_back(on_lattice(from + k * step));
  return g;
}

}  // namespace

int main(int argc, char** argv) try {
  Tolerances t;
  std::vector<double> grid = grid_of("-0.5:0.5:0.05");
  std::map<std::string, RecordedProfile> profiles;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": a value is missing");
      return argv[++i];
    };
    if (a == "--margin-tolerance") t.margin_m = number_argument(a, value());
    else if (a == "--os-tolerance") t.os_m = number_argument(a, value());
    else if (a == "--grid") grid = grid_of(value());
    else if (a.starts_with("--")) throw std::invalid_argument("unknown option " + a);
    else files.push_back(a);
  }
  if (files.empty()) throw std::invalid_argument("no profile file (PROFILE.csv...)");
  for (const std::string& f : files) {
    std::ifstream in(f);
    if (!in) throw std::invalid_argument(f + ": cannot be read");
    for (auto& [config, profile] : read_recorded_profiles(in, f)) profiles.insert_or_assign(config, profile);
  }
  fmt::print("tolerances: margins {} m, overall stability {} m; grid {} .. {} m, {} points\n\n", t.margin_m, t.os_m, grid.front(),
             grid.back(), grid.size());
  fmt::print("| configuration | extra sims | forward / backward | rounds | recorded wall s | refined OS (m) | profile OS (m) | error (m) | estimate (m) |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|\n");
  std::size_t added = 0;
  double wall = 0.0;
  for (const auto& [config, profile] : profiles) {
    Replay r = replay(profile, grid, t);
    double exact = profile.overall(grid.front(), grid.back());
    fmt::print("| {} | {} | {} / {} | {} | {:.1f} | {:.6f} | {:.6f} | {:+.1e} | {:.1e} |\n", config, r.added, r.added_forward,
               r.added_backward, r.rounds, r.wall_time_s, r.assessment.overall_m, exact, r.assessment.overall_m - exact,
               r.assessment.error_estimate_m);
    added += r.added;
    wall += r.wall_time_s;
  }
  fmt::print("\n{} extra simulations, {:.2f} per configuration and direction, {:.1f} s of recorded simulation time\n", added,
             double(added) / (2.0 * double(profiles.size())), wall);
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "refinement_replay: {}\n", e.what());
  return 2;
}
