// The command line end to end: every class of input error exits with code 2 and names the key;
// a restarted run is bit for bit the uninterrupted one; the run directory has what users open.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string output;  // stdout and stderr together
};

Result sandflow(const std::string& args) {
  const std::string cmd = std::string(SANDFLOW_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sandflow_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A small granular case: 200 grains falling onto one fixed layer in a 4 x 12 x 2 mm box.
const char* tiny_case = R"(
[case]
type = "granular"
name = "tiny"
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.004, 0.012, 0.002]
periodic_x = true
periodic_z = true
[dem]
dt = 1e-6
[material]
density = 2500.0
k_n = 200.0
restitution = 0.3
friction = 0.4
[bed.fixed]
layers = 1
diameter = 0.5e-3
[bed.mobile]
count = 200
diameter = 0.5e-3
[bed.settle]
t_max = 0.001
[run]
t_end = 0.004
[output]
checkpoint_interval = 0.001
snapshot_interval = 0.002
diagnostics_every = 250
progress_interval = 100
)";

fs::path write_case(const fs::path& dir, const std::string& text = tiny_case) {
  const fs::path f = dir / "case.toml";
  std::ofstream(f) << text;
  return f;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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
