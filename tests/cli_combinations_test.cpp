// Issue 25, every feature with every other, end to end through `snakesim run`:
// - scene.json repeats every run: every scene of assets/scenes/ and scenes that set the
//   documented keys to non-default values run 2 s; DIR/scene.json rerun gives the same
//   trajectory.csv bytes;
// - pairwise features: every pair of the features below runs 2 s with an honest status, no NaN,
//   joint gap and penetration within bounds, the scene.json round trip, and each feature of the
//   pair visibly acts (the pair's end state differs from the run without that feature).
// One ctest case per scene and per pair (gtest_discover_tests), so they run in parallel.
// Not here yet: the issue's "sweep perturbation" feature (perturbing a scene without a
// snake.start block is the sweep work of issue 25 item 6, on another branch).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/files.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using snake::test::read_file;

const std::string kExe = SNAKESIM_EXE;
const fs::path kScenes = fs::path(SNAKESIM_ASSETS) / "scenes";

// A fresh folder for one test; write() returns the path as a string.
struct TempDir : snake::test::TempDir {
  TempDir() : snake::test::TempDir("snakesim_combo_") {}
};

int snakesim(const std::vector<std::string>& args, const fs::path& log) {
  std::string cmd = "'" + kExe + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " >'" + log.string() + "' 2>&1 </dev/null";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// The support files the scenes below name: a convex cube (obstacle, terrain mesh), a bumpy
// heightfield, a tabulated gait of 4 joints.
void write_support_files(const TempDir& d) {
  d.write("cube.obj",
          "v -0.1 -0.1 0\nv 0.1 -0.1 0\nv 0.1 0.1 0\nv -0.1 0.1 0\n"
          "v -0.1 -0.1 0.2\nv 0.1 -0.1 0.2\nv 0.1 0.1 0.2\nv -0.1 0.1 0.2\n"
          "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  std::ostringstream hf;
  for (int r = 0; r < 30; ++r) {
    for (int c = 0; c < 30; ++c)
      hf << (c ? "," : "") << 0.03 * (0.5 + 0.5 * std::sin(0.9 * c) * std::cos(0.7 * r));
    hf << "\n";
  }
  d.write("bumps.csv", hf.str());
  std::ostringstream g;
  g << "t,alpha_h_1,alpha_h_2,alpha_h_3,alpha_h_4,alpha_v_1,alpha_v_2,alpha_v_3,alpha_v_4\n";
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    g << t;
    for (int j = 0; j < 4; ++j) g << "," << 30.0 * std::sin(2.0 * t + 0.9 * j);
    for (int j = 0; j < 4; ++j) g << "," << 5.0 * std::sin(2.0 * t + 0.9 * j + 1.5);
    g << "\n";
  }
  d.write("gait4.csv", g.str());
}

// A run's outcome: exit code, summary.json, the trajectory's bytes and last row.
struct Outcome {
  int code = -1;
  json summary;
  std::string trajectory;
  std::vector<double> last;
  std::string log;
};

Outcome run(const fs::path& scene, const fs::path& out, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"run", scene.string(), "--out", out.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  Outcome o;
  const fs::path log = out.string() + ".log";
  o.code = snakesim(args, log);
  o.log = read_file(log);
  std::ifstream s(out / "summary.json");
  if (s) o.summary = json::parse(s, nullptr, false);
  o.trajectory = read_file(out / "trajectory.csv");
  o.last = snake::test::last_row_numbers(o.trajectory);
  return o;
}

// Runs `scene` (with `extra` arguments), then DIR/scene.json: the same trajectory bytes.
Outcome run_and_repeat(const TempDir& d, const fs::path& scene, const std::string& tag,
                       const std::vector<std::string>& extra = {}) {
  const Outcome a = run(scene, d.path / (tag + "_a"), extra);
  EXPECT_EQ(a.code, 0) << tag << ": " << a.log;
  if (a.code != 0) return a;
  const Outcome b = run(d.path / (tag + "_a") / "scene.json", d.path / (tag + "_b"), {});
  EXPECT_EQ(b.code, 0) << tag << " (rerun of scene.json): " << b.log;
  EXPECT_FALSE(a.trajectory.empty()) << tag;
  EXPECT_TRUE(a.trajectory == b.trajectory)
      << tag << ": rerunning DIR/scene.json gives another trajectory.csv (" << a.trajectory.size()
      << " against " << b.trajectory.size() << " bytes)";
  return a;
}

// ---- scene.json repeats every run ------------------------------------------------------------

std::vector<std::string> asset_scenes() {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(kScenes))
    if (e.path().extension() == ".json") v.push_back(e.path().stem().string());
  std::sort(v.begin(), v.end());
  return v;
}

