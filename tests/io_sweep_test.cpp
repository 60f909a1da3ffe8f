// scene/scene_override (--set), scene/obstacle_field (random and rows), sweep/sweep_spec and
// sweep/sweep_results: paths, values and error lines; generated fields against their definitions;
// grid and random cases, perturbations; the CSV tables and reading back complete rows.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/obstacle_field.hpp"
#include "scene/scene.hpp"
#include "scene/scene_override.hpp"
#include "sweep/sweep_results.hpp"
#include "sweep/sweep_spec.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

using nlohmann::json;
using namespace snake;
using namespace snake::io;

const std::string kPaper = std::string(SNAKESIM_ASSETS) + "/scenes/paper.json";

std::vector<SceneOverride> sets(const std::vector<std::string>& args) {
  std::vector<SceneOverride> out;
  for (const std::string& a : args) {
    SceneOverride o;
    std::string e;
    EXPECT_TRUE(parse_override(a, o, e)) << e;
    out.push_back(o);
  }
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

// ---- --set ---------------------------------------------------------------------------

TEST(SceneOverride, ValuesArePathsIntoTheJsonValidatedLikeTheFile) {
  const SceneLoad r = load_scene(
      kPaper, sets({"gait.amplitude_deg=20", "obstacles.2.radius=0.07", "gait.type=none",
                    "ground.friction=0.1", "obstacles.10={\"center\": [9, 0], \"radius\": 0.3}"}));
  ASSERT_TRUE(r.ok) << joined(r.errors);
  EXPECT_NEAR(r.scene.model.gait.A_h, 20.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(r.scene.model.gait.type, GaitParams::Type::None);  // "none" is no JSON: a string
  EXPECT_DOUBLE_EQ(r.scene.model.obstacles[2].radius, 0.07);
  EXPECT_DOUBLE_EQ(r.scene.model.ground_friction.mu_T, 0.1);
  ASSERT_EQ(r.scene.model.obstacles.size(), 11u);  // index 10 = one past the end appends
  EXPECT_DOUBLE_EQ(r.scene.model.obstacles[10].center.x(), 9.0);
  const SceneLoad none = load_scene(kPaper, sets({"ground=null"}));
  ASSERT_TRUE(none.ok);
  EXPECT_FALSE(none.scene.model.has_ground);
}

TEST(SceneOverride, ErrorsNameTheSetPath) {
  const SceneLoad r = load_scene(
      kPaper, sets({"snake.radius=-1", "obstacles.2.radius=abc", "gait.foo=1",
                    "obstacles.12.radius=1", "snake.links.x=3", "snake.start={\"position\": 5}"}));
  EXPECT_FALSE(r.ok);
  const std::string e = joined(r.errors);
  EXPECT_NE(e.find("--set snake.radius: must be > 0\n"), std::string::npos) << e;
  EXPECT_NE(e.find("--set obstacles.2.radius: must be a number\n"), std::string::npos) << e;
  EXPECT_NE(e.find("--set gait.foo: unknown field\n"), std::string::npos) << e;
  EXPECT_NE(e.find("--set obstacles.12.radius: obstacles has 10 elements"), std::string::npos) << e;
  EXPECT_NE(e.find("--set snake.links.x: snake.links is not an object"), std::string::npos) << e;
  EXPECT_NE(e.find("--set snake.start: snake.start.position: must be an array of 2 numbers"),
            std::string::npos)
      << e;
  SceneOverride o;
  std::string err;
  EXPECT_FALSE(parse_override("gait.amplitude_deg", o, err));
  EXPECT_NE(err.find("expected KEY.PATH=VALUE"), std::string::npos);
  EXPECT_FALSE(parse_override("gait..x=1", o, err));
  EXPECT_EQ(field_of_path("obstacles.2.radius"), "obstacles[2].radius");
}

// ---- obstacle_field ------------------------------------------------------------------

SceneLoad with_field(const std::string& field) {
  return load_scene(kPaper, sets({"obstacles=[]", "obstacle_field=" + field}));
}

TEST(ObstacleField, RowsIsThePaperLayout) {
  const SceneLoad paper = load_scene(kPaper);
  const SceneLoad rows =
      with_field(R"({"type": "rows", "x0": -1.2, "spacing": 0.8, "clearance": 0.15})");
  ASSERT_TRUE(rows.ok) << joined(rows.errors);
  ASSERT_EQ(rows.scene.model.obstacles.size(), 10u);
  for (size_t j = 0; j < 10; ++j) {
    const Obstacle& a = paper.scene.model.obstacles[j];
    const Obstacle& b = rows.scene.model.obstacles[j];
    EXPECT_NEAR((a.center - b.center).norm(), 0.0, 1e-12) << j;
    EXPECT_EQ(a.radius, b.radius) << j;
  }
  const SceneLoad cycled = with_field(
      R"({"type": "rows", "count": 5, "radii": [0.1, 0.2], "spacing": 1, "clearance": 0.3})");
  ASSERT_TRUE(cycled.ok) << joined(cycled.errors);
  ASSERT_EQ(cycled.scene.model.obstacles.size(), 5u);
  EXPECT_DOUBLE_EQ(cycled.scene.model.obstacles[4].radius, 0.1);
  EXPECT_DOUBLE_EQ(cycled.scene.model.obstacles[3].center.y(), 0.5);
  EXPECT_DOUBLE_EQ(cycled.scene.model.obstacles[4].center.y(), -0.4);
}

TEST(ObstacleField, RandomKeepsItsPromisesAndIsDeterministic) {
  const std::string spec =
      R"({"type": "random", "seed": 5, "region": [[-3, -2], [6, 2]], "density": 1.5,
                               "radius": [0.05, 0.2], "min_spacing": 0.3, "keep_clear": 0.25})";
  const SceneLoad a = with_field(spec), b = with_field(spec);
  ASSERT_TRUE(a.ok) << joined(a.errors);
  const auto& obs = a.scene.model.obstacles;
  ASSERT_EQ(obs.size(), 54u);  // round(1.5 * 9 * 4)
  const Model& m = a.scene.model;
  const double half = 0.5 * (m.n - 1) * m.link.L + m.link.L_GS;
  double min_gap = 1e9, min_clear = 1e9;
  for (size_t i = 0; i < obs.size(); ++i) {
    EXPECT_TRUE(obs[i].center.x() >= -3 && obs[i].center.x() <= 6 &&
                std::abs(obs[i].center.y()) <= 2);
    EXPECT_TRUE(obs[i].radius >= 0.05 && obs[i].radius <= 0.2);
    EXPECT_EQ(obs[i].center, b.scene.model.obstacles[i].center);  // same seed, same field
    const double x = std::clamp(obs[i].center.x(), -half, half);  // the snake lies on the x axis
    min_clear = std::min(min_clear, std::hypot(obs[i].center.x() - x, obs[i].center.y()) -
                                        obs[i].radius - m.link.L_SC);
    for (size_t j = 0; j < i; ++j)
      min_gap =
          std::min(min_gap, (obs[i].center - obs[j].center).norm() - obs[i].radius - obs[j].radius);
  }
  EXPECT_GE(min_gap, 0.3);
  EXPECT_LT(min_gap, 0.6);  // a field this dense has near neighbours
  EXPECT_GE(min_clear, 0.25);
  std::string other = spec;
  other.replace(other.find("\"seed\": 5"), 9, "\"seed\": 6");
  const SceneLoad c = with_field(other);
  ASSERT_TRUE(c.ok);
  EXPECT_NE(c.scene.model.obstacles[0].center, obs[0].center);
}

