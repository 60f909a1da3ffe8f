// scene/scene: defaults, unit conversion, the contract's example and the shipped scenes (the table
// of bad scenes, each with the exact error line it must produce: io_scene_bad_test.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "scene/scene_json.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using snake::io::parse_scene;
using snake::io::SceneLoad;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

SceneLoad parse(const std::string& text, const std::string& base_dir = ".") {
  return parse_scene(text, "scene.json", base_dir);
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += "  " + l + "\n";
  return s;
}

using snake::test::TempDir;

const char* kCubeObj =
    "v -0.1 -0.1 0\nv 0.1 -0.1 0\nv 0.1 0.1 0\nv -0.1 0.1 0\n"
    "v -0.1 -0.1 0.2\nv 0.1 -0.1 0.2\nv 0.1 0.1 0.2\nv -0.1 0.1 0.2\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

// The example scene of the contract (README.md, "Scene files"), verbatim.
const char* kContractExample = R"({
  "snake": {
    "links": 11, "link_length": 0.269, "radius": 0.0795, "half_length": 0.1016,
    "mass": 7.0, "inertia_transverse": 0.0450, "inertia_axial": 0.0055,
    "start": { "position": [0.0, 0.0], "heading_deg": 0.0, "height": 0.0,
               "velocity": [0.0, 0.0, 0.0] }
  },
  "control": { "kp_h": 400, "kd_h": 20, "kp_v": 200, "kd_v": 10 },
  "gait": { "type": "lateral_undulation", "amplitude_deg": 30, "frequency_deg_per_s": 60,
            "phase_offset_deg": 50, "direction_deg": 0 },
  "ground": { "friction": 0.05 },
  "obstacles": [ { "shape": "cylinder", "center": [1.0, 0.35], "radius": 0.2 } ],
  "simulation": { "duration": 20.0, "dt": 0.001, "sample_rate": 100,
                  "gravity": [0.0, 0.0, -9.81] },
  "solver": { "r_N": 2.0, "r_H": 2.0, "r_T": 0.5, "tolerance": 1e-10, "max_iterations": 100 }
})";

// ---- defaults and conversions -----------------------------------------------------------

TEST(SceneLoad, EmptyObjectGivesThePapersValues) {
  const SceneLoad r = parse("{}");
  ASSERT_TRUE(r.ok) << joined(r.errors);
  const snake::Model& m = r.scene.model;
  EXPECT_EQ(m.n, 11);
  EXPECT_DOUBLE_EQ(m.link.L, 0.269);
  EXPECT_DOUBLE_EQ(m.link.L_SC, 0.0795);
  EXPECT_DOUBLE_EQ(m.link.L_GS, 0.1016);
  EXPECT_DOUBLE_EQ(m.link.m, 7.0);
  EXPECT_DOUBLE_EQ(m.link.Theta1, 0.0450);
  EXPECT_DOUBLE_EQ(m.link.Theta3, 0.0055);
  EXPECT_DOUBLE_EQ(m.control.K_hp, 400.0);
  EXPECT_DOUBLE_EQ(m.control.K_hd, 20.0);
  EXPECT_DOUBLE_EQ(m.control.K_vp, 200.0);
  EXPECT_DOUBLE_EQ(m.control.K_vd, 10.0);
  EXPECT_EQ(m.gait.type, snake::GaitParams::Type::LateralUndulation);
  EXPECT_DOUBLE_EQ(m.gait.A_h, 30.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.gait.omega_h, 60.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.gait.delta_h, 50.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.gait.psi_h, 0.0);
  EXPECT_DOUBLE_EQ(m.gait.ramp_time, 0.0);
  EXPECT_DOUBLE_EQ(m.ground_friction.mu_T, 0.05);
  EXPECT_TRUE(m.has_ground);  // contract: an omitted ground is the paper's ground
  EXPECT_DOUBLE_EQ(m.ground_friction.mu_T, 0.05);
  EXPECT_TRUE(m.obstacles.empty());
  EXPECT_EQ(m.gravity, Eigen::Vector3d(0.0, 0.0, -9.81));
  const snake::Options& o = r.scene.options;
  EXPECT_DOUBLE_EQ(o.run.duration, 20.0);
  EXPECT_DOUBLE_EQ(o.step.dt, 1e-3);
  EXPECT_DOUBLE_EQ(o.run.sample_rate, 100.0);
  EXPECT_DOUBLE_EQ(o.step.r_N, 2.0);
  EXPECT_DOUBLE_EQ(o.step.r_H, 2.0);
  EXPECT_DOUBLE_EQ(o.step.r_T, 0.5);
  EXPECT_DOUBLE_EQ(o.step.tolerance, 1e-10);
  EXPECT_EQ(o.step.max_iterations, 100);
  const snake::Options defaults;
  EXPECT_EQ(o.step.max_fallback_iterations, defaults.step.max_fallback_iterations);
  EXPECT_EQ(o.step.activation_tol, defaults.step.activation_tol);
  EXPECT_EQ(o.step.obstacle_margin, defaults.step.obstacle_margin);
  EXPECT_EQ(o.step.joint_projection, defaults.step.joint_projection);
  EXPECT_TRUE(o.step.predictive_contacts);
  EXPECT_EQ(o.step.friction_point, snake::FrictionPoint::SphereCentre);
  const snake::StartParams& s = r.scene.start;
  EXPECT_EQ(s.position, Eigen::Vector2d::Zero());
  EXPECT_EQ(s.heading, 0.0);
  EXPECT_EQ(s.height, 0.0);
  EXPECT_EQ(s.velocity, Eigen::Vector3d::Zero());
}