class AssetSceneRepeats : public ::testing::TestWithParam<std::string> {};

TEST_P(AssetSceneRepeats, SceneJsonRepeatsTheRun) {
  TempDir d;
  run_and_repeat(d, kScenes / (GetParam() + ".json"), GetParam(), {"--duration", "2"});
}

INSTANTIATE_TEST_SUITE_P(Assets, AssetSceneRepeats, ::testing::ValuesIn(asset_scenes()),
                         [](const auto& i) { return i.param; });

// Scenes that together set every documented key to a non-default valid value.
struct KeyScene {
  const char* name;
  const char* json;
  std::vector<std::string> extra;
};

const std::vector<KeyScene> kKeyScenes = {
    {"snake_per_link",
     R"({"snake": {"links": 5, "link_length": [0.26, 0.27, 0.28, 0.27, 0.26],
          "radius": [0.07, 0.075, 0.08, 0.075, 0.07], "half_length": 0.1,
          "mass": [6, 7, 8, 7, 6], "inertia_transverse": [0.04, 0.045, 0.05, 0.045, 0.04],
          "inertia_axial": 0.006,
          "start": {"position": [0.3, -0.2], "heading_deg": 33, "height": 0.01,
                    "velocity": [0.1, 0.05, 0]}},
        "control": {"kp_h": 300, "kd_h": 15, "kp_v": 150, "kd_v": 8}})",
     {}},
    {"lateral_all_fields",
     R"({"snake": {"links": 5}, "gait": {"type": "lateral_undulation", "amplitude_deg": 25,
          "frequency_deg_per_s": 70, "phase_offset_deg": 40, "direction_deg": 3,
          "ramp_time": 0.5, "vertical_amplitude_deg": 4, "vertical_frequency_deg_per_s": 50,
          "vertical_phase_offset_deg": 30, "vertical_direction_deg": 1, "vertical_phase_deg": 45}})",
     {}},
    {"sidewinding", R"({"snake": {"links": 7}, "gait": {"type": "sidewinding"}})", {}},
    {"sidewinding_fields",
     R"({"snake": {"links": 7}, "gait": {"type": "sidewinding", "vertical_amplitude_deg": 10,
          "vertical_phase_deg": 60}})",
     {}},
    {"rolling",
     R"({"snake": {"links": 7}, "gait": {"type": "rolling", "amplitude_deg": 12},
        "ground": {"friction": 0.3}, "solver": {"friction_point": "contact_point"}})",
     {}},
    {"reference",
     R"({"snake": {"links": 5}, "gait": {"type": "reference", "file": "gait4.csv"}})",
     {}},
    {"none", R"({"snake": {"links": 5}, "gait": {"type": "none"}})", {}},
    {"ground_slope",
     R"({"snake": {"links": 5}, "ground": {"friction": 0.2, "slope_deg": 7, "downhill_deg": 40}})",
     {}},
    {"ground_anisotropic_obstacles",
     R"({"snake": {"links": 5}, "ground": {"friction_along": 0.05, "friction_across": 0.4},
        "obstacles": [{"shape": "cylinder", "center": [0, 0.35], "radius": 0.1, "friction": 0.2},
                      {"shape": "box", "center": [0.4, -0.35], "size": [0.3, 0.2, 0.3],
                       "yaw_deg": 20, "friction": 0.1},
                      {"shape": "mesh", "file": "cube.obj", "center": [-0.4, -0.3],
                       "yaw_deg": 10, "scale": 1.2}]})",
     {}},
    {"terrain_all",
     R"({"snake": {"links": 5, "start": {"height": 0.05}}, "ground": null,
        "terrain": [{"type": "heightfield", "file": "bumps.csv", "origin": [-1.5, -1.5],
                     "cell": 0.1, "friction": 0.2},
                    {"type": "box", "center": [0, 0], "size": [6, 6, 0.01], "yaw_deg": 5},
                    {"type": "mesh", "file": "cube.obj", "position": [0.5, 0.4, 0],
                     "yaw_deg": 30, "scale": 1.5, "friction": 0.3}]})",
     {}},
    {"obstacle_field_random",
     R"({"snake": {"links": 5}, "obstacle_field": {"type": "random", "seed": 7,
          "region": [[-1.5, -1], [1.5, 1]], "density": 1.5, "radius": [0.04, 0.1],
          "min_spacing": 0.05, "keep_clear": 0.02, "friction": 0.1}})",
     {}},
    {"obstacle_field_rows",
     R"({"snake": {"links": 5}, "obstacle_field": {"type": "rows", "x0": -0.5, "spacing": 0.5,
          "clearance": 0.12, "radii": [0.05, 0.1], "count": 4, "friction": 0.05}})",
     {}},
    {"simulation_solver",
     R"({"snake": {"links": 5}, "simulation": {"dt": 0.0015, "sample_rate": 50,
          "gravity": [0.3, 0, -9.8], "activation_tol": 2e-9, "predictive_contacts": false,
          "contact_slop": 1e-5, "max_correction_speed": 0.2, "obstacle_margin": 0.06,
          "terrain_margin": 0.004, "joint_projection": false, "joint_projection_iterations": 2,
          "stick_velocity": 2e-6, "impact_velocity": 0.02, "stop_unconverged_steps": 300,
          "stop_joint_gap": 0.02, "stop_penetration": 0.04},
        "ground": {"friction": 0.1},
        "solver": {"r_N": 1.5, "r_H": 1.8, "r_T": 0.6, "tolerance": 1e-9, "max_iterations": 80,
                   "max_fallback_iterations": 4000, "friction_point": "contact_point"}})",
     {}},
    {"set_values",
     R"({"snake": {"links": 5}})",
     {"--set", "gait.amplitude_deg=20", "--set", "ground.friction=0.2", "--set",
      "gait.type=sidewinding"}},
};

