#pragma once
// A recorded S(D) profile: the tasks of a dense sweep of one configuration (each
// displacement with its time to fall, outcome and simulation wall time), standing
// in for the physics when the refinement rule is replayed on it
// (tools/bench/refinement_replay, tests/core/refine). A refinement rule is then
// measured on real physics in milliseconds instead of hours: how many simulations
// it asks for, what they would cost, and how far its overall stability lies from
// the profile's.
//
// At a recorded displacement the profile answers with the recording; between two
// recorded ones with the time to fall interpolated linearly in D when both have
// the same outcome, otherwise with the nearer one's (the outcome changes
// somewhere between them). Its overall stability is the integral of that answer.
#include <cstddef>
#include <istream>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "core/refine/displacement_refinement.h"

namespace stancesweep::refine {

struct RecordedTask {
  Sample sample;
  double wall_time_s = 0.0;  // what simulating it took
};

class RecordedProfile {
 public:
  // Tasks in any order, each displacement once (std::invalid_argument otherwise), at least two.
  explicit RecordedProfile(std::vector<RecordedTask> tasks);

  // The answer at D (std::out_of_range outside the recorded displacements).
  RecordedTask at(double displacement_m) const;
  // The integral of at(D).sample.stability_index over [from_m, to_m] (m), inside the recorded range.
  double overall(double from_m, double to_m) const;
  double from_m() const { return tasks_.front().sample.displacement_m; }
  double to_m() const { return tasks_.back().sample.displacement_m; }

 private:
  std::vector<RecordedTask> tasks_;  // by displacement
};

// Profiles by configuration id from the CSV text of `stancesweep query STORE --table tasks
// --format csv` with at least the columns config_id, displacement, time_to_fall, stability_index,
// fell and sim_wall_time (any order; others ignored; rows whose status is not done skipped when
// there is a status column). Several queries' outputs may follow one another: a repeated header
// line starts the next, and a displacement recorded twice for a configuration is kept once.
// std::invalid_argument naming `source`, the line and what was expected on a malformed line.
std::map<std::string, RecordedProfile> read_recorded_profiles(std::istream& csv, const std::string& source);

// The refinement rounds of one configuration replayed on a profile: from the grid's samples,
// next_displacements() until it proposes nothing (or max_rounds), each proposal answered by the
// profile, as a sweep would simulate them.
struct Replay {
  std::vector<Sample> samples;  // grid and refinement
  std::size_t added = 0;        // refinement simulations
  std::size_t added_forward = 0, added_backward = 0;
  int rounds = 0;
  double wall_time_s = 0.0;  // the recorded cost of the refinement simulations
  Assessment assessment;     // over every sample
};
Replay replay(const RecordedProfile& profile, std::span<const double> grid, const Tolerances& tolerances, int max_rounds = 100);

}  // namespace stancesweep::refine