TEST(SceneLoad, GroundAbsentNullOrObject) {
  EXPECT_TRUE(parse("{}").scene.model.has_ground);  // absent: the paper's ground (issue 19)
  const SceneLoad null_ground = parse(R"({"ground": null})");
  ASSERT_TRUE(null_ground.ok) << joined(null_ground.errors);
  EXPECT_FALSE(null_ground.scene.model.has_ground);
  const SceneLoad empty_ground = parse(R"({"ground": {}})");
  ASSERT_TRUE(empty_ground.ok) << joined(empty_ground.errors);
  EXPECT_TRUE(empty_ground.scene.model.has_ground);
  EXPECT_DOUBLE_EQ(empty_ground.scene.model.ground_friction.mu_T, 0.05);
  const SceneLoad rough = parse(R"({"ground": {"friction": 0.3}})");
  ASSERT_TRUE(rough.ok) << joined(rough.errors);
  EXPECT_TRUE(rough.scene.model.has_ground);
  EXPECT_DOUBLE_EQ(rough.scene.model.ground_friction.mu_T, 0.3);
}

TEST(SceneLoad, DegreesBecomeRadians) {
  const SceneLoad r = parse(R"({
    "snake": {"start": {"heading_deg": 90, "position": [1, 2], "height": 0.5,
                        "velocity": [0.1, 0.2, 0.3]}},
    "gait": {"type": "none", "amplitude_deg": 45, "frequency_deg_per_s": 180,
             "phase_offset_deg": -90, "direction_deg": 10, "ramp_time": 2},
    "obstacles": [{"shape": "box", "center": [5, 5], "size": [1, 2, 3], "yaw_deg": 30}]
  })");
  ASSERT_TRUE(r.ok) << joined(r.errors);
  const snake::Model& m = r.scene.model;
  EXPECT_DOUBLE_EQ(r.scene.start.heading, 90.0 * kDeg);
  EXPECT_EQ(r.scene.start.position, Eigen::Vector2d(1, 2));
  EXPECT_DOUBLE_EQ(r.scene.start.height, 0.5);
  EXPECT_EQ(r.scene.start.velocity, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(m.gait.type, snake::GaitParams::Type::None);
  EXPECT_DOUBLE_EQ(m.gait.A_h, 45.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.gait.omega_h, 180.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.gait.delta_h, -90.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.gait.psi_h, 10.0 * kDeg);
  EXPECT_DOUBLE_EQ(m.gait.ramp_time, 2.0);
  ASSERT_EQ(m.obstacles.size(), 1u);
  EXPECT_EQ(m.obstacles[0].shape, snake::Obstacle::Shape::Box);
  EXPECT_DOUBLE_EQ(m.obstacles[0].yaw, 30.0 * kDeg);
  EXPECT_EQ(m.obstacles[0].size, Eigen::Vector3d(1, 2, 3));
}