class KeySceneRepeats : public ::testing::TestWithParam<KeyScene> {};

TEST_P(KeySceneRepeats, SceneJsonRepeatsTheRun) {
  TempDir d;
  write_support_files(d);
  const fs::path scene = d.write("scene_in.json", GetParam().json);
  std::vector<std::string> extra = {"--duration", "2"};
  extra.insert(extra.end(), GetParam().extra.begin(), GetParam().extra.end());
  run_and_repeat(d, scene, GetParam().name, extra);
}

INSTANTIATE_TEST_SUITE_P(Keys, KeySceneRepeats, ::testing::ValuesIn(kKeyScenes),
                         [](const auto& i) { return std::string(i.param.name); });

// ---- every pair of features ------------------------------------------------------------------

struct Feature {
  const char* name;
  const char* patch;  // merged into the base scene (RFC 7386)
  std::vector<std::string> args;
  const char* group = "";  // features of one group are alternatives: no pair
};

// A small snake and 2 s, the base every feature is added to (a minimal scene replaces it:
// only the feature's keys, 2 s). The snake lands from 3 cm (what predictive contacts act on);
// the terrain features lift the start above their bumps.
const char* kBase =
    R"({"snake": {"links": 5, "start": {"height": 0.03}},
        "simulation": {"duration": 2, "dt": 0.002, "sample_rate": 50}})";

const std::vector<Feature> kFeatures = {
    {"slope", R"({"ground": {"slope_deg": 8, "downhill_deg": 90}})", {}, "ground"},
    {"anisotropic", R"({"ground": {"friction_along": 0.05, "friction_across": 0.4}})", {}},
    {"contact_point", R"({"solver": {"friction_point": "contact_point"}})", {}},
    {"heightfield",
     R"({"snake": {"start": {"height": 0.04}},
        "terrain": [{"type": "heightfield", "file": "bumps.csv", "origin": [-1.5, -1.5],
                     "cell": 0.1, "friction": 0.2}]})",
     {},
     "terrain"},
    {"mesh_terrain",
     R"({"snake": {"start": {"height": 0.04}},
        "terrain": [{"type": "mesh", "file": "cube.obj", "position": [0.3, 0.15, -0.17]}]})",
     {},
     "terrain"},
    {"box_mesh_obstacles",
     R"({"obstacles": [{"shape": "box", "center": [0.3, 0.28], "size": [0.3, 0.2, 0.3]},
                       {"shape": "mesh", "file": "cube.obj", "center": [-0.3, -0.28]}]})",
     {},
     "obstacles"},
    {"obstacle_field",
     R"({"obstacle_field": {"type": "rows", "x0": -0.6, "spacing": 0.4, "clearance": 0.12,
                            "radii": 0.08, "count": 4}})",
     {},
     "obstacles"},
    {"per_link",
     R"({"snake": {"links": 5, "mass": [5, 6, 7, 8, 12], "link_length": [0.2, 0.25, 0.27, 0.3, 0.3]}})",
     {}},
    {"vertical_wave", R"({"gait": {"type": "sidewinding"}})", {}, "gait"},
    {"tabulated_gait", R"({"gait": {"type": "reference", "file": "gait4.csv"}})", {}, "gait"},
    {"predictive_off",  // it acts on contacts that close: a landing (the base drops from 3 cm)
     R"({"snake": {"start": {"height": 0.03}}, "simulation": {"predictive_contacts": false}})",
     {}},
    {"set", "{}", {"--set", "control.kp_h=250", "--set", "gait.amplitude_deg=35"}},
    {"minimal", nullptr, {}},  // only the required keys: the other feature on an empty scene
};

