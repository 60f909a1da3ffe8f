// scene/scene: a table of bad scenes, each with the exact (and only) error line it must produce.
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace {

using snake::io::SceneLoad;

SceneLoad parse(const std::string& text) { return snake::io::parse_scene(text, "scene.json", "."); }

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += "  " + l + "\n";
  return s;
}

// ---- the table of bad scenes --------------------------------------------------------------

struct BadScene {
  const char* name;
  const char* text;
  const char* error;  // the exact (first) error line
};

void PrintTo(const BadScene& c, std::ostream* os) { *os << c.name; }

class SceneBad : public testing::TestWithParam<BadScene> {};

TEST_P(SceneBad, GivesTheExactLine) {
  const BadScene& c = GetParam();
  const SceneLoad r = parse(c.text);
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.errors.empty());
  EXPECT_EQ(r.errors[0], c.error) << joined(r.errors);
  EXPECT_EQ(r.errors.size(), 1u) << joined(r.errors);
}

const BadScene kBadScenes[] = {
    // file level
    {"EmptyText", "", "scene.json: empty file"},
    {"Whitespace", " \n\t ", "scene.json: empty file"},
    {"TrailingComma", "{\n  \"snake\": {\n    \"links\": 11,\n  }\n}",
     "scene.json: line 4, column 3: invalid JSON: syntax error while parsing object key - "
     "unexpected '}'; expected string literal"},
    {"NaNLiteral", "{\"snake\": {\"mass\": NaN}}",
     "scene.json: line 1, column 20: invalid JSON: syntax error while parsing value - invalid "
     "literal; last read: '\"mass\": N'"},
    {"NumberOverflow", "{\"snake\":\n {\"mass\": 1e400}}",
     "scene.json: line 2, column 11: invalid JSON: number overflow parsing '1e400'"},
    {"TopLevelArray", "[1, 2]", "scene.json: the scene must be a JSON object"},
    // types
    {"SectionNotObject", R"({"snake": 3})", "scene.json: snake: must be an object"},
    {"NumberAsString", R"({"snake": {"radius": "0.08"}})",
     "scene.json: snake.radius: must be a number or an array of 11 numbers (one per link)"},
    {"NanString", R"({"snake": {"mass": "nan"}})",
     "scene.json: snake.mass: must be a number or an array of 11 numbers (one per link)"},
    {"NumberAsBool", R"({"snake": {"mass": true}})",
     "scene.json: snake.mass: must be a number or an array of 11 numbers (one per link)"},
    // per-link bodies
    {"RadiusArrayTooShort", R"({"snake": {"links": 3, "radius": [0.05, 0.06]}})",
     "scene.json: snake.radius: must have 3 elements (one per link, snake.links), not 2"},
    {"LinkLengthArrayOfTwo", R"({"snake": {"link_length": [0.2, 0.2]}})",
     "scene.json: snake.link_length: must have 11 elements (one per link, snake.links), not 2"},
    {"MassArrayElementZero", R"({"snake": {"links": 3, "mass": [7, 0, 7]}})",
     "scene.json: snake.mass[1]: must be > 0"},
    {"HalfLengthArrayNegative", R"({"snake": {"links": 2, "half_length": [0.1, -0.1]}})",
     "scene.json: snake.half_length[1]: must be >= 0"},
    {"InertiaArrayString", R"({"snake": {"links": 2, "inertia_axial": [0.005, "x"]}})",
     "scene.json: snake.inertia_axial[1]: must be a finite number"},
    {"TransverseArrayNegative", R"({"snake": {"links": 2, "inertia_transverse": [-1, 0.04]}})",
     "scene.json: snake.inertia_transverse[0]: must be > 0"},
    {"NumberAsNull", R"({"control": {"kp_h": null}})",
     "scene.json: control.kp_h: must be a number"},
    {"LinksFraction", R"({"snake": {"links": 2.5}})",
     "scene.json: snake.links: must be an integer"},
    {"LinksString", R"({"snake": {"links": "11"}})", "scene.json: snake.links: must be an integer"},
    {"LinksHuge", R"({"snake": {"links": 1e12}})", "scene.json: snake.links: must be <= 10000"},
    {"LinksTwoBillion", R"({"snake": {"links": 2000000000}})",
     "scene.json: snake.links: must be <= 10000"},
    {"TooManySteps", R"({"simulation": {"duration": 1e300}})",
     "scene.json: simulation.duration: more than 1e12 steps of dt (duration / dt too large)"},
    {"PositionTooShort", R"({"snake": {"start": {"position": [1]}}})",
     "scene.json: snake.start.position: must be an array of 2 numbers"},
    {"VelocityNotArray", R"({"snake": {"start": {"velocity": "fast"}}})",
     "scene.json: snake.start.velocity: must be an array of 3 numbers"},
    {"VelocityStringElement", R"({"snake": {"start": {"velocity": [0, "1", 0]}}})",
     "scene.json: snake.start.velocity: must be an array of 3 numbers"},
    {"HeadingString", R"({"snake": {"start": {"heading_deg": "north"}}})",
     "scene.json: snake.start.heading_deg: must be a number"},
    {"GravityTwo", R"({"simulation": {"gravity": [0, -9.81]}})",
     "scene.json: simulation.gravity: must be an array of 3 numbers"},
    {"GaitTypeNumber", R"({"gait": {"type": 1}})", "scene.json: gait.type: must be a string"},
    {"AmplitudeString", R"({"gait": {"amplitude_deg": "30"}})",
     "scene.json: gait.amplitude_deg: must be a number"},
    {"JointProjectionString", R"({"simulation": {"joint_projection": "yes"}})",
     "scene.json: simulation.joint_projection: must be true or false"},
    {"PredictiveContactsNumber", R"({"simulation": {"predictive_contacts": 1}})",
     "scene.json: simulation.predictive_contacts: must be true or false"},
    {"GroundNumber", R"({"ground": 0.05})", "scene.json: ground: must be an object or null"},
    {"ObstaclesObject", R"({"obstacles": {"center": [1, 1]}})",
     "scene.json: obstacles: must be an array"},
    {"ObstacleNotObject", R"({"obstacles": [3]})", "scene.json: obstacles[0]: must be an object"},
    // ranges
    {"RadiusZero", R"({"snake": {"radius": 0}})", "scene.json: snake.radius: must be > 0"},
    {"RadiusNegative", R"({"snake": {"radius": -0.1}})", "scene.json: snake.radius: must be > 0"},
    {"LinksZero", R"({"snake": {"links": 0}})", "scene.json: snake.links: must be >= 1"},
    {"LinksNegative", R"({"snake": {"links": -3}})", "scene.json: snake.links: must be >= 1"},
    {"LinkLengthZero", R"({"snake": {"link_length": 0}})",
     "scene.json: snake.link_length: must be > 0"},
    {"HalfLengthNegative", R"({"snake": {"half_length": -0.01}})",
     "scene.json: snake.half_length: must be >= 0"},
    {"MassZero", R"({"snake": {"mass": 0}})", "scene.json: snake.mass: must be > 0"},
    {"InertiaTransverseNegative", R"({"snake": {"inertia_transverse": -1}})",
     "scene.json: snake.inertia_transverse: must be > 0"},
    {"InertiaAxialZero", R"({"snake": {"inertia_axial": 0}})",
     "scene.json: snake.inertia_axial: must be > 0"},
    {"GainNegative", R"({"control": {"kd_v": -1}})", "scene.json: control.kd_v: must be >= 0"},
    {"RampNegative", R"({"gait": {"ramp_time": -1}})", "scene.json: gait.ramp_time: must be >= 0"},
    {"GroundFrictionNegative", R"({"ground": {"friction": -0.05}})",
     "scene.json: ground.friction: must be >= 0"},
    {"DurationZero", R"({"simulation": {"duration": 0}})",
     "scene.json: simulation.duration: must be > 0"},
    {"DtZero", R"({"simulation": {"dt": 0}})", "scene.json: simulation.dt: must be > 0"},
    {"DtAboveDuration", R"({"simulation": {"duration": 0.5, "dt": 1}})",
     "scene.json: simulation.dt: must be <= simulation.duration"},
    {"SampleRateZero", R"({"simulation": {"sample_rate": 0}})",
     "scene.json: simulation.sample_rate: must be > 0"},
    {"ActivationTolNegative", R"({"simulation": {"activation_tol": -1e-9}})",
     "scene.json: simulation.activation_tol: must be >= 0"},
    {"MarginNegative", R"({"simulation": {"obstacle_margin": -0.1}})",
     "scene.json: simulation.obstacle_margin: must be >= 0"},
    {"RNZero", R"({"solver": {"r_N": 0}})", "scene.json: solver.r_N: must be > 0"},
    {"RHNegative", R"({"solver": {"r_H": -2}})", "scene.json: solver.r_H: must be > 0"},
    {"RTZero", R"({"solver": {"r_T": 0}})", "scene.json: solver.r_T: must be > 0"},
    {"ToleranceZero", R"({"solver": {"tolerance": 0}})",
     "scene.json: solver.tolerance: must be > 0"},
    {"MaxIterationsZero", R"({"solver": {"max_iterations": 0}})",
     "scene.json: solver.max_iterations: must be >= 1"},
    {"FallbackNegative", R"({"solver": {"max_fallback_iterations": -1}})",
     "scene.json: solver.max_fallback_iterations: must be >= 0"},
    // enumerations
    {"UnknownGaitType", R"({"gait": {"type": "walk"}})",
     "scene.json: gait.type: unknown gait type \"walk\" (expected lateral_undulation, "
     "sidewinding, rolling, none, reference)"},
    {"UnknownFrictionPoint", R"({"solver": {"friction_point": "rim"}})",
     "scene.json: solver.friction_point: unknown friction point \"rim\" (expected "
     "sphere_centre, contact_point)"},
    {"UnknownShape", R"({"obstacles": [{"shape": "cone", "center": [1, 1]}]})",
     "scene.json: obstacles[0].shape: unknown shape \"cone\" (expected cylinder, box, mesh)"},
    // unknown fields
    {"UnknownTopLevel", R"({"colour": "green"})", "scene.json: colour: unknown field"},
    {"UnknownSnakeField", R"({"snake": {"lenght": 0.3}})",
     "scene.json: snake.lenght: unknown field"},
    {"UnknownNestedField", R"({"snake": {"start": {"yaw": 0}}})",
     "scene.json: snake.start.yaw: unknown field"},
    {"UnknownGroundField", R"({"ground": {"mu": 0.1}})", "scene.json: ground.mu: unknown field"},
    {"UnknownObstacleField", R"({"obstacles": [{"center": [0, 3], "radius": 0.1, "h": 1}]})",
     "scene.json: obstacles[0].h: unknown field"},
    {"BoxFieldOnCylinder",
     R"({"obstacles": [{"center": [0, 3], "radius": 0.1, "size": [1, 1, 1]}]})",
     "scene.json: obstacles[0].size: unknown field"},
    // obstacles
    {"CylinderRadiusMissing", R"({"obstacles": [{"shape": "cylinder", "center": [0, 3]}]})",
     "scene.json: obstacles[0].radius: required field missing"},
    {"CenterMissing", R"({"obstacles": [{"radius": 0.1}]})",
     "scene.json: obstacles[0].center: required field missing"},
    {"CenterThree", R"({"obstacles": [{"center": [0, 3, 0], "radius": 0.1}]})",
     "scene.json: obstacles[0].center: must be an array of 2 numbers"},
    {"SecondObstacleRadius", R"({"obstacles": [{"center": [0, 3], "radius": 0.1},
                                              {"center": [0, -3], "radius": 0}]})",
     "scene.json: obstacles[1].radius: must be > 0"},
    {"ObstacleFrictionNegative",
     R"({"obstacles": [{"center": [0, 3], "radius": 0.1, "friction": -1}]})",
     "scene.json: obstacles[0].friction: must be >= 0"},
    {"BoxSizeMissing", R"({"obstacles": [{"shape": "box", "center": [0, 3]}]})",
     "scene.json: obstacles[0].size: required field missing"},
    {"BoxSizeZero", R"({"obstacles": [{"shape": "box", "center": [0, 3], "size": [1, 0, 1]}]})",
     "scene.json: obstacles[0].size: every extent must be > 0"},
    {"BoxYawString", R"({"obstacles": [{"shape": "box", "center": [0, 3], "size": [1, 1, 1],
                                        "yaw_deg": "45"}]})",
     "scene.json: obstacles[0].yaw_deg: must be a number"},
    {"MeshFileMissing", R"({"obstacles": [{"shape": "mesh", "center": [0, 3]}]})",
     "scene.json: obstacles[0].file: required field missing"},
    {"MeshFileEmpty", R"({"obstacles": [{"shape": "mesh", "center": [0, 3], "file": ""}]})",
     "scene.json: obstacles[0].file: must not be empty"},
    {"MeshFileUnreadable", R"({"obstacles": [{"shape": "mesh", "center": [0, 3],
                                              "file": "no_such_rock.obj"}]})",
     "scene.json: obstacles[0].file: Unable to open file \"no_such_rock.obj\""},
    {"MeshScaleZero", R"({"obstacles": [{"shape": "mesh", "center": [0, 3], "file": "r.obj",
                                         "scale": 0}]})",
     "scene.json: obstacles[0].scale: must be > 0"},
    // the start pose
    {"StartsBelowGround", R"({"ground": {}, "snake": {"start": {"height": -0.01}}})",
     "scene.json: snake.start.height: snake starts below the ground"},
    {"StartsInsideCylinder", R"({"obstacles": [{"center": [0.5, 0.1], "radius": 0.05}]})",
     "scene.json: obstacles[0].center: snake starts inside this obstacle"},
    {"StartsInsideBigCylinder", R"({"obstacles": [{"center": [0, 0.5], "radius": 0.45}]})",
     "scene.json: obstacles[0].center: snake starts inside this obstacle"},
    {"StartsAgainstHeadCap", R"({"obstacles": [{"center": [1.6, 0.0], "radius": 0.1}]})",
     "scene.json: obstacles[0].center: snake starts inside this obstacle"},
    {"StartsInsideBox",
     R"({"obstacles": [{"shape": "box", "center": [0, 0.3], "size": [0.2, 0.5, 1]}]})",
     "scene.json: obstacles[0].center: snake starts inside this obstacle"},
    {"StartsInsideRotatedBox", R"({"obstacles": [{"shape": "box", "center": [0.5, -0.34],
                                                  "size": [0.4, 0.4, 1], "yaw_deg": 45}]})",
     "scene.json: obstacles[0].center: snake starts inside this obstacle"},
    {"SnakeInsideHugeBox",
     R"({"obstacles": [{"shape": "box", "center": [0, 0], "size": [10, 10, 1]}]})",
     "scene.json: obstacles[0].center: snake starts inside this obstacle"},
    {"SecondObstacleOverlaps", R"({"obstacles": [{"center": [0, 3], "radius": 0.1},
                                                {"center": [-1.0, -0.1], "radius": 0.1}]})",
     "scene.json: obstacles[1].center: snake starts inside this obstacle"},
};

INSTANTIATE_TEST_SUITE_P(Table, SceneBad, testing::ValuesIn(kBadScenes),
                         [](const testing::TestParamInfo<BadScene>& p) {
                           return std::string(p.param.name);
                         });

}  // namespace