TEST(SceneLoad, ContractExampleParses) {
  const SceneLoad r = parse(kContractExample);
  ASSERT_TRUE(r.ok) << joined(r.errors);
  const snake::Model& m = r.scene.model;
  EXPECT_TRUE(m.has_ground);
  EXPECT_DOUBLE_EQ(m.ground_friction.mu_T, 0.05);
  ASSERT_EQ(m.obstacles.size(), 1u);
  EXPECT_EQ(m.obstacles[0].shape, snake::Obstacle::Shape::Cylinder);
  EXPECT_EQ(m.obstacles[0].center, Eigen::Vector2d(1.0, 0.35));
  EXPECT_DOUBLE_EQ(m.obstacles[0].radius, 0.2);
  EXPECT_DOUBLE_EQ(m.obstacles[0].friction, 0.0);
  EXPECT_EQ(r.scene.path, "scene.json");
}

TEST(SceneLoad, ExtraOptions) {
  const SceneLoad r = parse(R"({
    "description": "extras beyond the contract",
    "simulation": {"activation_tol": 1e-8, "joint_projection": false, "obstacle_margin": 0.1,
                   "predictive_contacts": false,
                   "joint_projection_iterations": 2, "stick_velocity": 1e-5,
                   "impact_velocity": 0.05, "gravity": [0, 1, -9]},
    "solver": {"max_fallback_iterations": 50, "friction_point": "contact_point"},
    "obstacles": [{"center": [0, 3], "radius": 0.1, "friction": 0.4}]
  })");
  ASSERT_TRUE(r.ok) << joined(r.errors);
  const snake::Options& o = r.scene.options;
  EXPECT_DOUBLE_EQ(o.step.activation_tol, 1e-8);
  EXPECT_FALSE(o.step.joint_projection);
  EXPECT_FALSE(o.step.predictive_contacts);
  EXPECT_DOUBLE_EQ(o.step.obstacle_margin, 0.1);
  EXPECT_EQ(o.step.joint_projection_iterations, 2);
  EXPECT_DOUBLE_EQ(o.run.stick_velocity, 1e-5);
  EXPECT_DOUBLE_EQ(o.run.impact_velocity, 0.05);
  EXPECT_EQ(o.step.max_fallback_iterations, 50);
  EXPECT_EQ(o.step.friction_point, snake::FrictionPoint::ContactPoint);
  EXPECT_EQ(r.scene.model.gravity, Eigen::Vector3d(0, 1, -9));
  ASSERT_EQ(r.scene.model.obstacles.size(), 1u);
  EXPECT_EQ(r.scene.model.obstacles[0].shape, snake::Obstacle::Shape::Cylinder);  // default
  EXPECT_DOUBLE_EQ(r.scene.model.obstacles[0].friction, 0.4);
}

TEST(SceneLoad, IntegralFloatIsAnInteger) {
  const SceneLoad r = parse(R"({"snake": {"links": 5.0}})");
  ASSERT_TRUE(r.ok) << joined(r.errors);
  EXPECT_EQ(r.scene.model.n, 5);
}

TEST(SceneLoad, BelowZeroWithoutGroundIsFine) {
  const SceneLoad r = parse(R"({"ground": null, "snake": {"start": {"height": -1}}})");
  EXPECT_TRUE(r.ok) << joined(r.errors);
  const SceneLoad g = parse(R"({"snake": {"start": {"height": -1}}})");  // the default ground
  EXPECT_FALSE(g.ok);
}