struct Pair {
  int a, b;
};

std::vector<Pair> pairs() {
  std::vector<Pair> v;
  const int n = static_cast<int>(kFeatures.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const std::string ga = kFeatures[a].group, gb = kFeatures[b].group;
      if (!ga.empty() && ga == gb) continue;
      v.push_back(Pair{a, b});
    }
  return v;
}

// The scene of a set of features (indices), written to the folder; its extra arguments.
fs::path compose(const TempDir& d, const std::vector<int>& features, const std::string& tag,
                 std::vector<std::string>& args) {
  bool minimal = false;
  for (int f : features) minimal = minimal || kFeatures[f].patch == nullptr;
  json scene = minimal ? json::object() : json::parse(kBase);
  if (minimal && !features.empty()) scene["simulation"] = {{"duration", 2}};
  for (int f : features) {
    if (kFeatures[f].patch == nullptr) continue;
    scene.merge_patch(json::parse(kFeatures[f].patch));
    args.insert(args.end(), kFeatures[f].args.begin(), kFeatures[f].args.end());
  }
  // A minimal scene of 11 links: the tabulated gait's 4 joints need 5.
  if (minimal && scene.contains("gait") && scene["gait"].value("type", "") == "reference")
    scene["snake"] = {{"links", 5}};
  return fs::path(d.write(tag + ".json", scene.dump(2)));
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.empty()) return INFINITY;
  double worst = 0.0;
  for (size_t k = 1; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
  return worst;
}

class FeaturePairs : public ::testing::TestWithParam<Pair> {};

TEST_P(FeaturePairs, RunHonestlyRepeatAndEachActs) {
  const Pair p = GetParam();
  TempDir d;
  write_support_files(d);
  std::vector<std::string> args_ab, args_a, args_b;
  const fs::path ab = compose(d, {p.a, p.b}, "ab", args_ab);
  const Outcome o = run_and_repeat(d, ab, "ab", args_ab);
  if (o.code != 0) return;
  // Honest: a finished run says ok; no NaN; joints and contacts within bounds.
  const long unconverged = o.summary["solver"].value("unconverged_steps", -1L);
  EXPECT_EQ(o.summary.value("status", ""), unconverged == 0 ? "ok" : "unconverged")
      << o.summary.dump();
  EXPECT_LT(unconverged, 20) << o.summary.dump();
  EXPECT_EQ(o.trajectory.find("nan"), std::string::npos);
  EXPECT_LT(o.summary.value("max_joint_gap", 1.0), 1e-3) << o.summary.dump();
  EXPECT_LT(o.summary.value("max_penetration", 1.0), 5e-3) << o.summary.dump();  // landing
  // Each feature acts: without it, the end state differs.
  const bool a_minimal = kFeatures[p.a].patch == nullptr,
             b_minimal = kFeatures[p.b].patch == nullptr;
  const fs::path only_a = compose(d, {p.a}, "a", args_a), only_b = compose(d, {p.b}, "b", args_b);
  const Outcome oa = run(only_a, d.path / "a_out", args_a);
  const Outcome ob = run(only_b, d.path / "b_out", args_b);
  ASSERT_EQ(oa.code, 0) << oa.log;
  ASSERT_EQ(ob.code, 0) << ob.log;
  if (!a_minimal) {  // the minimal scene's own effect is the other feature's run on defaults
    EXPECT_GT(max_difference(o.last, ob.last), 1e-6)
        << kFeatures[p.a].name << " does not act together with " << kFeatures[p.b].name;
  }
  if (!b_minimal) {
    EXPECT_GT(max_difference(o.last, oa.last), 1e-6)
        << kFeatures[p.b].name << " does not act together with " << kFeatures[p.a].name;
  }
}

INSTANTIATE_TEST_SUITE_P(Pairs, FeaturePairs, ::testing::ValuesIn(pairs()), [](const auto& i) {
  return std::string(kFeatures[i.param.a].name) + "_x_" + kFeatures[i.param.b].name;
});

}  // namespace
