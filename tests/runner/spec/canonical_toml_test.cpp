#include "runner/spec/canonical_toml.h"

#include <gtest/gtest.h>

namespace stancesweep::spec {
namespace {

toml::table reparse(const std::string& text) { return toml::parse(std::string_view(text), std::string_view("canonical")); }

TEST(CanonicalToml, SortsKeysAndWritesSectionsAfterValues) {
  toml::table t{{"zeta", 1}, {"alpha", toml::table{{"b", true}, {"a", "x"}}}, {"beta", 2}};
  EXPECT_EQ(canonical_toml(t), "beta = 2\nzeta = 1\n\n[alpha]\na = \"x\"\nb = true\n");
}

TEST(CanonicalToml, FloatsStayFloatsAndRoundTrip) {
  toml::table t{{"a", 2.0}, {"b", 1e8}, {"c", 1e-9}, {"d", 0.1}, {"e", -0.35}, {"f", 1e300}};
  toml::table back = reparse(canonical_toml(t));
  for (const char* key : {"a", "b", "c", "d", "e", "f"}) {
    ASSERT_TRUE(back[key].is_floating_point()) << key;
    EXPECT_EQ(back[key].value<double>(), t[key].value<double>()) << key;  // exact: shortest round-trip form
  }
  EXPECT_NE(canonical_toml(t).find("a = 2.0\n"), std::string::npos);
}

TEST(CanonicalToml, ArraysOfTablesGetDoubleBracketHeaders) {
  toml::array spheres;
  spheres.push_back(toml::table{{"name", "heel"}});
  spheres.push_back(toml::table{{"name", "toe"}});
  toml::table t{{"rig", toml::table{{"contact", toml::table{{"spheres", std::move(spheres)}, {"stiffness", 1.0}}}}}};
  EXPECT_EQ(canonical_toml(t),
            "[rig.contact]\nstiffness = 1.0\n\n[[rig.contact.spheres]]\nname = \"heel\"\n\n[[rig.contact.spheres]]\nname = \"toe\"\n");
}

TEST(CanonicalToml, QuotesKeysAndEscapesStringsThatNeedIt) {
  toml::table t{{"odd key", "say \"hi\"\\\n\x01"}};
  std::string text = canonical_toml(t);
  EXPECT_EQ(text, "\"odd key\" = \"say \\\"hi\\\"\\\\\\n\\u0001\"\n");
  EXPECT_EQ(reparse(text)["odd key"].value<std::string>(), "say \"hi\"\\\n\x01");
}

}  // namespace
}  // namespace stancesweep::spec
