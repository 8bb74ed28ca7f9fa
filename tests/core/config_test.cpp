// The config reader: types, ranges, unknown keys with "did you mean", overrides.
#include "config/config.hpp"

#include <gtest/gtest.h>

#include "../input_error.hpp"

using namespace sandflow;

namespace {
const auto& error_of = sandflow::test::input_error_of;
}  // namespace

TEST(Config, ReadsValuesAndDefaults) {
  auto c = Config::from_string("[dem]\ndt = 1e-6\nsteps = 10\nname = 'x'\ng = [0, -9.81, 0]\n");
  auto s = c.section("dem");
  EXPECT_DOUBLE_EQ(s.real("dt", 0, positive()), 1e-6);
  EXPECT_EQ(s.integer("steps", 0), 10);
  EXPECT_EQ(s.string("name", ""), "x");
  EXPECT_DOUBLE_EQ(s.vec3("g", {0, 0, 0})[1], -9.81);
  EXPECT_DOUBLE_EQ(s.real("skin", 0.3), 0.3);
  EXPECT_NO_THROW(c.finish());
  EXPECT_NE(c.resolved_toml().find("skin = 0.3"), std::string::npos);
}

TEST(Config, IntegerAcceptedAsReal) {
  auto c = Config::from_string("[m]\nk_n = 200\n");
  EXPECT_DOUBLE_EQ(c.section("m").real("k_n", 0), 200.0);
}

TEST(Config, UnknownKeySuggestsClosest) {
  auto c = Config::from_string("[dem]\nk_m = 200\n", "case.toml");
  c.section("dem").real("k_n", 100);
  const auto msg = error_of([&] { c.finish(); });
  EXPECT_NE(msg.find("case.toml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'k_m'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'k_n'"), std::string::npos) << msg;
}

TEST(Config, UnknownSectionSuggestsClosest) {
  auto c = Config::from_string("[demm]\nx = 1\n");
  c.section("dem");
  const auto msg = error_of([&] { c.finish(); });
  EXPECT_NE(msg.find("[demm]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean [dem]"), std::string::npos) << msg;
}

TEST(Config, OutOfRangeNamesKeyValueAndRange) {
  auto c = Config::from_string("[dem]\ndt = -1e-6\n", "case.toml");
  const auto msg = error_of([&] { c.section("dem").real("dt", 1, positive()); });
  EXPECT_NE(msg.find("case.toml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[dem] dt = -1e-06"), std::string::npos) << msg;
  EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
}

TEST(Config, WrongTypeIsAnError) {
  auto c = Config::from_string("[dem]\ndt = 'small'\nn = 1.5\nflag = 1\n");
  auto s = c.section("dem");
  EXPECT_NE(error_of([&] { s.real("dt", 1); }).find("expected a number, got a string"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.integer("n", 1); }).find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of([&] { s.boolean("flag", false); }).find("expected true or false"),
            std::string::npos);
}

TEST(Config, ChoiceListsAllowedValues) {
  auto c = Config::from_string("[fluid]\nsgs = 'kequation'\n");
  const auto msg =
      error_of([&] { c.section("fluid").choice("sgs", "none", {"k_equation", "smagorinsky"}); });
  EXPECT_NE(msg.find("\"k_equation\", \"smagorinsky\""), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean \"k_equation\""), std::string::npos) << msg;
}

TEST(Config, RequiredKeyMissing) {
  auto c = Config::from_string("[dem]\n");
  EXPECT_NE(error_of([&] { c.section("dem").require_real("dt", positive()); }).find("required"),
            std::string::npos);
}

TEST(Config, OverridesReplaceAndAdd) {
  auto c = Config::from_string("[dem]\ndt = 1e-6\n", "x", {"dem.dt=2e-6", "run.name=abc"});
  EXPECT_DOUBLE_EQ(c.section("dem").real("dt", 0), 2e-6);
  EXPECT_EQ(c.section("run").string("name", ""), "abc");
  EXPECT_NE(error_of([] { Config::from_string("", "x", {"nodot=1"}); }).find("section.key"),
            std::string::npos);
}

TEST(Config, NestedSections) {
  auto c = Config::from_string("[bed.fixed]\nlayers = 3\n[bed.fixed.perturb]\namp = 0.1\n");
  auto bed = c.section("bed");
  auto fixed = bed.sub("fixed");
  EXPECT_EQ(fixed.integer("layers", 1), 3);
  EXPECT_DOUBLE_EQ(fixed.sub("perturb").real("amp", 0), 0.1);
  EXPECT_NO_THROW(c.finish());
}

TEST(Config, ParseErrorNamesFileAndLine) {
  const auto msg = error_of([] { Config::from_string("[dem\n", "bad.toml"); });
  EXPECT_NE(msg.find("bad.toml:1"), std::string::npos) << msg;
}

TEST(Config, ResolvedConfigReadsBackEveryValueExactly) {
  // `restart` reads the resolved config back: a default computed from other values (2/7 k_n),
  // a sum with round-off (0.1 + 0.2), extremes and whole numbers must come back bit for bit,
  // and short decimals stay short for the reader of the file.
  const std::vector<double> values = {2.0 / 7.0 * 200, 0.1 + 0.2, 1e-300, 1.7976931348623157e308,
                                      -123456789.123456789, 200.0, 0.3};
  auto c = Config::from_string("[m]\n");
  auto s = c.section("m");
  for (std::size_t i = 0; i < values.size(); ++i) s.real("v" + std::to_string(i), values[i]);
  s.reals("list", values);
  const std::string text = c.resolved_toml();
  auto back = Config::from_string(text, "config.toml");
  auto b = back.section("m");
  for (std::size_t i = 0; i < values.size(); ++i)
    EXPECT_EQ(b.real("v" + std::to_string(i), 0), values[i]) << text;
  EXPECT_EQ(b.reals("list", {}), values) << text;
  EXPECT_NE(text.find("v6 = 0.3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("v5 = 200.0\n"), std::string::npos) << text;  // still a float
}
