// Issue 19: the validator refuses or warns where a user is likely wrong: a key given twice
// (error), a non-convex mesh obstacle (error), ground friction below the slope of a tilted
// gravity (warning), a dt above the PD control's stability limit (warning).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scene/scene.hpp"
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

// With control.implicit_damping only the stiffness is explicit: the limit is where
// w2 dt^2 / 2 - c dt = 2 (52 ms for the paper's snake), and the README's dt 4e-3 runs of the
// implicit damping (measured: the paper scene completes at dt 0.04 s) are not warned about.
TEST(SceneChecks, ImplicitDampingMovesThePdStabilityLimit) {
  const double c = 2.0 * 20 / 0.045, w2 = 4.0 * 400 / 0.045;
  for (const char* damping : {"body", "joint"}) {
    const SceneLoad s =
        parse(std::string(R"({"control": {"implicit_damping": true, "damping": ")") + damping +
              R"("}, "simulation": {"dt": 0.004, "sample_rate": 100}})");
    ASSERT_TRUE(s.ok) << joined(s.errors);
    EXPECT_TRUE(s.warnings.empty()) << damping << ": " << joined(s.warnings);
    const double limit = snake::io::pd_stability_dt(s.scene.model);
    EXPECT_NEAR(0.5 * w2 * limit * limit - c * limit, 2.0, 1e-12) << damping;
    EXPECT_NEAR(limit, 0.05219, 1e-4) << damping;
  }
  const SceneLoad big = parse(R"({"control": {"implicit_damping": true},
                                  "simulation": {"dt": 0.06, "sample_rate": 10}})");
  ASSERT_TRUE(big.ok) << joined(big.errors);
  EXPECT_TRUE(has_line(big.warnings,
                       "scene.json: simulation.dt: dt = 0.06 s is above the "
                       "stability limit 0.0522 s"))
      << joined(big.warnings);
}

// Issue 25: the warnings follow the law in force (a real slope too, the anisotropic law's keys);
// box and mesh obstacles on an inclined ground must reach below it.
TEST(LawWarnings, RealSlopeSteeperThanTheFrictionAngleWarns) {
  // 20 deg (tan 0.364) on friction 0.05: before, no warning at all.
  const SceneLoad steep = parse(R"({"ground": {"slope_deg": 20}})");
  ASSERT_TRUE(steep.ok) << joined(steep.errors);
  ASSERT_EQ(steep.warnings.size(), 1u) << joined(steep.warnings);
  EXPECT_EQ(steep.warnings[0].rfind("scene.json: ground.slope_deg: ground.friction 0.05 is below "
                                    "the slope of the inclined plane",
                                    0),
            0u)
      << steep.warnings[0];
  EXPECT_NE(steep.warnings[0].find("20 deg"), std::string::npos) << steep.warnings[0];
  // Enough friction: none.
  EXPECT_TRUE(parse(R"({"ground": {"slope_deg": 20, "friction": 0.4}})").warnings.empty());
  // The anisotropic law: its largest coefficient counts, and the warning names its keys.
  EXPECT_TRUE(
      parse(R"({"ground": {"slope_deg": 20, "friction_along": 0.05, "friction_across": 0.5}})")
          .warnings.empty());
  const SceneLoad aniso =
      parse(R"({"ground": {"slope_deg": 20, "friction_along": 0.05, "friction_across": 0.3}})");
  ASSERT_EQ(aniso.warnings.size(), 1u) << joined(aniso.warnings);
  EXPECT_NE(aniso.warnings[0].find("ground.friction_along 0.05 and ground.friction_across 0.3"),
            std::string::npos)
      << aniso.warnings[0];
  EXPECT_EQ(aniso.warnings[0].find("ground.friction "), std::string::npos) << aniso.warnings[0];
}

