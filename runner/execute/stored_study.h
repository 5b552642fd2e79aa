#pragma once
// What `resume` checks before it continues a store: the specification read back
// from the store is the one it records, the model file is the one it was run
// with, a new specification only adds axis values, and the store's tables are
// the study this stancesweep plans. Each refusal is an InputError saying why.
#include <string>

#include "results/store_types.h"
#include "runner/spec/sweep_spec.h"

namespace stancesweep::execute {

// The store's effective TOML read back (a relative model path resolves against
// the folder of the recorded spec_file, as when the sweep started), refused if
// its SHA-256 is not the recorded one.
spec::SweepSpec stored_spec(const results::Provenance& stored, const std::string& store_path);

// The model file `spec` names has the SHA-256 the store recorded.
void require_same_model(const spec::SweepSpec& spec, const results::Provenance& stored, const std::string& store_path);

// `extended` equals `stored` except for added co-activation levels (the base
// level included), displacements, muscle models or values of the same generic
// axes; nothing removed.
void require_only_added_axis_values(const spec::SweepSpec& stored, const spec::SweepSpec& extended);

// The store holds exactly the levels, configurations and tasks of `planned`,
// with its muscles and trajectory layout.
void require_same_study(const results::StudyDefinition& in_store, const results::StudyDefinition& planned, const std::string& store_path);

}  // namespace stancesweep::execute