TEST(SceneLoad, ObstacleTouchingButOutsideIsAccepted) {
  // Surface 1 mm off the capsule (radius 0.0795) of the straight snake on the x axis.
  const SceneLoad cyl = parse(R"({"obstacles": [{"center": [0.3, 0.2805], "radius": 0.2}]})");
  EXPECT_TRUE(cyl.ok) << joined(cyl.errors);
  // A box whose near face is at y = 0.0805; and one rotated 45 deg with a corner there.
  const SceneLoad box = parse(R"({"obstacles": [
      {"shape": "box", "center": [0, 0.2805], "size": [0.4, 0.4, 1]},
      {"shape": "box", "center": [0.5, -0.36334], "size": [0.4, 0.4, 1], "yaw_deg": 45}]})");
  EXPECT_TRUE(box.ok) << joined(box.errors);
  // Past the head (link 11 ends at x = 5 L + L_GS = 1.4466): a cylinder just beyond the cap.
  const SceneLoad ahead = parse(R"({"obstacles": [{"center": [1.63, 0.0], "radius": 0.1}]})");
  EXPECT_TRUE(ahead.ok) << joined(ahead.errors);
}

TEST(SceneLoad, OverlapFollowsStartPose) {
  // A cylinder at (0, 1) is clear of a snake along x but inside one along y.
  const char* obstacle = R"("obstacles": [{"center": [0, 1], "radius": 0.1}])";
  EXPECT_TRUE(parse(std::string("{") + obstacle + "}").ok);
  const SceneLoad turned =
      parse(std::string(R"({"snake": {"start": {"heading_deg": 90}}, )") + obstacle + "}");
  ASSERT_EQ(turned.errors.size(), 1u) << joined(turned.errors);
  EXPECT_EQ(turned.errors[0], "scene.json: obstacles[0].center: snake starts inside this obstacle");
  const SceneLoad moved =
      parse(std::string(R"({"snake": {"start": {"position": [0, 5]}}, )") + obstacle + "}");
  EXPECT_TRUE(moved.ok) << joined(moved.errors);
}

TEST(SceneLoad, MeshObstacleLoadsRelativeToSceneFile) {
  TempDir dir;
  fs::create_directories(dir.path / "meshes");
  dir.write("meshes/rock.obj", kCubeObj);
  const std::string scene = dir.write("scene.json", R"({"obstacles": [
      {"shape": "mesh", "file": "meshes/rock.obj", "center": [3, 1], "yaw_deg": 90,
       "scale": 2, "friction": 0.2}]})");
  const SceneLoad r = snake::io::load_scene(scene);
  ASSERT_TRUE(r.ok) << joined(r.errors);
  ASSERT_EQ(r.scene.model.obstacles.size(), 1u);
  const snake::Obstacle& ob = r.scene.model.obstacles[0];
  EXPECT_EQ(ob.shape, snake::Obstacle::Shape::Mesh);
  EXPECT_EQ(ob.mesh_vertices.size(), 8u);
  EXPECT_EQ(ob.mesh_triangles.size(), 12u);
  EXPECT_DOUBLE_EQ(ob.scale, 2.0);
  EXPECT_DOUBLE_EQ(ob.yaw, 90.0 * kDeg);
  double zmax = 0.0;
  for (const Eigen::Vector3d& v : ob.mesh_vertices) zmax = std::max(zmax, v.z());
  EXPECT_NEAR(zmax, 0.4, 1e-6);  // scaled (assimp reads floats)
  EXPECT_TRUE(fs::path(ob.mesh).is_absolute()) << ob.mesh;
  EXPECT_TRUE(fs::equivalent(ob.mesh, dir.path / "meshes" / "rock.obj"));
  EXPECT_EQ(r.scene.path, scene);
}