// Issue 18 (nothing hung): the largest field the validator admits, 1e5 obstacles, with a
// spacing to keep: each candidate is tested against its neighbours only, so this takes a
// fraction of a second (against every placed obstacle it took minutes, and hours when most
// candidates were refused). The promise is checked on a sample against all obstacles.
TEST(ObstacleField, LargestRandomFieldIsPlacedWithoutTestingEveryPair) {
  const std::string spec = R"({"type": "random", "seed": 3, "region": [[-100, -100], [150, 100]],
                               "density": 2, "radius": [0.05, 0.1], "min_spacing": 0.2})";
  const SceneLoad a = with_field(spec);
  ASSERT_TRUE(a.ok) << joined(a.errors);
  const auto& obs = a.scene.model.obstacles;
  ASSERT_EQ(obs.size(), 100000u);  // 2 * 250 * 200, the limit kMaxFieldObstacles
  double min_gap = 1e9;
  for (size_t i = 0; i < obs.size(); i += 499)
    for (size_t j = 0; j < obs.size(); ++j)
      if (j != i)
        min_gap = std::min(min_gap,
                           (obs[i].center - obs[j].center).norm() - obs[i].radius - obs[j].radius);
  EXPECT_GE(min_gap, 0.2);
  EXPECT_LT(min_gap, 0.5);  // near neighbours exist: the spacing was enforced, not avoided
}

