#pragma once
// The refinement of the displacement axis in a sweep (docs/running.md,
// "Refinement"): after the grid's tasks, rounds of tasks whose displacements
// core/refine chooses from the results committed so far, until every
// configuration's margins and refined overall stability meet the tolerances.
// A refinement task is an ordinary task (its id from configuration and
// displacement) with refined = true.
#include <vector>

#include "results/store.h"
#include "runner/plan/plan.h"
#include "runner/spec/sweep_spec.h"

namespace stancesweep::execute {

// `grid` plus the refinement tasks `in_store` holds for its configurations, so
// a resumed (or extended) study plans what its store has.
plan::Plan with_stored_refinement(const plan::Plan& grid, const results::StudyDefinition& in_store);

// The next round: for each configuration whose tasks are all committed, the
// displacements its results ask for (failed tasks count as tried, never as
// samples). Empty when refinement is off or every configuration is finished.
std::vector<plan::RefinementPoint> next_refinement_round(const plan::Plan& plan, const results::Store& store,
                                                         const spec::RefineSettings& settings);

}  // namespace stancesweep::execute
