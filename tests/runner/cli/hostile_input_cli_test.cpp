// Hundreds of generated bad specifications and models, through the binary as a
// user would run it: each ends with exit code 2 and a message naming the key or
// element, never with a signal or a hang, and a refused `run` leaves no store
// (nor a temporary file) behind.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <random>
#include <vector>

#include <fmt/format.h>

#include "tests/support/test_paths.h"

namespace stancesweep {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;  // 128 + N: ended by signal N (137 also: killed by the time limit)
  std::string err;
};

// Under `timeout`: a command that hangs is killed after 120 s and counts as a failure.
Outcome run(const std::string& args, const std::string& folder) {
  std::string err_file = folder + "/stderr.txt";
  std::string command = fmt::format("timeout -s KILL 120 '{}' {} >/dev/null 2>'{}'", STANCESWEEP_EXECUTABLE, args, err_file);
  int status = std::system(command.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  o.err = test::read_text(err_file);
  return o;
}

std::string quoted(const std::string& path) { return "'" + path + "'"; }

// A specification as sections of key = value lines, written in this order.
using Spec = std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>>;

Spec base_spec() {
  return {{"model", {{"file", "\"" + test::source_path("models/gait2354.osim") + "\""}}},
          {"muscles", {{"models", "[\"hill\", \"srs\"]"}}},
          {"coactivation", {{"levels_Nm_per_rad", "[300, 600]"}, {"include_base", "true"}}},
          {"perturbation", {{"displacements_m", "{start = -0.2, stop = 0.2, step = 0.1}"}}},
          {"simulation", {{"t_end_s", "2.0"}, {"accuracy", "1e-6"}, {"output_rate_Hz", "50"}}}};
}

std::string text_of(const Spec& spec) {
  std::string out;
  for (const auto& [section, lines] : spec) {
    out += "[" + section + "]\n";
    for (const auto& [key, value] : lines) out += key + " = " + value + "\n";
    out += "\n";
  }
  return out;
}

Spec with(Spec spec, const std::string& section, const std::string& key, const std::string& value) {
  for (auto& [name, lines] : spec)
    if (name == section) {
      for (auto& line : lines)
        if (line.first == key) {
          line.second = value;
          return spec;
        }
      lines.emplace_back(key, value);
      return spec;
    }
  spec.push_back({section, {{key, value}}});
  return spec;
}

Spec without(Spec spec, const std::string& section, const std::string& key) {
  for (auto& [name, lines] : spec)
    if (name == section) std::erase_if(lines, [&](const auto& line) { return line.first == key; });
  return spec;
}

// Up to 4 KiB of random bytes.
std::string binary_garbage(std::mt19937& random) {
  std::string garbage(std::size_t(1 + random() % 4096), '\0');
  for (char& c : garbage) c = char(random() % 256);
  return garbage;
}

struct BadSpec {
  std::string label;
  std::string text;
  std::string named;  // the message must contain this (empty: exit 2 is enough)
};

std::vector<BadSpec> bad_specs() {
  std::vector<BadSpec> out;
  // Numeric keys, as (section, key, has a positive lower bound).
  const std::vector<std::tuple<std::string, std::string, bool>> numeric{
      {"simulation", "accuracy", true},           {"simulation", "max_step_s", true},
      {"simulation", "t_end_s", true},            {"simulation", "output_rate_Hz", true},
      {"simulation", "wall_clock_limit_s", true}, {"perturbation", "duration_s", true},
      {"rig.platform", "size_m", true},           {"rig.platform", "thickness_m", true},
      {"rig.contact", "stiffness", true},         {"rig.contact", "dissipation", false},
      {"rig.contact", "static_friction", false},  {"rig.contact", "viscous_friction", false},
      {"rig.contact", "transition_velocity", true}, {"rig.limits.knee", "transition_deg", true},
      {"rig.limits.knee", "damping_Nms_per_deg", false}, {"muscles", "srs_gamma", true},
      {"muscles", "srs_dissipation", false},      {"coactivation", "activation_exponent", true},
      {"coactivation", "reserve_penalty", true},  {"coactivation", "tolerance", true},
      {"coactivation", "min_activation", false},  {"coactivation", "max_iterations", true},
  };
  // A list of numbers is an axis, so the bad lists are those no axis can be.
  const std::vector<std::string> always_bad{"\"fast\"", "nan", "inf", "-inf", "1e308", "-1e308", "true",
                                            "[1, \"two\"]", "[[1], [2]]", "[]", "{a = 1}", "1979-05-27"};
  for (const auto& [section, key, positive] : numeric) {
    std::vector<std::string> values = always_bad;
    if (positive) values.push_back("5e-324");
    for (const std::string& v : values)
      out.push_back({fmt::format("{}.{} = {}", section, key, v), text_of(with(base_spec(), section, key, v)), section + "." + key});
  }
  // Axes and vectors: bad elements and bad shapes.
  for (const std::string v : {"[0.1, nan]", "[1e300]", "[]", "\"wide\"", "{start = 0, stop = 1e300, step = 1e-300}", "[0.1, 0.1]"})
    out.push_back({"displacements " + v, text_of(with(base_spec(), "perturbation", "displacements_m", v)), "perturbation.displacements_m"});
  for (const std::string v : {"[1e-300]", "[-300]", "[300, inf]", "{start = 1, stop = 0, step = 1}"})
    out.push_back({"levels " + v, text_of(with(base_spec(), "coactivation", "levels_Nm_per_rad", v)), "coactivation.levels_Nm_per_rad"});
  for (const std::string v : {"[1, 2]", "[1, 2, nan]", "[1, 2, -1]", "[1e300, 0, 0]"})
    out.push_back({"bushing " + v, text_of(with(base_spec(), "rig.bushings.knee", "rotational_stiffness_Nm_per_rad", v)),
                   "rig.bushings.knee.rotational_stiffness_Nm_per_rad"});
  for (const std::string v : {"1e301", "nan", "\"x\""})
    out.push_back({"posture " + v, text_of(with(base_spec(), "model.posture_overrides", "knee_angle_r", v)), "model.posture_overrides.knee_angle_r"});
  // Beyond a double: the TOML parser refuses it, quoting it.
  out.push_back({"posture 1e400", text_of(with(base_spec(), "model.posture_overrides", "knee_angle_r", "1e400")), "'1e400'"});
  // Choices and strings.
  for (const auto& [section, key] : std::vector<std::pair<std::string, std::string>>{
           {"simulation", "integrator"}, {"model", "posture"}, {"coactivation", "target_joint"}, {"muscles", "tendon"}})
    for (const std::string v : {"\"nonsense\"", "1", "\"\""})
      out.push_back({fmt::format("{}.{} = {}", section, key, v), text_of(with(base_spec(), section, key, v)), section + "." + key});
  out.push_back({"model file missing", text_of(with(base_spec(), "model", "file", "\"/nonexistent/model.osim\"")), "model.file"});
  out.push_back({"model file with NUL", text_of(with(base_spec(), "model", "file", "\"" + test::source_path("models/gait2354.osim") + "\\u0000.txt\"")),
                 "model.file"});
  // Deletions, duplicates and unknown keys.
  out.push_back({"no model file", text_of(without(base_spec(), "model", "file")), "model.file"});
  out.push_back({"no displacements", text_of(without(base_spec(), "perturbation", "displacements_m")), "perturbation.displacements_m"});
  for (const auto& [section, lines] : base_spec())
    for (const auto& [key, value] : lines) {
      std::string text = text_of(base_spec());
      std::string line = key + " = " + value + "\n";
      text.insert(text.find(line), line);
      out.push_back({"duplicate " + key, text, key});
    }
  for (const std::string typo : {"accuracyy", "t_end", "max-step-s"})
    out.push_back({"unknown " + typo, text_of(with(base_spec(), "simulation", typo, "1.0")), "simulation." + typo});
  out.push_back({"unknown section", text_of(base_spec()) + "[simulaton]\nt_end_s = 2.0\n", "simulaton"});
  // Nesting, size, encoding, garbage.
  std::string deep = "[a";
  for (int i = 0; i < 50'000; ++i) deep += ".a";
  out.push_back({"deep header", text_of(base_spec()) + deep + "]\n", "levels deep"});
  out.push_back({"deep array", text_of(base_spec()) + "x = " + std::string(30'000, '[') + std::string(30'000, ']') + "\n", "levels deep"});
  out.push_back({"huge", text_of(base_spec()) + "# " + std::string(2'000'000, 'x') + "\n", "bytes"});
  out.push_back({"invalid UTF-8", text_of(base_spec()) + "# caf\xC3\n", "UTF-8"});
  std::mt19937 random(20261216);  // fixed seed: the same inputs every run
  for (int i = 0; i < 20; ++i) out.push_back({fmt::format("binary garbage {}", i), binary_garbage(random), ""});
  return out;
}

bool no_store_left(const std::string& folder) {
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename().string().find("store") != std::string::npos) return false;
  return true;
}

TEST(HostileInput, EveryBadSpecificationIsExitTwoNamingItsKeyAndLeavesNoStore) {
  std::vector<BadSpec> specs = bad_specs();
  ASSERT_GE(specs.size(), 300u);
  std::string folder = test::temp_dir("hostile-specs");
  for (const BadSpec& s : specs) {
    test::write_text(folder + "/spec.toml", s.text);
    // validate with the real checks; run as far as it goes before any physics
    // would start (the stand-in physics: a bad specification must never get that far).
    Outcome validate = run("validate " + quoted(folder + "/spec.toml"), folder);
    EXPECT_EQ(validate.exit_code, 2) << s.label << "\n" << validate.err.substr(0, 500);
    if (!s.named.empty()) {
      EXPECT_NE(validate.err.find(s.named), std::string::npos) << s.label << "\n" << validate.err.substr(0, 500);
    }
    Outcome run_outcome = run("run " + quoted(folder + "/spec.toml") + " -o " + quoted(folder + "/store.h5") + " --dry-physics", folder);
    EXPECT_EQ(run_outcome.exit_code, 2) << s.label << "\n" << run_outcome.err.substr(0, 500);
    EXPECT_TRUE(no_store_left(folder)) << s.label;
    std::error_code ignored;
    for (const auto& entry : fs::directory_iterator(folder)) fs::remove(entry.path(), ignored);
  }
}

TEST(HostileInput, TruncatedSpecificationsNeverCrashOrHang) {
  std::string text = text_of(base_spec());
  std::string folder = test::temp_dir("hostile-truncated");
  for (std::size_t cut = 0; cut < text.size(); cut += 7) {
    test::write_text(folder + "/spec.toml", text.substr(0, cut));
    Outcome o = run("validate " + quoted(folder + "/spec.toml"), folder);
    // A cut at a line boundary can leave a valid specification.
    EXPECT_TRUE(o.exit_code == 0 || o.exit_code == 2) << "cut at " << cut << ": exit " << o.exit_code << "\n" << o.err;
  }
}

struct BadModel {
  std::string label;
  std::string text;
  std::string named;
};

std::string bundled() { return test::read_text(test::source_path("models/gait2354.osim")); }

// The model with the text of the n-th <tag> element replaced.
std::string with_element_text(std::string model, const std::string& tag, int nth, const std::string& value) {
  std::size_t at = 0;
  for (int i = 0; i <= nth; ++i) at = model.find("<" + tag + ">", at + (i ? 1 : 0));
  EXPECT_NE(at, std::string::npos) << tag;
  std::size_t begin = at + tag.size() + 2, end = model.find("</" + tag + ">", begin);
  return model.replace(begin, end - begin, value);
}

std::vector<BadModel> bad_models() {
  std::vector<BadModel> out;
  const std::string model = bundled();
  const std::vector<std::string> tags{"mass", "mass_center", "inertia", "location", "max_isometric_force", "optimal_fiber_length",
                                      "tendon_slack_length", "default_value", "range", "translation", "orientation", "coefficients",
                                      "x", "y", "axis", "gravity"};
  for (const std::string& tag : tags)
    for (const std::string v : {"nan", "inf", "-inf", "0x10", "1e400", "abc", "1,5", "1e-400"})
      out.push_back({fmt::format("<{}>{}", tag, v), with_element_text(model, tag, 0, v), "<" + tag});
  for (const std::string tag : {"mass", "location", "default_value"})
    out.push_back({"middle <" + tag + ">", with_element_text(model, tag, 5, "0x1p3"), "<" + tag});
  std::size_t model_start = model.find("<Model"), model_end = model.find("</Model>") + 8;
  const std::string one_model = model.substr(model_start, model_end - model_start);
  std::string two_models = model;
  two_models.insert(model_end, one_model);
  out.push_back({"two <Model>", two_models, "<Model"});
  out.push_back({"two roots", model + "<OpenSimDocument Version=\"40000\"/>\n", "second root"});
  out.push_back({"empty <Model/>", "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\"><Model/></OpenSimDocument>\n", "<Model>"});
  out.push_back({"no <Model>", "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\"/>\n", "<Model>"});
  std::string deep = "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\">";
  for (int i = 0; i < 20'000; ++i) deep += "<a>";
  out.push_back({"deep nesting", deep, "XML"});
  std::mt19937 random(4242);
  for (int i = 0; i < 12; ++i) {
    std::size_t cut = std::size_t(random() % model.size());
    out.push_back({fmt::format("truncated at {}", cut), model.substr(0, cut), ""});
  }
  for (int i = 0; i < 8; ++i) out.push_back({fmt::format("binary garbage {}", i), binary_garbage(random), ""});
  return out;
}

TEST(HostileInput, EveryBadModelIsExitTwoNamingItsElement) {
  std::vector<BadModel> models = bad_models();
  ASSERT_GE(models.size(), 140u);
  std::string folder = test::temp_dir("hostile-models");
  for (const BadModel& m : models) {
    test::write_text(folder + "/model.osim", m.text);
    for (const char* format : {"text", "json"}) {
      Outcome o = run(fmt::format("model-info {} --format {}", quoted(folder + "/model.osim"), format), folder);
      EXPECT_EQ(o.exit_code, 2) << m.label << " (" << format << ")\n" << o.err.substr(0, 500);
      if (!m.named.empty()) {
        EXPECT_NE(o.err.find(m.named), std::string::npos) << m.label << "\n" << o.err.substr(0, 500);
      }
    }
  }
}

TEST(HostileInput, ARunWithABadModelLeavesNoStore) {
  std::string folder = test::temp_dir("hostile-model-run");
  std::vector<BadModel> models = bad_models();
  for (std::size_t i = 0; i < models.size(); i += 25) {
    test::write_text(folder + "/model.osim", models[i].text);
    test::write_text(folder + "/spec.toml", text_of(with(base_spec(), "model", "file", "\"model.osim\"")));
    Outcome o = run("run " + quoted(folder + "/spec.toml") + " -o " + quoted(folder + "/store.h5"), folder);
    EXPECT_EQ(o.exit_code, 2) << models[i].label << "\n" << o.err.substr(0, 500);
    EXPECT_TRUE(no_store_left(folder)) << models[i].label;
  }
}

}  // namespace
}  // namespace stancesweep