TEST(ObstacleField, BadSpecsNameTheirField) {
  const SceneLoad r =
      with_field(R"({"type": "random", "region": [[0, 0], [1]], "density": -1, "foo": 2})");
  const std::string e = joined(r.errors);
  EXPECT_NE(e.find("--set obstacle_field: obstacle_field.region: must be [[x0, y0], [x1, y1]]"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("obstacle_field.density: must be >= 0"), std::string::npos) << e;
  EXPECT_NE(e.find("obstacle_field.foo: unknown field"), std::string::npos) << e;
  const SceneLoad full = with_field(
      R"({"type": "random", "region": [[2, -1], [4, 1]], "density": 50, "min_spacing": 0.3})");
  EXPECT_NE(joined(full.errors).find("obstacle_field.density: only "), std::string::npos)
      << joined(full.errors);
  EXPECT_NE(
      joined(with_field(R"({"type": "grid"})").errors).find("unknown obstacle field type \"grid\""),
      std::string::npos);
}

// ---- sweep files -----------------------------------------------------------------------

struct Dir : snake::test::TempDir {
  Dir() : snake::test::TempDir("snakesim_sweep_") {}
};

TEST(SweepSpec, GridRandomAndPerturbations) {
  Dir d;
  const std::string path = d.write("s.json", R"({"scene": ")" + kPaper + R"(",
    "set": {"simulation.duration": 1},
    "axes": {"gait.amplitude_deg": [20, 30], "ground.friction": {"from": 0.01, "to": 1, "steps": 3, "log": true}},
    "repeats": 3, "seed": 4})");
  SweepPlan p;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sweep(path, sets({"simulation.dt=0.002"}), p, errors)) << joined(errors);
  ASSERT_EQ(p.cases.size(), 6u);
  EXPECT_EQ(p.jobs(), 18);
  EXPECT_EQ(p.axes[0], "gait.amplitude_deg");  // the file's order, not alphabetical
  EXPECT_EQ(p.cases[0][0], "20");
  EXPECT_EQ(p.cases[1][1], "0.1");  // geometric: 0.01, 0.1, 1
  EXPECT_NEAR(std::stod(p.cases[1][1]), 0.1, 1e-15);
  EXPECT_EQ(p.cases[5][0], "30");
  EXPECT_EQ(p.cases[5][1], "1.0");
  const SceneLoad s = case_scene(p, 5, 0);
  ASSERT_TRUE(s.ok) << joined(s.errors);
  EXPECT_DOUBLE_EQ(s.scene.options.step.dt, 0.002);  // the command line's --set
  EXPECT_DOUBLE_EQ(s.scene.options.run.duration, 1.0);
  EXPECT_DOUBLE_EQ(s.scene.model.ground_friction.mu_T, 1.0);
  EXPECT_EQ(s.scene.start.position, Eigen::Vector2d::Zero());  // repeat 0: unperturbed
  double dx = 0, dy = 0, dh = 0;
  perturbation(p, 2, dx, dy, dh);
  const SceneLoad s2 = case_scene(p, 5, 2);
  EXPECT_DOUBLE_EQ(s2.scene.start.position.x(), dx);
  EXPECT_NEAR(s2.scene.start.heading, dh * M_PI / 180.0, 1e-15);
  EXPECT_TRUE(std::abs(dx) <= 1e-3 && std::abs(dy) <= 1e-3 && std::abs(dh) <= 0.1 && dx != 0.0);
  double ex = 0, ey = 0, eh = 0;
  perturbation(p, 1, ex, ey, eh);
  EXPECT_NE(ex, dx);
  // random mode: samples within the ranges, the same for the same seed
  const std::string rpath =
      d.write("r.json", R"({"scene": ")" + kPaper + R"(", "mode": "random", "samples": 50,
    "axes": {"gait.amplitude_deg": {"from": 10, "to": 40}, "gait.type": ["none", "lateral_undulation"]}})");
  SweepPlan r1, r2;
  ASSERT_TRUE(load_sweep(rpath, {}, r1, errors) && load_sweep(rpath, {}, r2, errors))
      << joined(errors);
  ASSERT_EQ(r1.cases.size(), 50u);
  int none = 0;
  for (size_t c = 0; c < 50; ++c) {
    const double a = std::stod(r1.cases[c][0]);
    EXPECT_TRUE(a >= 10 && a < 40);
    none += r1.cases[c][1] == "\"none\"";
  }
  EXPECT_TRUE(none > 10 && none < 40) << none;
  EXPECT_EQ(r1.resolved_json, r2.resolved_json);
}

