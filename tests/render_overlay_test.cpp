// Pictures a reader can measure (issue 19): the top view's axis ticks and scale bar agree with
// the camera, and with the rendered image, to a pixel; the fixed camera looks where it is told.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/kinematics.hpp"
#include "engine/state.hpp"
#include "render/osmesa_renderer.hpp"
#include "render/render_scene.hpp"

namespace {

using namespace snake;
using namespace snake::render;

constexpr int W = 480, H = 360;  // text scale 1 (H / 240), a few ticks per edge

OsmesaRenderer& renderer() {
  static OsmesaRenderer r(W, H);
  return r;
}

// One cylinder of radius 0.2 m at (0.6, 0.4), the snake out of the way at y = -0.8.
Model model_with_obstacle() {
  Model m;
  Obstacle o;
  o.center = Eigen::Vector2d(0.6, 0.4);
  o.radius = 0.2;
  m.obstacles.push_back(o);
  return m;
}

State snake_state(const Model& m) {
  StartParams s;
  s.position = Eigen::Vector2d(0.0, -0.8);
  return initial_state(m, s);
}

RenderOptions top_options() {
  RenderOptions o;
  o.width = W;
  o.height = H;
  o.camera = CameraPreset::Top;
  o.show_timestamp = false;
  o.tint_touched = false;
  o.top_view = ViewRect{-1.2, -1.2, 1.2, 1.2};  // x_min, y_min, x_max, y_max
  return o;
}

bool is_white(const std::vector<std::uint8_t>& rgb, int x, int y) {
  const std::size_t i = (std::size_t(y) * W + std::size_t(x)) * 3u;
  return rgb[i] > 245 && rgb[i + 1] > 245 && rgb[i + 2] > 245;
}

// Blue-grey obstacle pixel (the ground is a light neutral grey, the sky is not in a top view).
bool is_obstacle(const std::vector<std::uint8_t>& rgb, int x, int y) {
  const std::size_t i = (std::size_t(y) * W + std::size_t(x)) * 3u;
  return int(rgb[i + 2]) > int(rgb[i]) + 25;
}

TEST(RenderOverlay, TicksSitWhereTheCameraPutsTheirCoordinate) {
  const Model m = model_with_obstacle();
  const RenderScene s = build_render_scene(m, snake_state(m), {}, top_options());
  ASSERT_TRUE(s.camera.orthographic);
  // Tick rectangles on the bottom edge (x ticks) and the left edge (y ticks), each with its
  // label: the label's value projected by the camera lands on the tick's centre.
  int x_ticks = 0, y_ticks = 0;
  double worst = 0.0;
  for (const OverlayRect& r : s.overlay_rects) {
    const bool bottom = r.y + r.h == H && r.w < r.h;
    const bool left = r.x == 0 && r.h < r.w;
    if (!bottom && !left) continue;
    const double cx = r.x + 0.5 * r.w, cy = r.y + 0.5 * r.h;
    // The nearest label to this tick carries its value.
    const TextOverlay* best = nullptr;
    double best_d = 1e30;
    for (const TextOverlay& t : s.labels) {
      if (t.text.find('[') != std::string::npos || t.text.find(" m") != std::string::npos)
        continue;  // axis names and the scale bar's label
      const double d = bottom ? std::abs(t.x + 0.5 * text_width(t.text, t.scale) - cx) +
                                    std::abs(t.y - (r.y - 10.0 * t.scale))
                              : std::abs(t.y - (cy - 3.0 * t.scale)) + std::abs(t.x - r.w);
      if (d < best_d) best_d = d, best = &t;
    }
    ASSERT_NE(best, nullptr);
    const double v = std::stod(best->text);
    double px = 0, py = 0;
    ASSERT_TRUE(project_to_pixel(
        s.camera, W, H, bottom ? Eigen::Vector3d(v, 0.0, 0.0) : Eigen::Vector3d(0.0, v, 0.0), px,
        py));
    worst = std::max(worst, bottom ? std::abs(px - cx) : std::abs(py - cy));
    (bottom ? x_ticks : y_ticks)++;
  }
  EXPECT_GE(x_ticks, 3);
  EXPECT_GE(y_ticks, 3);
  EXPECT_LE(worst, 1.0) << "a tick is off its coordinate by this many pixels";
}

TEST(RenderOverlay, ScaleBarMeasuresTheRenderedObstacle) {
  const Model m = model_with_obstacle();
  const RenderScene s = build_render_scene(m, snake_state(m), {}, top_options());
  std::vector<std::uint8_t> rgb;
  renderer().render(s, rgb);
  ASSERT_EQ(rgb.size(), std::size_t(W) * H * 3u);

  // The scale bar: the white rectangle inside a black one, labelled "<step> m".
  double step = 0.0;
  for (const TextOverlay& t : s.labels)
    if (t.text.size() > 2 && t.text.substr(t.text.size() - 2) == " m") step = std::stod(t.text);
  ASSERT_GT(step, 0.0);
  const OverlayRect* bar = nullptr;
  for (std::size_t k = 1; k < s.overlay_rects.size(); ++k) {
    const OverlayRect& a = s.overlay_rects[k - 1];
    const OverlayRect& b = s.overlay_rects[k];
    if (a.color.x() == 0.0f && b.x > a.x && b.x + b.w < a.x + a.w && b.y > a.y) bar = &b;
  }
  ASSERT_NE(bar, nullptr);
  // Its white run in the image, along its middle row.
  const int row = bar->y + bar->h / 2;
  int x0 = bar->x - 3, x1 = bar->x + bar->w + 3;
  while (x0 < x1 && !is_white(rgb, x0, row)) ++x0;
  while (x1 > x0 && !is_white(rgb, x1 - 1, row)) --x1;
  const double bar_px = x1 - x0;
  EXPECT_NEAR(bar_px, bar->w, 0.5);
  const double metres_per_px = step / bar_px;

  // The obstacle's width through its centre, in pixels, measured with the bar: 0.4 m.
  double cx = 0, cy = 0;
  ASSERT_TRUE(project_to_pixel(s.camera, W, H, Eigen::Vector3d(0.6, 0.4, 0.0), cx, cy));
  const int y = int(std::lround(cy));
  int left = int(cx), right = int(cx);
  ASSERT_TRUE(is_obstacle(rgb, left, y));
  while (left > 0 && is_obstacle(rgb, left - 1, y)) --left;
  while (right < W - 1 && is_obstacle(rgb, right + 1, y)) ++right;
  const double diameter = (right - left + 1) * metres_per_px;
  EXPECT_NEAR(diameter, 0.4, 2.0 * metres_per_px)
      << "obstacle " << (right - left + 1) << " px, " << metres_per_px << " m/px";
}

TEST(RenderOverlay, FixedCameraLooksAtItsTarget) {
  const Model m = model_with_obstacle();
  RenderOptions o = top_options();
  o.camera = CameraPreset::Fixed;
  o.fixed_eye = Eigen::Vector3d(0.6, -3.0, 2.5);
  o.fixed_target = Eigen::Vector3d(0.6, 0.4, 0.25);  // half-way up the display cylinder
  const RenderScene s = build_render_scene(m, snake_state(m), {}, o);
  EXPECT_LT((s.camera.eye - o.fixed_eye).norm(), 1e-12);
  EXPECT_LT((s.camera.target - o.fixed_target).norm(), 1e-12);
  double px = 0, py = 0;
  ASSERT_TRUE(project_to_pixel(s.camera, W, H, o.fixed_target, px, py));
  EXPECT_NEAR(px, 0.5 * W, 0.5);
  EXPECT_NEAR(py, 0.5 * H, 0.5);
  std::vector<std::uint8_t> rgb;
  renderer().render(s, rgb);
  EXPECT_TRUE(is_obstacle(rgb, W / 2, H / 2));  // the obstacle fills the image's centre
  // ... and the image is not the follow camera's: that one looks at the snake's CG.
  RenderOptions f = o;
  f.camera = CameraPreset::Follow;
  const RenderScene sf = build_render_scene(m, snake_state(m), {}, f);
  EXPECT_GT((sf.camera.target - o.fixed_target).norm(), 0.5);
}

}  // namespace
