// The limits of runner/spec/input_limits.h: hostile text is refused before the
// TOML parser sees it, and every bounded key is refused outside its range with
// the key and the range in the message.
#include "runner/spec/input_limits.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "runner/plan/plan.h"
#include "runner/spec/spec_reader.h"
#include "tests/runner/spec/spec_texts.h"
#include "tests/support/test_paths.h"

namespace stancesweep::spec {
namespace {

const std::string kName = "spec.toml";

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    read_spec_text(text, kName, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(InputLimits, ADeepTableHeaderIsRefusedBeforeTheParser) {
  // 50,000 levels in a 200 KB header overflowed the parser's stack.
  std::string header = "[a";
  for (int i = 0; i < 50'000; ++i) header += ".a";
  std::string text = test::minimal_spec_text() + header + "]\nx = 1\n";
  std::string error = error_of(text);
  EXPECT_NE(error.find("spec.toml:6"), std::string::npos) << error;
  EXPECT_NE(error.find("more than 32 levels deep"), std::string::npos) << error;
}

TEST(InputLimits, DeepArraysInlineTablesAndDottedKeysAreRefused) {
  for (const std::string& deep : {std::string(40'000, '[') + std::string(40'000, ']'), std::string(33, '{') + std::string(33, '}')}) {
    std::string error = error_of(test::minimal_spec_text() + "x = " + deep + "\n");
    EXPECT_NE(error.find("levels deep"), std::string::npos) << error.substr(0, 200);
  }
  std::string dotted = "a";
  for (int i = 0; i < 40; ++i) dotted += ".b";
  EXPECT_NE(error_of(test::minimal_spec_text() + dotted + " = 1\n").find("levels deep"), std::string::npos);
}

TEST(InputLimits, NestingThatRealSpecificationsUseIsAccepted) {
  // Brackets, dots and quotes inside strings and comments do not count.
  std::string text = test::full_spec_text() + "# [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[ a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s.t.u.v.w.x.y.z.a.b.c.d.e.f.g\n";
  EXPECT_NO_THROW(read_spec_text(text, kName, {"perturbation.displacements_m=[0.05, 0.1, 0.15]"}));
  EXPECT_NO_THROW(check_spec_text("s = \"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\"\nt = '''{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{'''\n"
                                  "u = \"\"\"a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s.t.u.v.w.x.y.z.a.b.c.d.e.f.g\"\"\"\n",
                                  kName));
}

TEST(InputLimits, ALargeSpecificationIsRefusedWithTheLimit) {
  std::string text = test::minimal_spec_text() + "# " + std::string(kMaxSpecBytes, 'x') + "\n";
  std::string error = error_of(text);
  EXPECT_NE(error.find("at most 1000000 bytes"), std::string::npos) << error.substr(0, 200);
}

TEST(InputLimits, AnEndlessFileIsRefusedWithoutReadingItAll) {
  try {
    read_spec_file("/dev/zero");
    FAIL() << "accepted /dev/zero";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 1000000 bytes"), std::string::npos) << e.what();
  }
}

TEST(InputLimits, InvalidUtf8IsNamedWithItsLineOrArgument) {
  std::string error = error_of(test::minimal_spec_text() + "x = \"\xC3\x28\"\n");
  EXPECT_NE(error.find("spec.toml:6"), std::string::npos) << error;
  EXPECT_NE(error.find("not valid UTF-8 (byte 0xC3 at column 6)"), std::string::npos) << error;
  // Overlong forms and surrogates are invalid too.
  EXPECT_NE(error_of(test::minimal_spec_text() + "x = \"\xC0\xAF\"\n").find("UTF-8"), std::string::npos);
  EXPECT_NE(error_of(test::minimal_spec_text() + "x = \"\xED\xA0\x80\"\n").find("UTF-8"), std::string::npos);
  EXPECT_EQ(error_of(test::minimal_spec_text() + "x = \"caf\xC3\xA9 \xF0\x9F\x98\x80\"\n").find("UTF-8"), std::string::npos);

  error = error_of(test::minimal_spec_text(), {"model.posture=st\xFF" "ance"});
  EXPECT_NE(error.find("--set model.posture=st\\xFFance"), std::string::npos) << error;
  EXPECT_NE(error.find("not valid UTF-8"), std::string::npos) << error;
}

TEST(InputLimits, ALongOrDeepOverrideIsRefusedAndShownShortened) {
  std::string long_value = "perturbation.displacements_m=[" + std::string(kMaxOverrideBytes, '1') + "]";
  std::string error = error_of(test::minimal_spec_text(), {long_value});
  EXPECT_NE(error.find("at most 65536 bytes"), std::string::npos) << error.substr(0, 300);
  EXPECT_LT(error.size(), 300u) << "the argument is shortened in the message";

  std::string deep_key = "a";
  for (int i = 0; i < 20'000; ++i) deep_key += ".a";
  error = error_of(test::minimal_spec_text(), {deep_key + "=1"});
  EXPECT_NE(error.find("levels deep"), std::string::npos) << error.substr(0, 300);
  EXPECT_NE(error_of(test::minimal_spec_text(), {"perturbation.displacements_m=" + std::string(100, '[')}).find("levels deep"),
            std::string::npos);
}

// Every bound of the table is refused just outside it and accepted just inside,
// through the reader, with the key in the message.
struct Probe {
  std::string section;  // TOML table header
  std::string key;
  std::string bound_key;
  std::string inside, outside;  // TOML values
};

TEST(InputLimits, BoundsAreEnforcedWhereTheKeysAreRead) {
  const std::vector<Probe> probes{
      {"simulation", "accuracy", "simulation.accuracy", "1e-12", "5e-324"},
      {"simulation", "accuracy", "simulation.accuracy", "0.5", "1.0"},
      {"simulation", "max_step_s", "simulation.max_step_s", "1e-6", "1e-300"},
      {"simulation", "t_end_s", "simulation.t_end_s", "50.0", "1e308"},
      {"simulation", "output_rate_Hz", "simulation.output_rate_Hz", "5000.0", "1e-300"},
      {"simulation", "wall_clock_limit_s", "simulation.wall_clock_limit_s", "1e-6", "1e300"},
      {"perturbation", "duration_s", "perturbation.duration_s", "0.001", "1e-9"},
      {"perturbation", "displacements_m", "perturbation.displacements_m", "[-0.3, 9.0]", "[0.1, 1e300]"},
      {"rig.platform", "size_m", "rig.platform.size_m", "50.0", "1e308"},
      {"rig.platform", "thickness_m", "rig.platform.thickness_m", "0.5", "1e308"},
      {"rig.contact", "stiffness", "rig.contact.stiffness", "1e9", "1e300"},
      {"rig.contact", "transition_velocity", "rig.contact.transition_velocity", "0.01", "1e-12"},
      {"rig.contact", "static_friction", "rig.contact.static_friction", "1.0", "1e200"},
      {"rig.limits.knee", "transition_deg", "rig.limits.*.transition_deg", "5.0", "1e-30"},
      {"model.posture_overrides", "knee_angle_r", "model.posture_overrides", "-20.0", "1e300"},
      {"coactivation", "levels_Nm_per_rad", "coactivation.levels_Nm_per_rad", "[0.001, 900000.0]", "[1e-300]"},
      {"coactivation", "tolerance", "coactivation.tolerance", "1e-10", "1e-300"},
  };
  for (const Probe& p : probes) {
    // The minimal text ends with its [perturbation] table; a probe of that table replaces it.
    std::string base = test::minimal_spec_text();
    std::string also;
    if (p.section == "perturbation") {
      base = base.substr(0, base.find("[perturbation]"));
      if (p.key != "displacements_m") also = "displacements_m = [0.1]\n";
    }
    auto with = [&](const std::string& value) { return base + "\n[" + p.section + "]\n" + also + p.key + " = " + value + "\n"; };
    EXPECT_EQ(error_of(with(p.inside)), "accepted") << p.section << "." << p.key << " = " << p.inside;
    std::string error = error_of(with(p.outside));
    EXPECT_NE(error.find(p.section + "." + p.key), std::string::npos) << error;
    const NumberRule& rule = bound(p.bound_key);
    EXPECT_TRUE(error.find("must be") != std::string::npos && error.find(std::string(rule.unit)) != std::string::npos) << error;
  }
}

TEST(InputLimits, EveryBoundIsUsedAndDocumented) {
  std::string sections = test::read_text(test::source_path("runner/spec/spec_sections.cpp"));
  std::string docs = test::read_text(test::source_path("docs/running.md"));
  for (const KeyBound& b : key_bounds()) {
    EXPECT_NE(sections.find(fmt::format("bound(\"{}\")", b.key)), std::string::npos) << b.key << " is never read";
    EXPECT_NE(docs.find(fmt::format("`{}`", b.key)), std::string::npos) << b.key << " is not in docs/running.md";
  }
  EXPECT_THROW(bound("simulation.no_such_key"), std::logic_error);
}

TEST(InputLimits, TheLongestLevelIdWithinTheBoundsFitsTheStore) {
  // The store keeps ids in 64 bytes; the bounds of the stiffness levels keep them shorter.
  for (double level : {1e-3, 0.0012345678901234567, 999999.99999999988, 123456.78901234567})
    EXPECT_LE(plan::config_id_for(MuscleModel::Hill, plan::level_id_for(level)).size(), 64u) << level;
}

}  // namespace
}  // namespace stancesweep::spec