TEST(SweepSpec, BadFilesAndBadCases) {
  Dir d;
  SweepPlan p;
  std::vector<std::string> errors;
  const std::string bad =
      d.write("b.json", R"({"scene": "nope.json", "axes": {"a": [], "b": {"from": 1}},
    "mode": "grid", "repeats": 0, "extra": 1})");
  EXPECT_FALSE(load_sweep(bad, {}, p, errors));
  const std::string e = joined(errors);
  EXPECT_NE(e.find("b.json: extra: unknown field"), std::string::npos) << e;
  EXPECT_NE(e.find("b.json: scene: "), std::string::npos) << e;
  EXPECT_NE(e.find("b.json: axes.a: must list at least one value"), std::string::npos) << e;
  EXPECT_NE(e.find("b.json: axes.b: to: required field missing"), std::string::npos) << e;
  EXPECT_NE(e.find("b.json: repeats: must be an integer from 1"), std::string::npos) << e;
  errors.clear();
  const std::string ok =
      d.write("o.json", R"({"scene": ")" + kPaper + R"(", "axes": {"snake.radius": [0.05, -1]}})");
  ASSERT_TRUE(load_sweep(ok, {}, p, errors)) << joined(errors);
  EXPECT_TRUE(case_scene(p, 0, 0).ok);
  const SceneLoad b = case_scene(p, 1, 0);
  ASSERT_FALSE(b.ok);
  EXPECT_EQ(b.errors[0], "axes.snake.radius: must be > 0");
}

TEST(SweepResults, TablesAndResume) {
  Dir d;
  const std::string path = d.write("s.json", R"({"scene": ")" + kPaper + R"(",
    "axes": {"gait.type": ["none", "a,b"]}, "repeats": 2})");
  SweepPlan p;
  std::vector<std::string> errors;
  ASSERT_TRUE(load_sweep(path, {}, p, errors)) << joined(errors);
  std::map<long, JobRecord> rec;
  CaseOutcome o;
  o.x_cg_end = 1.0;
  o.distance = 2.0;
  for (int r = 0; r < 2; ++r) {
    o.distance = 2.0 + r;
    rec[r].row = result_row(p, 0, r, outcome_cells(o));
    rec[r].has_timing = true;
    rec[r].wall_seconds = 0.5;
  }
  rec[2].row = result_row(p, 1, 0, outcome_cells(invalid_outcome({"x: bad, really"})));
  const std::string results = results_csv(p, rec);
  EXPECT_EQ(results.substr(0, results.find('\n')),
            "case,repeat,gait.type,status,stop_reason,x_cg_end,y_cg_end,distance,mean_speed,"
            "cost_of_transport,max_penetration,unconverged_steps,steps,message");
  EXPECT_NE(results.find("\n0,1,none,ok,completed,1,0,3,0,nan,0,0,0,\n"), std::string::npos)
      << results;
  EXPECT_NE(results.find("\n1,0,\"a,b\",invalid,invalid_scene,nan,"), std::string::npos) << results;
  EXPECT_NE(results.find(",\"x: bad, really\"\n"), std::string::npos) << results;
  // case 1 has one of its two repeats: no summary row yet
  const std::string summary = summary_csv(p, rec);
  EXPECT_EQ(summary,
            "gait.type,repeats,distance_mean,distance_std,distance_min,distance_max,x_cg_end_mean,"
            "x_cg_end_std,x_cg_end_min,x_cg_end_max,missing\n"
            "none,2,2.5,0.70710678118654757,2,3,1,0,1,1,0\n");
  // reading back: complete rows kept, a torn last line and foreign rows dropped
  const std::string timing = timing_csv(rec, p);
  const auto back = read_complete_rows(p, results + "1,1,\"a,b\",ok,compl", timing);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back.at(1).row, rec[1].row);
  EXPECT_TRUE(back.at(1).has_timing);
  EXPECT_EQ(results_csv(p, back), results);
  EXPECT_TRUE(read_complete_rows(p, "case,repeat,other\n0,0,x\n", "").empty());
  std::string tampered = results;
  tampered.replace(tampered.find("\n0,1,none"), 9, "\n0,1,nonx");
  EXPECT_EQ(read_complete_rows(p, tampered, "").size(), 2u);
}

}  // namespace