TEST(SceneLoad, MeshObstacleOverlapUsesFootprintAndHeight) {
  TempDir dir;
  dir.write("rock.obj", kCubeObj);  // 0.2 x 0.2 x 0.2 cube on z = 0
  const std::string inside = R"({"obstacles": [
      {"shape": "mesh", "file": "rock.obj", "center": [0.2, 0.15]}]})";
  const SceneLoad r = parse_scene(inside, "scene.json", dir.path.string());
  ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
  EXPECT_EQ(r.errors[0], "scene.json: obstacles[0].center: snake starts inside this obstacle");
  // The same rock with the snake lying above it (no ground, so any height is allowed).
  const std::string above = R"({"snake": {"start": {"height": 0.5}}, "obstacles": [
      {"shape": "mesh", "file": "rock.obj", "center": [0.2, 0.15]}]})";
  const SceneLoad a = parse_scene(above, "scene.json", dir.path.string());
  EXPECT_TRUE(a.ok) << joined(a.errors);
  // Clear of the snake in the plane.
  const std::string beside = R"({"obstacles": [
      {"shape": "mesh", "file": "rock.obj", "center": [0.2, 0.19]}]})";
  const SceneLoad b = parse_scene(beside, "scene.json", dir.path.string());
  EXPECT_TRUE(b.ok) << joined(b.errors);
}

TEST(SceneLoad, MissingFile) {
  TempDir dir;
  const std::string path = (dir.path / "nope.json").string();
  const SceneLoad r = snake::io::load_scene(path);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], path + ": cannot open file");
  const SceneLoad d = snake::io::load_scene(dir.path.string());
  ASSERT_EQ(d.errors.size(), 1u);
  // A directory is refused before it is opened (base/input_file.hpp), saying what it is.
  EXPECT_EQ(d.errors[0], dir.path.string() + ": not a regular file (a directory)");
}

TEST(SceneLoad, EmptyFileOnDisk) {
  TempDir dir;
  const std::string path = dir.write("empty.json", "\n  \n");
  const SceneLoad r = snake::io::load_scene(path);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], path + ": empty file");
}

TEST(SceneLoad, ReportsEveryProblem) {
  const SceneLoad r = parse(R"({
    "snake": {"radius": 0, "links": 0, "colour": "green"},
    "simulation": {"dt": -1},
    "obstacles": [{"shape": "cone"}, {"center": [9, 9], "radius": -1}]
  })");
  EXPECT_FALSE(r.ok);
  const std::vector<std::string> expected = {
      "scene.json: snake.links: must be >= 1",
      "scene.json: snake.radius: must be > 0",
      "scene.json: snake.colour: unknown field",
      "scene.json: simulation.dt: must be > 0",
      "scene.json: obstacles[0].shape: unknown shape \"cone\" (expected cylinder, box, mesh)",
      "scene.json: obstacles[1].radius: must be > 0",
  };
  EXPECT_EQ(r.errors, expected) << joined(r.errors);
}

TEST(SceneLoad, EveryShippedSceneLoads) {
  const fs::path dir = fs::path(SNAKESIM_ASSETS) / "scenes";
  int count = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    ++count;
    const SceneLoad r = snake::io::load_scene(e.path().string());
    EXPECT_TRUE(r.ok) << e.path() << "\n" << joined(r.errors);
  }
  EXPECT_GE(count, 3);
}

