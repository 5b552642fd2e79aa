// schemas/sweep.schema.json describes what the reader accepts: every example, and
// every canonical text the reader writes, validates against it (with Debian's
// python3-jsonschema, a 2020-12 validator), and malformed specifications are
// rejected by the schema and by the reader alike.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/common/input_error.h"
#include "runner/spec/spec_reader.h"
#include "tests/runner/spec/spec_texts.h"

namespace stancesweep::spec {
namespace {

namespace fs = std::filesystem;

struct SchemaVerdict {
  int exit_code = -1;  // schema_check.py: 0 valid, 1 invalid, 2 could not check
  std::string report;
};

SchemaVerdict check_against_schema(const std::string& toml_file) {
  std::string report_file = test::temp_dir("schema-report") + "/report.txt";
  std::string command = "/usr/bin/python3 '" + test::source_path("tests/runner/spec/schema_check.py") + "' '" +
                        test::source_path("schemas/sweep.schema.json") + "' '" + toml_file + "' >'" + report_file + "' 2>&1";
  int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, test::read_text(report_file)};
}

std::string write_spec(const std::string& name, const std::string& text) {
  std::string path = test::temp_dir("schema-specs") + "/" + name + ".toml";
  test::write_text(path, text);
  return path;
}

std::vector<fs::path> example_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(test::source_path("examples")))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  return files;
}

TEST(Schema, EveryExampleValidates) {
  std::vector<fs::path> examples = example_files();
  ASSERT_GE(examples.size(), 2u);
  for (const fs::path& example : examples) {
    SchemaVerdict verdict = check_against_schema(example.string());
    EXPECT_EQ(verdict.exit_code, 0) << example << "\n" << verdict.report;
  }
}

// The canonical text holds every key the reader knows, so this proves the schema
// knows them all, with the types the reader writes.
TEST(Schema, EveryCanonicalTextValidates) {
  std::vector<SweepSpec> specs{read_spec_text(test::minimal_spec_text(), "minimal.toml"), read_spec_text(test::full_spec_text(), "full.toml"),
                               read_spec_text(test::minimal_spec_text(), "axes.toml",
                                              {"rig.contact.stiffness={start = 1e7, stop = 3e7, step = 1e7}", "muscles.tendon=[\"rigid\", \"compliant\"]",
                                               "coactivation.max_iterations=[100, 200]", "model.posture_overrides.knee_angle_r=[-10, -20]"})};
  for (const fs::path& example : example_files())
    specs.push_back(read_spec_file(example.string(), {"model.file=" + test::reference_model_file()}));
  for (const SweepSpec& spec : specs) {
    SchemaVerdict verdict = check_against_schema(write_spec("effective", spec.effective_toml));
    EXPECT_EQ(verdict.exit_code, 0) << spec.source_file << "\n" << spec.effective_toml << verdict.report;
  }
}

struct Malformed {
  const char* what;
  std::string section_text;  // appended to the minimal specification
};

std::vector<Malformed> malformed_specs() {
  return {
      {"unknown section", "[simulaton]\nt_end_s = 2\n"},
      {"unknown key", "[simulation]\nt_end = 2\n"},
      {"wrong type", "[simulation]\nt_end_s = \"two\"\n"},
      {"zero end time", "[simulation]\nt_end_s = 0\n"},
      {"a table where none belongs", "[perturbation.extra]\nvalue = 1\n"},
      {"unknown integrator", "[simulation]\nintegrator = \"rk4\"\n"},
      {"unknown muscle model", "[muscles]\nmodels = [\"hill\", \"srz\"]\n"},
      {"empty muscle model list", "[muscles]\nmodels = []\n"},
      {"empty level list", "[coactivation]\nlevels_Nm_per_rad = []\n"},
      {"non-positive level", "[coactivation]\nlevels_Nm_per_rad = [0, 300]\n"},
      {"zero range step", "[coactivation]\nlevels_Nm_per_rad = {start = 150, stop = 900, step = 0}\n"},
      {"range without stop", "[coactivation]\nlevels_Nm_per_rad = {start = 150, step = 50}\n"},
      {"range with an extra key", "[coactivation]\nlevels_Nm_per_rad = {start = 150, stop = 900, step = 50, count = 16}\n"},
      {"repeated level", "[coactivation]\nlevels_Nm_per_rad = [300, 300]\n"},
      {"fractional iteration count", "[coactivation]\nmax_iterations = 10.5\n"},
      {"activation bound of 1", "[coactivation]\nmin_activation = 1.0\n"},
      {"vector of two", "[rig.bushings.knee]\nrotational_stiffness_Nm_per_rad = [1, 2]\n"},
      {"negative stiffness", "[rig.contact]\nstiffness = -1\n"},
      {"sphere without location", "[[rig.contact.spheres]]\nname = \"heel\"\nbody = \"calcn_r\"\n"},
      {"a boolean as a string", "[output]\ntrajectories = \"yes\"\n"},
      {"a posture override that is not a number", "[model.posture_overrides]\nknee_angle_r = \"bent\"\n"},
  };
}

TEST(Schema, MalformedSpecificationsAreRejectedBySchemaAndReader) {
  for (const Malformed& m : malformed_specs()) {
    std::string text = test::minimal_spec_text() + "\n" + m.section_text;
    SchemaVerdict verdict = check_against_schema(write_spec("malformed", text));
    EXPECT_EQ(verdict.exit_code, 1) << m.what << ": the schema accepted\n" << text << verdict.report;
    EXPECT_THROW(read_spec_text(text, "malformed.toml"), InputError) << m.what;
  }
}

TEST(Schema, ASpecWithoutModelOrDisplacementsIsRejected) {
  for (const char* text : {"[perturbation]\ndisplacements_m = [0.1]\n", "[model]\nfile = \"m.osim\"\n"}) {
    SchemaVerdict verdict = check_against_schema(write_spec("incomplete", text));
    EXPECT_EQ(verdict.exit_code, 1) << text << verdict.report;
    EXPECT_THROW(read_spec_text(text, "incomplete.toml"), InputError) << text;
  }
}

}  // namespace
}  // namespace stancesweep::spec
