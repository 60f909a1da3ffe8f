// Honest status (issue 12): a run whose solver did not converge at every step says so:
// summary.json status "unconverged" with the count, the longest run in a row, the worst
// residual and its time; a warning on stderr; exit 0, or 3 with --strict. A run that converged
// everywhere says "ok" and prints no warning.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/files.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using snake::test::read_file;

using Dir = snake::test::TempDir;

struct Outcome {
  int code = -1;
  std::string err;
  json summary;
};

Outcome run_scene(const Dir& d, const std::string& scene_text, const std::string& extra) {
  const fs::path scene = d.path / "scene.json";
  std::ofstream(scene) << scene_text;
  const fs::path out = d.path / "out";
  const std::string cmd = std::string("'") + SNAKESIM_EXE + "' run '" + scene.string() +
                          "' --out '" + out.string() + "' --quiet " + extra + " 2>'" +
                          (d.path / "stderr").string() + "'";
  Outcome o;
  const int st = std::system(cmd.c_str());
  o.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  o.err = read_file(d.path / "stderr");
  o.summary = json::parse(read_file(out / "summary.json"), nullptr, false);
  return o;
}

// One Newton iteration and no fallback: valid settings, and most steps stay unconverged.
const char* kStarved = R"({
  "ground": {},
  "simulation": { "duration": 0.3, "stop_unconverged_steps": 1000000 },
  "solver": { "max_iterations": 1, "max_fallback_iterations": 0 }
})";

TEST(CliStatus, UnconvergedRunSaysSoAndExitsZero) {
  Dir d;
  const Outcome o = run_scene(d, kStarved, "");
  EXPECT_EQ(o.code, 0) << o.err;
  ASSERT_TRUE(o.summary.is_object()) << o.err;
  EXPECT_EQ(o.summary.value("status", ""), "unconverged") << o.summary.dump(2);
  EXPECT_EQ(o.summary.value("stop_reason", ""), "completed");
  const json& s = o.summary["solver"];
  const long n = s.value("unconverged_steps", -1L);
  const long longest = s.value("longest_unconverged_run", -1L);
  // Measured: 221 of 300 steps, the longest run 70, the worst residual 1.7e-3 N s at t = 1 ms.
  EXPECT_GT(n, 150) << s.dump(2);
  EXPECT_GE(longest, 35) << s.dump(2);
  EXPECT_LE(longest, n);
  EXPECT_GT(s.value("max_residual", 0.0), 1e5 * s.value("tolerance", 1.0));
  const double t_worst = s.value("max_residual_t", -1.0);
  EXPECT_GT(t_worst, 0.0);
  EXPECT_LE(t_worst, 0.3 + 1e-12);
  EXPECT_EQ(s.value("fallback_steps", -1L), n) << "every unconverged step ran the (empty) fallback";
  EXPECT_NE(o.err.find("warning"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("did not converge"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(std::to_string(n) + " of 300 steps"), std::string::npos) << o.err;
}

TEST(CliStatus, StrictTurnsUnconvergedIntoExitThree) {
  Dir d;
  const Outcome o = run_scene(d, kStarved, "--strict");
  EXPECT_EQ(o.code, 3) << o.err;
  EXPECT_EQ(o.summary.value("status", ""), "unconverged");
  EXPECT_NE(o.err.find("--strict"), std::string::npos) << o.err;
}

TEST(CliStatus, ConvergedRunIsOkWithoutWarningEvenWithStrict) {
  Dir d;
  const Outcome o =
      run_scene(d, R"({ "ground": {}, "simulation": { "duration": 0.3 } })", "--strict");
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.summary.value("status", ""), "ok") << o.summary.dump(2);
  EXPECT_EQ(o.summary["solver"].value("unconverged_steps", -1L), 0);
  EXPECT_EQ(o.summary["solver"].value("longest_unconverged_run", -1L), 0);
  EXPECT_EQ(o.err.find("warning"), std::string::npos) << o.err;
}

}  // namespace
