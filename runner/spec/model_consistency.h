#pragma once
// Checks of a specification that need its model: names it uses must exist there.
// `validate` runs them after reading the model; messages name the dotted key.
#include "core/model/model.h"
#include "runner/spec/sweep_spec.h"

namespace stancesweep::spec {

// Every [model.posture_overrides] name is a coordinate of the model and every
// [[rig.contact.spheres]] body is a body of it; otherwise an InputError.
void check_spec_against_model(const SweepSpec& spec, const model::Model& model);

}  // namespace stancesweep::spec
