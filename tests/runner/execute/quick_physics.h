#pragma once
// The quick example's real physics for the execution tests: its specification
// with the test's overrides, the plan, and the compiled stance study built from
// the runner's settings, as `run` builds them.
#include <atomic>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/study/stance_study.h"
#include "runner/spec/spec_reader.h"
#include "runner/study_settings.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {

inline const std::atomic<bool> kNotCancelled{false};

struct QuickPhysics {
  explicit QuickPhysics(const std::vector<std::string>& overrides)
      : spec(spec::read_spec_file(source_path("examples/quick.toml"), overrides)),
        plan(plan::make_plan(spec)),
        physics(runner::variant_settings(spec), runner::study_model(spec), runner::muscle_models_used(plan)) {}
  const plan::Config& config(const char* id) const { return *plan::find_config(plan, id); }
  study::LevelOutcome optimise(const char* level_id) const { return physics.optimise(*plan::find_level(plan, level_id)); }

  spec::SweepSpec spec;
  plan::Plan plan;
  study::StancePhysics physics;
};

// `first`, then `then` (a later --set of the same key wins).
inline std::vector<std::string> followed_by(std::vector<std::string> first, std::initializer_list<const char*> then) {
  first.insert(first.end(), then.begin(), then.end());
  return first;
}

}  // namespace stancesweep::test