TEST(SceneLoad, PerLinkBodiesFromArrays) {
  const SceneLoad r = parse(R"({"snake": {"links": 3, "radius": [0.04, 0.06, 0.08],
                                          "mass": [2, 3, 9], "link_length": 0.3}})");
  ASSERT_TRUE(r.ok) << joined(r.errors);
  const snake::Model& m = r.scene.model;
  ASSERT_FALSE(m.uniform());
  ASSERT_EQ(m.bodies.size(), 3u);
  EXPECT_EQ(m.body(0).L_SC, 0.04);
  EXPECT_EQ(m.body(2).L_SC, 0.08);
  EXPECT_EQ(m.body(1).m, 3.0);
  EXPECT_EQ(m.body(2).L, 0.3);        // a number: every link
  EXPECT_EQ(m.body(1).L_GS, 0.1016);  // absent: the paper's
  EXPECT_EQ(m.body(0).Theta1, 0.0450);
  EXPECT_EQ(m.max_radius(), 0.08);
  EXPECT_DOUBLE_EQ(m.total_mass(), 14.0);
  // scene.json writes the arrays back (numbers where every link agrees) and reads the same.
  const nlohmann::json j = snake::io::scene_to_json(r.scene);
  EXPECT_TRUE(j["snake"]["radius"].is_array());
  EXPECT_TRUE(j["snake"]["link_length"].is_number());
  EXPECT_EQ(j["snake"]["mass"], nlohmann::json::array({2.0, 3.0, 9.0}));
  const SceneLoad back = parse(j.dump());
  ASSERT_TRUE(back.ok) << joined(back.errors);
  ASSERT_EQ(back.scene.model.bodies.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(back.scene.model.body(i).L_SC, m.body(i).L_SC);
    EXPECT_EQ(back.scene.model.body(i).m, m.body(i).m);
  }
}

// scene.json (the resolved scene a run folder keeps, and `snakesim plot DIR` reads for the
// terrain of its top view) keeps every terrain piece: a box step, a heightfield, a mesh.
TEST(SceneLoad, ResolvedSceneKeepsTheTerrain) {
  TempDir dir;
  dir.write("rock.obj", kCubeObj);
  dir.write("hf.csv", "0,0.01,0.02\n0.03,0.04,0.05\n");
  const std::string scene = dir.write("scene.json", R"({"ground": null,
      "snake": {"start": {"height": 0.5}},
      "terrain": [
        {"type": "box", "center": [1, 0.5], "size": [0.5, 2, 0.1], "yaw_deg": 30, "friction": 0.4},
        {"type": "heightfield", "file": "hf.csv", "origin": [-1, -2], "cell": 0.05, "friction": 0.3},
        {"type": "mesh", "file": "rock.obj", "position": [2, 1, 0.1], "yaw_deg": 45, "scale": 2}]})");
  const SceneLoad r = snake::io::load_scene(scene);
  ASSERT_TRUE(r.ok) << joined(r.errors);
  const nlohmann::json j = snake::io::scene_to_json(r.scene);
  ASSERT_TRUE(j["terrain"].is_array());
  ASSERT_EQ(j["terrain"].size(), 3u);
  const SceneLoad back = parse(j.dump());  // the files are absolute now
  ASSERT_TRUE(back.ok) << joined(back.errors);
  const auto& a = r.scene.model.terrain;
  const auto& b = back.scene.model.terrain;
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(b[k].type, a[k].type) << k;
    EXPECT_EQ(b[k].friction, a[k].friction) << k;
    EXPECT_EQ(b[k].heights, a[k].heights) << k;
    ASSERT_EQ(b[k].vertices.size(), a[k].vertices.size()) << k;
    EXPECT_EQ(b[k].triangles.size(), a[k].triangles.size()) << k;
    for (std::size_t v = 0; v < a[k].vertices.size(); ++v)
      EXPECT_LT((b[k].vertices[v] - a[k].vertices[v]).norm(), 1e-12) << k << " " << v;
  }
  EXPECT_EQ(b[1].rows, 2);
  EXPECT_EQ(b[1].cols, 3);
  EXPECT_EQ(b[1].origin, a[1].origin);
  EXPECT_EQ(b[1].cell, 0.05);
  EXPECT_EQ(b[2].scale, 2.0);
  EXPECT_EQ(b[2].position, a[2].position);
  EXPECT_FALSE(back.scene.model.has_ground);
}

