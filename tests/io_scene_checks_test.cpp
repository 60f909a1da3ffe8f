// Issue 19: the validator refuses or warns where a user is likely wrong: a key given twice
// (error), a non-convex mesh obstacle (error), ground friction below the slope of a tilted
// gravity (warning), a dt above the PD control's stability limit (warning).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/scene.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

using snake::io::parse_scene;
using snake::io::SceneLoad;

SceneLoad parse(const std::string& text) { return parse_scene(text, "scene.json", "."); }

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += "  " + l + "\n";
  return s;
}

bool has_line(const std::vector<std::string>& lines, const std::string& start) {
  for (const std::string& l : lines)
    if (l.rfind(start, 0) == 0) return true;
  return false;
}

TEST(SceneChecks, DuplicateKeysAreErrorsNamingTheField) {
  const SceneLoad a = parse(R"({"snake": {"radius": 0.1, "radius": 0.2}})");
  EXPECT_FALSE(a.ok);
  EXPECT_TRUE(has_line(a.errors, "scene.json: snake.radius: given more than once"))
      << joined(a.errors);
  const SceneLoad b = parse(R"({"gait": {}, "obstacles": [{"center": [5, 0], "radius": 0.1},
      {"center": [9, 0], "radius": 0.1, "center": [9, 1]}], "gait": {}})");
  EXPECT_FALSE(b.ok);
  EXPECT_TRUE(has_line(b.errors, "scene.json: obstacles[1].center: given more than once"))
      << joined(b.errors);
  EXPECT_TRUE(has_line(b.errors, "scene.json: gait: given more than once")) << joined(b.errors);
  EXPECT_EQ(b.errors.size(), 2u) << joined(b.errors);
  // Equal keys in different objects are fine.
  const SceneLoad c = parse(R"({"obstacles": [{"center": [5, 0], "radius": 0.1},
      {"center": [9, 0], "radius": 0.1}], "snake": {"start": {"position": [0, 0]}}})");
  EXPECT_TRUE(c.ok) << joined(c.errors);
}

TEST(SceneChecks, NonConvexMeshObstacleIsAnError) {
  snake::test::TempDir dir("snakesim_checks_");
  // An L-shaped prism (0.4 x 0.4 with a 0.2 x 0.2 corner cut away), 0.2 high: not convex.
  dir.write("l.obj",
            "v 0 0 0\nv 0.4 0 0\nv 0.4 0.2 0\nv 0.2 0.2 0\nv 0.2 0.4 0\nv 0 0.4 0\n"
            "v 0 0 0.2\nv 0.4 0 0.2\nv 0.4 0.2 0.2\nv 0.2 0.2 0.2\nv 0.2 0.4 0.2\nv 0 0.4 0.2\n"
            "f 1 6 5 4\nf 1 4 3 2\nf 7 8 9 10\nf 7 10 11 12\n"
            "f 1 2 8 7\nf 2 3 9 8\nf 3 4 10 9\nf 4 5 11 10\nf 5 6 12 11\nf 6 1 7 12\n");
  dir.write("cube.obj",
            "v -0.1 -0.1 0\nv 0.1 -0.1 0\nv 0.1 0.1 0\nv -0.1 0.1 0\n"
            "v -0.1 -0.1 0.2\nv 0.1 -0.1 0.2\nv 0.1 0.1 0.2\nv -0.1 0.1 0.2\n"
            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const std::string base = dir.path.string();
  const SceneLoad bad = parse_scene(
      R"({"obstacles": [{"shape": "mesh", "file": "l.obj", "center": [3, 0]}]})", "s.json", base);
  EXPECT_FALSE(bad.ok);
  EXPECT_TRUE(has_line(bad.errors, "s.json: obstacles[0].file: \"l.obj\": not convex"))
      << joined(bad.errors);
  const SceneLoad good =
      parse_scene(R"({"obstacles": [{"shape": "mesh", "file": "cube.obj", "center": [3, 0]}]})",
                  "s.json", base);
  EXPECT_TRUE(good.ok) << joined(good.errors);
}

TEST(SceneChecks, FrictionBelowTheSlopeOfTiltedGravityWarns) {
  // 10 degrees of tilt: tan = 0.176 > mu_T = 0.05 (the default).
  const SceneLoad tilted = parse(R"({"simulation": {"gravity": [1.7035, 0, -9.6609]}})");
  ASSERT_TRUE(tilted.ok) << joined(tilted.errors);
  ASSERT_EQ(tilted.warnings.size(), 1u) << joined(tilted.warnings);
  EXPECT_TRUE(has_line(tilted.warnings,
                       "scene.json: simulation.gravity: ground.friction 0.05 is "
                       "below the slope of the tilted gravity"))
      << joined(tilted.warnings);
  EXPECT_NE(tilted.warnings[0].find("10 deg"), std::string::npos) << tilted.warnings[0];
  // Enough friction, or no ground, or level gravity: no warning.
  EXPECT_TRUE(
      parse(R"({"ground": {"friction": 0.2}, "simulation": {"gravity": [1.7035, 0, -9.6609]}})")
          .warnings.empty());
  EXPECT_TRUE(parse(R"({"ground": null, "simulation": {"gravity": [1.7035, 0, -9.6609]}})")
                  .warnings.empty());
  EXPECT_TRUE(parse("{}").warnings.empty());
}

TEST(SceneChecks, DtAboveThePdStabilityLimitWarns) {
  const SceneLoad paper = parse("{}");
  // c dt + w2 dt^2 / 2 = 2 with c = 2 * 20 / 0.045, w2 = 4 * 400 / 0.045 (horizontal joints).
  const double c = 2.0 * 20 / 0.045, w2 = 4.0 * 400 / 0.045;
  const double limit = snake::io::pd_stability_dt(paper.scene.model);
  EXPECT_NEAR(limit, 2.157e-3, 2e-6);
  EXPECT_NEAR(c * limit + 0.5 * w2 * limit * limit, 2.0, 1e-12);
  EXPECT_TRUE(parse(R"({"simulation": {"dt": 0.002}})").warnings.empty());
  const SceneLoad big = parse(R"({"simulation": {"dt": 0.0025}})");
  ASSERT_TRUE(big.ok) << joined(big.errors);
  ASSERT_EQ(big.warnings.size(), 1u) << joined(big.warnings);
  EXPECT_TRUE(has_line(big.warnings,
                       "scene.json: simulation.dt: dt = 0.0025 s is above the "
                       "stability limit 0.00216 s"))
      << joined(big.warnings);
  // Softer gains move the limit: half the damping and a quarter of the stiffness.
  const SceneLoad soft = parse(R"({"control": {"kp_h": 100, "kd_h": 10, "kp_v": 100, "kd_v": 10},
                                   "simulation": {"dt": 0.0025}})");
  EXPECT_GT(snake::io::pd_stability_dt(soft.scene.model), 0.0025);
  EXPECT_TRUE(soft.warnings.empty()) << joined(soft.warnings);
}

}  // namespace
