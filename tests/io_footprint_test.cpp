// Obstacle footprints in the figures: boxes and meshes as their real outlines.
#include <gtest/gtest.h>

#include <cmath>

#include "figures/footprint.hpp"
#include "scene/scene.hpp"

namespace snake::io {
namespace {

TEST(Footprint, CylinderBoxAndMeshAsTheirRealOutlines) {
  const std::string text = R"({
    "obstacles": [
      { "shape": "cylinder", "center": [1.0, 2.0], "radius": 0.2 },
      { "shape": "box", "center": [3.0, 0.0], "size": [0.4, 0.2, 0.3], "yaw_deg": 90 },
      { "shape": "mesh", "center": [5.0, 1.0], "file": "meshes/hex_prism.obj", "yaw_deg": 30 }
    ] })";
  SceneLoad l = parse_scene(text, "fp.json", SNAKESIM_ASSETS);
  ASSERT_TRUE(l.ok) << (l.errors.empty() ? "" : l.errors[0]);
  const std::vector<PlotCircle> f = obstacle_footprints(l.scene.model);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_TRUE(f[0].polygon.empty());
  EXPECT_DOUBLE_EQ(f[0].r, 0.2);
  // The box turned by 90 deg: 0.2 wide in x, 0.4 in y.
  ASSERT_EQ(f[1].polygon.size(), 8u);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (std::size_t k = 0; k < 8; k += 2) {
    x0 = std::min(x0, f[1].polygon[k]), x1 = std::max(x1, f[1].polygon[k]);
    y0 = std::min(y0, f[1].polygon[k + 1]), y1 = std::max(y1, f[1].polygon[k + 1]);
  }
  EXPECT_NEAR(x1 - x0, 0.2, 1e-12);
  EXPECT_NEAR(y1 - y0, 0.4, 1e-12);
  EXPECT_NEAR(0.5 * (x0 + x1), 3.0, 1e-12);
  // The hexagonal prism (circumradius 0.15): six hull vertices, each 0.15 from the centre,
  // not the 0.71 m circle of a default box.
  ASSERT_EQ(f[2].polygon.size(), 12u);
  for (std::size_t k = 0; k < 12; k += 2)
    EXPECT_NEAR(std::hypot(f[2].polygon[k] - 5.0, f[2].polygon[k + 1] - 1.0), 0.15, 1e-6) << k;
  EXPECT_NEAR(f[2].r, 0.15, 1e-6);
  // Turned by 30 deg: the first ring vertex (0.15, 0) is at angle 30 deg.
  bool found = false;
  for (std::size_t k = 0; k < 12; k += 2)
    found = found || (std::abs(f[2].polygon[k] - (5.0 + 0.15 * std::cos(M_PI / 6))) < 1e-6 &&
                      std::abs(f[2].polygon[k + 1] - (1.0 + 0.15 * std::sin(M_PI / 6))) < 1e-6);
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace snake::io
