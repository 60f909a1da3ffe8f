// What a new user saw in the frames (issue 28), checked on pixels: terrain on z = 0 without the
// ground grid showing through, the force arrows' key and arrows drawn over the links, and a
// top view without shadows.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/kinematics.hpp"
#include "engine/state.hpp"
#include "render/osmesa_renderer.hpp"
#include "render/render_scene.hpp"

namespace {

using namespace snake;
using namespace snake::render;

constexpr int W = 320, H = 240;

OsmesaRenderer& renderer() {
  static OsmesaRenderer r(W, H);
  return r;
}

RenderOptions options(CameraPreset cam) {
  RenderOptions o;
  o.width = W;
  o.height = H;
  o.camera = cam;
  o.show_timestamp = false;
  return o;
}

struct Px {
  int r, g, b;
};
Px pixel(const std::vector<std::uint8_t>& rgb, int x, int y) {
  const std::size_t i = (std::size_t(y) * W + std::size_t(x)) * 3u;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}
double dist(const Px& p, const Color& c) {  // in bytes, against a flat colour
  return std::abs(p.r - 255.0 * c.x()) + std::abs(p.g - 255.0 * c.y()) +
         std::abs(p.b - 255.0 * c.z());
}

}  // namespace

// A flat terrain piece lying exactly on the ground plane z = 0, seen in the follow view: every
// pixel of it (away from the snake) is terrain-coloured, none shows the plane's grey or its grid
// lines (z-fighting made speckles of both).
TEST(RenderFramesFixes, FlatTerrainOnTheGroundDoesNotZFight) {
  Model m;
  TerrainPiece t;
  t.type = TerrainPiece::Type::Mesh;
  const double a = 3.0;
  t.vertices = {{-a, -a, 0.0}, {a, -a, 0.0}, {a, a, 0.0}, {-a, a, 0.0}};
  t.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.terrain.push_back(t);
  StartParams sp;
  sp.position = Eigen::Vector2d(0.0, 2.0);  // the snake beside the region looked at
  const State st = initial_state(m, sp);
  RenderOptions o = options(CameraPreset::Fixed);
  o.fixed_eye = Eigen::Vector3d(0.0, -4.0, 2.5);
  o.fixed_target = Eigen::Vector3d(0.0, -0.5, 0.0);
  const RenderScene s = build_render_scene(m, st, {}, o);
  std::vector<std::uint8_t> rgb;
  renderer().render(s, rgb);
  int looked = 0, ground_like = 0;
  for (double x = -2.0; x <= 2.0; x += 0.05)
    for (double y = -2.0; y <= 0.5; y += 0.05) {
      double px = 0, py = 0;
      if (!project_to_pixel(s.camera, W, H, Eigen::Vector3d(x, y, 0.0), px, py)) continue;
      if (px < 0 || py < 0 || px >= W || py >= H) continue;
      const Px p = pixel(rgb, int(px), int(py));
      ++looked;
      // Shaded terrain is darker than its albedo; the plane and its lines are grey: a pixel
      // is ground-like when it is grey (r, g, b within 12) rather than the terrain's brown.
      const bool grey = std::abs(p.r - p.b) < 12 && std::abs(p.r - p.g) < 12;
      ground_like += grey;
    }
  ASSERT_GT(looked, 500);
  EXPECT_EQ(ground_like, 0) << ground_like << " of " << looked
                            << " terrain pixels show the ground plane";
}

// --show-forces: the key in the top-right corner has a yellow (ground) and a magenta
// (obstacle) swatch; an arrow under a link (a ground force starts at the link's bottom and is
// shorter than its diameter) is drawn over the link.
TEST(RenderFramesFixes, ForceArrowsHaveAKeyAndAreDrawnOverTheLinks) {
  Model m;
  const State st = initial_state(m, StartParams{});
  const LinkPose P = link_pose(st.q, 5);
  ContactForce f;
  f.link = 5;
  f.target = kGroundFront;
  f.point = P.r_G - Eigen::Vector3d(0.0, 0.0, m.body(5).L_SC);
  f.normal_force = Eigen::Vector3d(0.0, 0.0, 30.0);  // 0.12 m at 250 N/m: inside the link
  RenderOptions o = options(CameraPreset::Top);
  o.show_forces = true;
  o.show_scale = false;
  o.top_half_height = 0.5;
  const RenderScene s = build_render_scene(m, st, {f}, o);
  ASSERT_EQ(s.arrows.size(), 1u);
  EXPECT_NEAR((s.arrows[0].head - s.arrows[0].tail).norm(), 30.0 * o.force_scale, 1e-12)
      << "length proportional to the force, no offset";
  std::vector<std::uint8_t> rgb;
  renderer().render(s, rgb);
  const Palette& pal = palette();
  int yellow = 0, magenta = 0;
  for (int y = 0; y < H / 4; ++y)
    for (int x = W / 2; x < W; ++x) {
      const Px p = pixel(rgb, x, y);
      yellow += dist(p, pal.force_ground) < 30;
      magenta += dist(p, pal.force_normal) < 30;
    }
  EXPECT_GT(yellow, 8) << "the key's ground swatch";
  EXPECT_GT(magenta, 8) << "the key's obstacle swatch";
  // From above, the arrow points at the camera from inside link 6: its tip is seen over the
  // link (yellowish), not the link's dark grey.
  double px = 0, py = 0;
  ASSERT_TRUE(project_to_pixel(s.camera, W, H, P.r_G, px, py));
  const Px c = pixel(rgb, int(px), int(py));
  EXPECT_GT(c.r, 150) << c.r << "," << c.g << "," << c.b;
  EXPECT_GT(c.g, 120) << c.r << "," << c.g << "," << c.b;
  EXPECT_LT(c.b, 100) << c.r << "," << c.g << "," << c.b;
}

// The top view has no shadows: the ground just beside a tall cylinder, on the side away from
// the sun, looks as it does without the cylinder.
TEST(RenderFramesFixes, TopViewIsShadowless) {
  Model bare;
  Model m = bare;
  Obstacle o;
  o.center = Eigen::Vector2d(0.0, 0.8);
  o.radius = 0.15;
  m.obstacles.push_back(o);
  const State st = initial_state(m, StartParams{});
  RenderOptions ro = options(CameraPreset::Top);
  ro.show_scale = false;
  const RenderScene s = build_render_scene(m, st, {}, ro);
  const RenderScene s0 = build_render_scene(bare, st, {}, ro);
  EXPECT_FALSE(s.lights.shadows);
  std::vector<std::uint8_t> rgb, rgb0;
  renderer().render(s, rgb);
  renderer().render(s0, rgb0);
  const Eigen::Vector3d away = -s.lights.sun_direction.normalized();  // where shadows fall
  const Eigen::Vector2d d = away.head<2>().normalized();
  int checked = 0;
  for (double r = o.radius + 0.03; r < o.radius + 0.3; r += 0.02) {
    const Eigen::Vector2d p = o.center + r * d;
    double x = 0, y = 0;
    ASSERT_TRUE(project_to_pixel(s.camera, W, H, Eigen::Vector3d(p.x(), p.y(), 0.0), x, y));
    const Px a = pixel(rgb, int(x), int(y)), b = pixel(rgb0, int(x), int(y));
    EXPECT_LE(std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b), 12)
        << "at " << r << " m from the axis: " << a.r << "," << a.g << "," << a.b << " against "
        << b.r << "," << b.g << "," << b.b;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}
