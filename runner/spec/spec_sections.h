#pragma once
// One reader per section of a specification. Each takes the section's Fields,
// fills a section struct from its defaults, validates, and rejects unknown keys.
#include <filesystem>

#include "runner/spec/sweep_spec.h"
#include "runner/spec/toml_fields.h"

namespace stancesweep::spec {

ModelSection read_model_section(Fields model, const std::filesystem::path& spec_folder);
RigSection read_rig_section(Fields rig);
MusclesSection read_muscles_section(Fields muscles);
CoactivationSection read_coactivation_section(Fields coactivation);
PerturbationSection read_perturbation_section(Fields perturbation);
SimulationSection read_simulation_section(Fields simulation);
ControlSection read_control_section(Fields control);
OutputSection read_output_section(Fields output);

}  // namespace stancesweep::spec
