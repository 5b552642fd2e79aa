#include "runner/spec/spec_reader.h"

#include <toml++/toml.h>

#include <filesystem>
#include <fstream>

#include "core/common/input_error.h"
#include "runner/spec/canonical_toml.h"
#include "runner/spec/input_limits.h"
#include "runner/spec/overrides.h"
#include "runner/spec/sha256.h"
#include "runner/spec/spec_sections.h"

namespace stancesweep::spec {

namespace fs = std::filesystem;

namespace {

toml::table parse_toml(const std::string& text, const std::string& display_name) {
  try {
    return toml::parse(std::string_view(text), std::string_view(display_name));
  } catch (const toml::parse_error& e) {
    throw InputError({display_name, static_cast<int>(e.source().begin.line), ""}, "not valid TOML: " + std::string(e.description()));
  }
}

fs::path spec_folder(const std::string& display_name) {
  fs::path folder = fs::path(display_name).parent_path();
  return folder.empty() ? fs::current_path() : folder;
}

void read_sections(const toml::table& root_table, const std::string& display_name, SweepSpec& spec) {
  Fields root(&root_table, "", display_name);
  Fields model = root.section("model"), rig = root.section("rig"), muscles = root.section("muscles");
  Fields coactivation = root.section("coactivation"), perturbation = root.section("perturbation");
  Fields simulation = root.section("simulation"), output = root.section("output");
  // Unknown sections first: a misspelt [perturbaton] explains its missing keys.
  root.finish();
  spec.model = read_model_section(model, spec_folder(display_name));
  spec.rig = read_rig_section(rig);
  spec.muscles = read_muscles_section(muscles);
  spec.coactivation = read_coactivation_section(coactivation);
  spec.perturbation = read_perturbation_section(perturbation);
  spec.simulation = read_simulation_section(simulation);
  spec.output = read_output_section(output);
}

}  // namespace

SweepSpec read_spec_text(const std::string& text, const std::string& display_name, const std::vector<std::string>& overrides) {
  check_spec_text(text, display_name);
  for (const std::string& o : overrides) check_override_text(o);
  toml::table root = parse_toml(text, display_name);
  apply_overrides(root, overrides);
  SweepSpec spec;
  read_sections(root, display_name, spec);
  spec.source_file = display_name;
  spec.source_text = text;
  spec.overrides = overrides;
  spec.effective_toml = canonical_toml(spec_to_table(spec));
  spec.sha256 = sha256_hex(spec.effective_toml);
  return spec;
}

SweepSpec read_spec_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, ""}, "cannot read the specification file");
  // One byte more than a specification may have is enough to refuse a larger one
  // (or an endless file such as /dev/zero) without reading it all.
  std::string text(kMaxSpecBytes + 1, '\0');
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  if (in.bad()) throw InputError({path, 0, ""}, "cannot read the specification file");
  return read_spec_text(text, path, overrides);
}

}  // namespace stancesweep::spec