TEST(LawWarnings, TiltedGravityWithTheAnisotropicLawNamesItsKeys) {
  // 10 deg of tilted gravity, anisotropic 0.05 / 0.1: before, the warning named
  // ground.friction, a key this scene does not use.
  const SceneLoad a = parse(
      R"({"ground": {"friction_along": 0.05, "friction_across": 0.1},
          "simulation": {"gravity": [1.7035, 0, -9.6609]}})");
  ASSERT_TRUE(a.ok) << joined(a.errors);
  ASSERT_EQ(a.warnings.size(), 1u) << joined(a.warnings);
  EXPECT_EQ(a.warnings[0].rfind("scene.json: simulation.gravity: ground.friction_along 0.05 and "
                                "ground.friction_across 0.1 are below the slope of the tilted "
                                "gravity",
                                0),
            0u)
      << a.warnings[0];
  // Across 0.3 > tan 10 deg: the law can hold the snake, no warning.
  EXPECT_TRUE(parse(R"({"ground": {"friction_along": 0.05, "friction_across": 0.3},
                        "simulation": {"gravity": [1.7035, 0, -9.6609]}})")
                  .warnings.empty());
  // Gravity tilted against an inclined plane so that it is normal to it: no slope, no warning.
  const double s = std::sin(20.0 * M_PI / 180.0), c = std::cos(20.0 * M_PI / 180.0);
  const std::string g = "[" + std::to_string(-9.81 * s) + ", 0, " + std::to_string(-9.81 * c) + "]";
  EXPECT_TRUE(parse(R"({"ground": {"slope_deg": 20}, "simulation": {"gravity": )" + g + "}}")
                  .warnings.empty());
}

TEST(ObstaclesOnASlope, BoxesAndMeshesMustReachBelowThePlane) {
  // A box near the origin of a 10 deg plane reaches below it (1 m below z = 0): valid.
  EXPECT_TRUE(parse(R"({"ground": {"slope_deg": 10, "friction": 0.3},
                        "obstacles": [{"shape": "box", "center": [2, 0.5], "size": [0.3, 0.3, 0.3]},
                                      {"shape": "cylinder", "center": [-20, 0], "radius": 0.1}]})")
                  .ok);
  // 10 m downhill the plane is 1.76 m below z = 0: the snake could pass under the box.
  const SceneLoad far = parse(R"({"ground": {"slope_deg": 10, "friction": 0.3},
      "obstacles": [{"shape": "box", "center": [10, 0], "size": [0.3, 0.3, 0.3]}]})");
  EXPECT_FALSE(far.ok);
  ASSERT_FALSE(far.errors.empty());
  EXPECT_NE(far.errors[0].find("obstacles[0]: does not reach below the inclined ground"),
            std::string::npos)
      << joined(far.errors);
  // A mesh standing on z = 0 uphill of the origin: the plane under it is above its bottom; the
  // same mesh downhill of the origin leaves a gap under it.
  snake::test::TempDir dir("combo_checks_");
  dir.write("cube.obj",
            "v -0.1 -0.1 0\nv 0.1 -0.1 0\nv 0.1 0.1 0\nv -0.1 0.1 0\n"
            "v -0.1 -0.1 0.2\nv 0.1 -0.1 0.2\nv 0.1 0.1 0.2\nv -0.1 0.1 0.2\n"
            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const std::string base = dir.path.string();
  EXPECT_TRUE(parse_scene(R"({"ground": {"slope_deg": 10, "friction": 0.3},
      "obstacles": [{"shape": "mesh", "file": "cube.obj", "center": [-1, 1]}]})",
                          "s.json", base)
                  .ok);
  const SceneLoad gap = parse_scene(R"({"ground": {"slope_deg": 10, "friction": 0.3},
      "obstacles": [{"shape": "mesh", "file": "cube.obj", "center": [1, 1]}]})",
                                    "s.json", base);
  EXPECT_FALSE(gap.ok);
  ASSERT_FALSE(gap.errors.empty());
  EXPECT_NE(gap.errors[0].find("s.json: obstacles[0]: does not reach below the inclined ground"),
            std::string::npos)
      << joined(gap.errors);
}

}  // namespace
