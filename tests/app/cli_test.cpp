// The command line end to end: every class of input error exits with code 2 and names the key;
// the run directory has what users open (restart: restart_test.cpp).
#include <gtest/gtest.h>

#include <string>

#include "cli_support.hpp"

using namespace cli_support;

namespace {

void expect_input_error(const std::string& args, const std::string& must_contain) {
  const Result r = sandflow(args);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(must_contain), std::string::npos)
      << "expected '" << must_contain << "' in:\n" << r.output;
}

}  // namespace

TEST(Cli, ValidCaseChecks) {
  const auto dir = scratch("check");
  const Result r = sandflow("check " + write_case(dir).string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("contact time t_c"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dt_p / t_c"), std::string::npos) << r.output;
}

TEST(Cli, EachClassOfInputErrorExitsWithTwoAndNamesTheKey) {
  const auto dir = scratch("errors");
  const std::string c = write_case(dir).string();
  // Unknown key, with a suggestion.
  expect_input_error("check " + c + " --set material.k_m=100", "did you mean 'k_n'");
  // Unknown section.
  expect_input_error("check " + c + " --set materail.k_n=100", "unknown section [materail]");
  // Wrong type.
  expect_input_error("check " + c + " --set material.k_n='stiff'", "[material] k_n");
  // Out of range.
  expect_input_error("check " + c + " --set material.restitution=1.5", "[material] restitution");
  // Not one of the allowed values.
  expect_input_error("check " + c + " --set case.type=dune", "[case] type");
  // Contradictory: dt above t_c / 50 without the explicit override.
  expect_input_error("check " + c + " --set dem.dt=1e-5", "[dem] dt");
  // Missing required key.
  {
    std::string text = tiny_case;
    text.replace(text.find("t_end = 0.004"), 13, "");
    const auto d2 = scratch("errors_missing");
    expect_input_error("check " + write_case(d2, text).string(), "[run] t_end");
  }
  // Malformed --set, malformed TOML, missing file.
  expect_input_error("check " + c + " --set nodot", "section.key=value");
  {
    const auto d3 = scratch("errors_syntax");
    expect_input_error("check " + write_case(d3, "[dem\n").string(), "case.toml:1");
  }
  expect_input_error("check /nonexistent/case.toml", "/nonexistent/case.toml");
  // Run directory already there.
  const auto out = dir / "run";
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "x";
  expect_input_error("run " + c + " --out " + out.string(), out.string());
}
