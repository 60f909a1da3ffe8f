// The scene's terrain section (scene/scene_terrain.cpp): each piece's keys are checked and reported
// as the other sections' are ("<file>: terrain[K].<field>: <message>"), and defaults hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "scene/scene.hpp"
#include "tests/test_temp_dir.hpp"

namespace snake::io {
namespace {

bool has(const SceneLoad& r, const std::string& line) {
  return std::find(r.errors.begin(), r.errors.end(), line) != r.errors.end();
}

std::string all(const SceneLoad& r) {
  std::string s;
  for (const std::string& e : r.errors) s += e + "\n";
  return s;
}

TEST(SceneTerrain, EveryProblemOfAPieceNamesItsField) {
  const SceneLoad r = parse_scene(R"({"terrain": [
      {"center": [1, 0]},
      {"type": "box", "size": [1, 0, 0.1], "yaw_deg": "a", "colour": 3},
      {"type": "heightfield", "cell": -1},
      {"type": "mesh", "file": ""},
      {"type": "ramp"},
      7]})",
                                  "t.json", ".");
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(has(r, "t.json: terrain[0].type: required field missing")) << all(r);
  EXPECT_TRUE(has(r, "t.json: terrain[1].center: required field missing")) << all(r);
  EXPECT_TRUE(has(r, "t.json: terrain[1].size: every extent must be > 0")) << all(r);
  EXPECT_TRUE(has(r, "t.json: terrain[1].yaw_deg: must be a number")) << all(r);
  EXPECT_TRUE(has(r, "t.json: terrain[1].colour: unknown field")) << all(r);
  EXPECT_TRUE(has(r, "t.json: terrain[2].cell: must be > 0")) << all(r);
  EXPECT_TRUE(has(r, "t.json: terrain[2].file: required field missing")) << all(r);
  EXPECT_TRUE(has(r, "t.json: terrain[3].file: must not be empty")) << all(r);
  EXPECT_TRUE(has(r,
                  "t.json: terrain[4].type: unknown terrain type \"ramp\" (expected mesh, "
                  "heightfield, box)"))
      << all(r);
  EXPECT_TRUE(has(r, "t.json: terrain[5]: must be an object")) << all(r);
  EXPECT_EQ(r.errors.size(), 10u) << all(r);
}

TEST(SceneTerrain, DefaultsAndAFileBesideTheScene) {
  snake::test::TempDir dir("snakesim_terrain_");
  dir.write("h.csv", "0,0,0\n0,0.01,0\n");
  const std::string scene = dir.write("s.json", R"({"ground": {"friction": 0.3}, "terrain": [
      {"type": "heightfield", "file": "h.csv"},
      {"type": "box", "center": [2, 0], "size": [1, 1, 0.1], "friction": 0.7}]})");
  const SceneLoad r = load_scene(scene);
  ASSERT_TRUE(r.ok) << all(r);
  ASSERT_EQ(r.scene.model.terrain.size(), 2u);
  const TerrainPiece& h = r.scene.model.terrain[0];
  EXPECT_EQ(h.cell, 0.02);     // the README's default
  EXPECT_EQ(h.friction, 0.3);  // the ground's
  EXPECT_EQ(h.rows, 2);
  EXPECT_EQ(h.cols, 3);
  EXPECT_EQ(h.triangles.size(), 4u);  // two per cell, 1 x 2 cells
  EXPECT_EQ(r.scene.model.terrain[1].friction, 0.7);
  EXPECT_EQ(r.keys.count("terrain[].cell"), 1u);
  const SceneLoad missing =
      parse_scene(R"({"terrain": [{"type": "mesh", "file": "nowhere.obj"}]})", "m.json", ".");
  EXPECT_TRUE(has(missing, "m.json: terrain[0].file: Unable to open file \"nowhere.obj\""))
      << all(missing);
}

}  // namespace
}  // namespace snake::io
