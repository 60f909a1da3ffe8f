// Scene keys of issue 12: ground.friction_along / friction_across (anisotropic friction: both or
// neither, each > 0, not with ground.friction) and simulation.max_correction_speed (> 0).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace {

using snake::io::parse_scene;
using snake::io::SceneLoad;

SceneLoad parse(const std::string& text) { return parse_scene(text, "scene.json", "."); }

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& e : v) s += e + "\n";
  return s;
}

TEST(SceneFriction, AlongAndAcrossMakeTheGroundAnisotropic) {
  const SceneLoad r = parse(R"({"ground": {"friction_along": 0.05, "friction_across": 0.5}})");
  ASSERT_TRUE(r.ok) << joined(r.errors);
  EXPECT_TRUE(r.scene.model.ground_friction.anisotropic());
  EXPECT_DOUBLE_EQ(r.scene.model.ground_friction.mu_along, 0.05);
  EXPECT_DOUBLE_EQ(r.scene.model.ground_friction.mu_across, 0.5);
  const SceneLoad iso = parse(R"({"ground": {"friction": 0.3}})");
  ASSERT_TRUE(iso.ok);
  EXPECT_FALSE(iso.scene.model.ground_friction.anisotropic());
}

TEST(SceneFriction, BadCombinationsNameTheField) {
  struct Case {
    const char* text;
    const char* line;
  };
  const Case cases[] = {
      {R"({"ground": {"friction_along": 0.05}})",
       "scene.json: ground.friction_across: must be given with ground.friction_along"},
      {R"({"ground": {"friction_across": 0.5}})",
       "scene.json: ground.friction_along: must be given with ground.friction_across"},
      {R"({"ground": {"friction": 0.1, "friction_along": 0.05, "friction_across": 0.5}})",
       "scene.json: ground.friction: not together with ground.friction_along and friction_across"},
      {R"({"ground": {"friction_along": 0, "friction_across": 0.5}})",
       "scene.json: ground.friction_along: must be > 0"},
      {R"({"ground": {"friction_along": 0.05, "friction_across": "x"}})",
       "scene.json: ground.friction_across: must be a number"},
      {R"({"simulation": {"max_correction_speed": 0}})",
       "scene.json: simulation.max_correction_speed: must be > 0"},
  };
  for (const Case& c : cases) {
    const SceneLoad r = parse(c.text);
    EXPECT_FALSE(r.ok) << c.text;
    EXPECT_EQ(joined(r.errors), std::string(c.line) + "\n") << c.text;
  }
}

TEST(SceneFriction, MaxCorrectionSpeedIsRead) {
  const SceneLoad r = parse(R"({"simulation": {"max_correction_speed": 0.5}})");
  ASSERT_TRUE(r.ok) << joined(r.errors);
  EXPECT_DOUBLE_EQ(r.scene.options.step.max_correction_speed, 0.5);
  EXPECT_DOUBLE_EQ(parse("{}").scene.options.step.max_correction_speed, 0.1);
}

TEST(SceneFriction, ShippedAnisotropicScene) {
  const SceneLoad r =
      snake::io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/anisotropic_open_ground.json");
  ASSERT_TRUE(r.ok) << joined(r.errors);
  EXPECT_TRUE(r.scene.model.ground_friction.anisotropic());
  EXPECT_DOUBLE_EQ(r.scene.model.ground_friction.mu_along, 0.05);
  EXPECT_DOUBLE_EQ(r.scene.model.ground_friction.mu_across, 0.5);
  EXPECT_TRUE(r.scene.model.obstacles.empty());
}

}  // namespace
