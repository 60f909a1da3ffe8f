// Scene keys of the gaits and the inclined ground: the types' defaults, the vertical wave,
// `reference` gaits read from a CSV (errors name file:line:column), ground.slope_deg.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/gait.hpp"
#include "scene/scene.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

using snake::GaitParams;
using snake::io::parse_scene;
using snake::io::SceneLoad;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

using snake::test::TempDir;

std::string first_error(const SceneLoad& r) { return r.errors.empty() ? "" : r.errors[0]; }

TEST(GaitScene, SidewindingAndRollingDefaultsAndTheVerticalWave) {
  SceneLoad r = parse_scene(R"({"gait": {"type": "sidewinding"}, "ground": {}})", "s.json", ".");
  ASSERT_TRUE(r.ok) << first_error(r);
  const GaitParams& g = r.scene.model.gait;
  EXPECT_EQ(g.type, GaitParams::Type::Sidewinding);
  EXPECT_NEAR(g.A_v, 15.0 * kDeg, 1e-15);
  EXPECT_NEAR(g.phi_v, 90.0 * kDeg, 1e-15);
  EXPECT_EQ(g.omega_v, g.omega_h);  // the vertical frequency and offset follow the horizontal
  EXPECT_EQ(g.delta_v, g.delta_h);
  r = parse_scene(R"({"gait": {"type": "rolling", "amplitude_deg": 12}})", "s.json", ".");
  ASSERT_TRUE(r.ok) << first_error(r);
  EXPECT_NEAR(r.scene.model.gait.A_v, 12.0 * kDeg, 1e-15);  // rolling: A_v = A_h by default
  EXPECT_EQ(r.scene.model.gait.delta_h, 0.0);
  r = parse_scene(R"({"gait": {"type": "sidewinding", "frequency_deg_per_s": 90,
      "vertical_amplitude_deg": 20, "vertical_frequency_deg_per_s": 180,
      "vertical_phase_offset_deg": 30, "vertical_direction_deg": -5, "vertical_phase_deg": 45}})",
                  "s.json", ".");
  ASSERT_TRUE(r.ok) << first_error(r);
  const GaitParams& h = r.scene.model.gait;
  EXPECT_NEAR(h.A_v, 20 * kDeg, 1e-15);
  EXPECT_NEAR(h.omega_v, 180 * kDeg, 1e-15);
  EXPECT_NEAR(h.delta_v, 30 * kDeg, 1e-15);
  EXPECT_NEAR(h.psi_v, -5 * kDeg, 1e-15);
  EXPECT_NEAR(h.phi_v, 45 * kDeg, 1e-15);
  r = parse_scene(R"({"gait": {"type": "crawl"}})", "s.json", ".");
  EXPECT_EQ(first_error(r),
            "s.json: gait.type: unknown gait type \"crawl\" (expected lateral_undulation, "
            "sidewinding, rolling, none, reference)");
}

TEST(GaitScene, ReferenceGaitReadsItsCsvRelativeToTheScene) {
  TempDir dir;
  dir.write("g.csv", "t,alpha_h_1,alpha_h_2,alpha_v_1,alpha_v_2\n0,0,10,20,30\n\n2,10,10,0,-30\n");
  const std::string scene =
      R"({"snake": {"links": 3}, "gait": {"type": "reference", "file": "g.csv"}})";
  SceneLoad r = parse_scene(scene, "s.json", dir.path.string());
  ASSERT_TRUE(r.ok) << first_error(r);
  const GaitParams& g = r.scene.model.gait;
  ASSERT_EQ(g.table_t.size(), 2u);
  const snake::JointReference a = snake::gait_reference(g, 2, 0, 1.0);
  EXPECT_NEAR(a.alpha_h, 5.0 * kDeg, 1e-15);
  EXPECT_NEAR(a.alpha_v, 10.0 * kDeg, 1e-15);
  EXPECT_NEAR(snake::gait_reference(g, 2, 1, 5.0).alpha_v, -30.0 * kDeg, 1e-15);  // held
}

TEST(GaitScene, ReferenceCsvErrorsNameFileLineAndColumn) {
  TempDir dir;
  struct Case {
    const char* csv;
    const char* error;
  } cases[] = {
      {"t,alpha_h_1,alpha_v_1\n0,1\n", "g.csv:2:4: too few columns: 2, expected 3"},
      {"t,alpha_h_1,alpha_v_1\n0,1,x\n", "g.csv:2:5: not a finite number: \"x\""},
      {"t,alpha_h_1,alpha_v_1\n0,1,2\n0,1,2\n", "g.csv:3:1: t must increase from row to row"},
      {"t,alpha_h_1\n0,1,2\n",
       "g.csv:1:12: header has 2 columns, expected 3 (t, alpha_h_1..alpha_h_1, "
       "alpha_v_1..alpha_v_1)"},
      {"t,alpha_h_1,alpha_v_2\n0,1,2\n",
       "g.csv:1:13: header column 3 is \"alpha_v_2\", expected \"alpha_v_1\""},
      {"t,alpha_h_1,alpha_v_1\n0,1,2,3\n", "g.csv:2:7: too many columns: 4, expected 3"},
      {"t,alpha_h_1,alpha_v_1\n", "g.csv:2:1: no data rows"},
  };
  for (const Case& c : cases) {
    dir.write("g.csv", c.csv);
    SceneLoad r =
        parse_scene(R"({"snake": {"links": 2}, "gait": {"type": "reference", "file": "g.csv"}})",
                    "s.json", dir.path.string());
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(first_error(r), std::string("s.json: gait.file: ") + c.error) << c.csv;
  }
  SceneLoad r = parse_scene(R"({"gait": {"type": "reference"}})", "s.json", dir.path.string());
  EXPECT_EQ(first_error(r), "s.json: gait.file: required field missing (gait.type reference)");
  r = parse_scene(R"({"gait": {"type": "reference", "file": "none.csv"}})", "s.json",
                  dir.path.string());
  EXPECT_EQ(first_error(r), "s.json: gait.file: Unable to open file \"none.csv\"");
}

TEST(GaitScene, GroundSlopeKeys) {
  SceneLoad r = parse_scene(R"({"ground": {"slope_deg": 10, "downhill_deg": 90}})", "s.json", ".");
  ASSERT_TRUE(r.ok) << first_error(r);
  const snake::Model& m = r.scene.model;
  EXPECT_NEAR(m.ground_slope, 10 * kDeg, 1e-15);
  // the normal leans towards the downhill direction (+y here)
  EXPECT_NEAR(m.ground_frame(0, 2), 0.0, 1e-15);
  EXPECT_NEAR(m.ground_frame(1, 2), std::sin(10 * kDeg), 1e-15);
  EXPECT_NEAR(m.ground_frame(2, 2), std::cos(10 * kDeg), 1e-15);
  r = parse_scene(R"({"ground": {"slope_deg": 90}})", "s.json", ".");
  EXPECT_EQ(first_error(r), "s.json: ground.slope_deg: must be < 90");
}

}  // namespace