// scene.json keeps the ground as it was read: an inclined plane (slope_deg, downhill_deg) and
// anisotropic friction (friction_along, friction_across), so a run folder of slope.json or an
// anisotropic scene reloads to the same model (before, the writer kept only ground.friction).
TEST(SceneLoad, ResolvedSceneKeepsTheGround) {
  for (
      const char* text :
      {R"({"ground": {"friction_along": 0.05, "friction_across": 0.5, "slope_deg": 5, "downhill_deg": 90}})",
       R"({"ground": {"friction": 0.3, "slope_deg": 12.5, "downhill_deg": -30}})",
       R"({"ground": {"friction": 0.2}})"}) {
    const SceneLoad r = parse(text);
    ASSERT_TRUE(r.ok) << joined(r.errors);
    const SceneLoad back = parse(snake::io::scene_to_json(r.scene).dump());
    ASSERT_TRUE(back.ok) << joined(back.errors);
    const snake::Model& a = r.scene.model;
    const snake::Model& b = back.scene.model;
    EXPECT_EQ(b.ground_friction.anisotropic(), a.ground_friction.anisotropic()) << text;
    EXPECT_EQ(b.ground_friction.mu_T, a.ground_friction.mu_T) << text;
    EXPECT_EQ(b.ground_friction.mu_along, a.ground_friction.mu_along) << text;
    EXPECT_EQ(b.ground_friction.mu_across, a.ground_friction.mu_across) << text;
    EXPECT_NEAR(b.ground_slope, a.ground_slope, 1e-15) << text;
    EXPECT_NEAR(b.ground_downhill, a.ground_downhill, 1e-15) << text;
    EXPECT_LT((b.ground_frame - a.ground_frame).cwiseAbs().maxCoeff(), 1e-15) << text;
  }
}

TEST(SceneLoad, ArraysOfOneValueAreUniformLinks) {
  const SceneLoad r = parse(R"({"snake": {"links": 2, "radius": [0.07, 0.07], "mass": [5, 5]}})");
  ASSERT_TRUE(r.ok) << joined(r.errors);
  EXPECT_TRUE(r.scene.model.uniform());  // the paper's arithmetic
  EXPECT_EQ(r.scene.model.link.L_SC, 0.07);
  EXPECT_EQ(r.scene.model.link.m, 5.0);
  EXPECT_TRUE(snake::io::scene_to_json(r.scene)["snake"]["radius"].is_number());
}

TEST(SceneLoad, PaperSceneHasThePapersObstacles) {
  const SceneLoad r =
      snake::io::load_scene((fs::path(SNAKESIM_ASSETS) / "scenes" / "paper.json").string());
  ASSERT_TRUE(r.ok) << joined(r.errors);
  const snake::Model& m = r.scene.model;
  const std::vector<double> radii = {0.05, 0.2, 0.02, 0.05, 0.3, 0.05, 0.2, 0.1, 0.05, 0.25};
  ASSERT_EQ(m.obstacles.size(), radii.size());
  for (size_t j = 0; j < radii.size(); ++j) {
    EXPECT_EQ(m.obstacles[j].shape, snake::Obstacle::Shape::Cylinder);
    EXPECT_DOUBLE_EQ(m.obstacles[j].radius, radii[j]) << j;
  }
  EXPECT_TRUE(m.has_ground);
  EXPECT_DOUBLE_EQ(m.ground_friction.mu_T, 0.05);
  EXPECT_DOUBLE_EQ(r.scene.options.run.duration, 20.0);
  EXPECT_DOUBLE_EQ(r.scene.options.step.dt, 1e-3);
}

TEST(SceneLoad, DenseFieldHas120Cylinders) {
  const SceneLoad r =
      snake::io::load_scene((fs::path(SNAKESIM_ASSETS) / "scenes" / "dense_field.json").string());
  ASSERT_TRUE(r.ok) << joined(r.errors);
  ASSERT_EQ(r.scene.model.obstacles.size(), 120u);
  for (const snake::Obstacle& ob : r.scene.model.obstacles) {
    EXPECT_GE(ob.radius, 0.05);
    EXPECT_LE(ob.radius, 0.25);
  }
}

}  // namespace
