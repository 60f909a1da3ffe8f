// Screen rectangles of objects (the FXAA pass's extent): they contain every projected corner,
// grow by the margin, clip to the viewport, and merge only when that saves pixels.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "render/render_scene.hpp"
#include "render/screen_rects.hpp"

namespace {

using namespace snake::render;

constexpr int W = 320, H = 240;

Eigen::Matrix4f view_proj(const Camera& c) {
  return (projection_matrix(c, double(W) / H) * view_matrix(c)).cast<float>();
}

Eigen::Matrix4f placed(const Eigen::Vector3f& centre, float scale) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<3, 3>(0, 0) *= scale;
  m.block<3, 1>(0, 3) = centre;
  return m;
}

TEST(RenderScreenRects, ContainsTheProjectedCornersPlusMargin) {
  Camera cam;  // eye (0, -5, 3) looking at the origin
  const Eigen::Vector3f lo(-1, -1, -1), hi(1, 1, 1);
  const Eigen::Matrix4f model = placed(Eigen::Vector3f(0.3f, 0.2f, 0.1f), 0.25f);
  PixelRect r;
  ASSERT_TRUE(screen_rect(view_proj(cam), model, lo, hi, Eigen::Vector3f::Zero(), W, H, 3, r));
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3f p((c & 1) ? 1.f : -1.f, (c & 2) ? 1.f : -1.f, (c & 4) ? 1.f : -1.f);
    const Eigen::Vector3f w = (model * p.homogeneous()).head<3>();
    double px = 0, py = 0;
    ASSERT_TRUE(project_to_pixel(cam, W, H, w.cast<double>(), px, py));
    const double gl_y = H - py;  // PixelRect is in GL window coordinates (y up)
    EXPECT_GE(px, r.x0 + 3 - 1e-3);
    EXPECT_LE(px, r.x1 - 3 + 1e-3);
    EXPECT_GE(gl_y, r.y0 + 3 - 1e-3);
    EXPECT_LE(gl_y, r.y1 - 3 + 1e-3);
  }
  EXPECT_LT(r.area(), long(W) * H / 4);  // a small object gives a small rectangle
}

TEST(RenderScreenRects, StretchWidensAndClipping) {
  Camera cam;
  const Eigen::Vector3f lo(-1, -1, -1), hi(1, 1, 1);
  const Eigen::Matrix4f model = placed(Eigen::Vector3f::Zero(), 0.1f);
  PixelRect a, b;
  ASSERT_TRUE(screen_rect(view_proj(cam), model, lo, hi, Eigen::Vector3f::Zero(), W, H, 0, a));
  ASSERT_TRUE(screen_rect(view_proj(cam), model, lo, hi, Eigen::Vector3f(1.0f, 0, 0), W, H, 0, b));
  EXPECT_LT(b.x0, a.x0);
  EXPECT_GT(b.x1, a.x1);
  // Far to the side: nothing visible. Around the eye: the whole viewport.
  EXPECT_FALSE(screen_rect(view_proj(cam), placed(Eigen::Vector3f(100, 0, 0), 0.1f), lo, hi,
                           Eigen::Vector3f::Zero(), W, H, 3, a));
  ASSERT_TRUE(screen_rect(view_proj(cam), placed(cam.eye.cast<float>(), 1.0f), lo, hi,
                          Eigen::Vector3f::Zero(), W, H, 3, a));
  EXPECT_EQ(a.x0, 0);
  EXPECT_EQ(a.y0, 0);
  EXPECT_EQ(a.x1, W);
  EXPECT_EQ(a.y1, H);
}

TEST(RenderScreenRects, MergeOnlyWhenItSavesPixels) {
  std::vector<PixelRect> r{{0, 0, 10, 10}, {5, 5, 15, 15}, {100, 100, 110, 110}, {2, 2, 4, 4}};
  merge_rects(r, 0);
  ASSERT_EQ(r.size(),
            3u);  // the inner one is absorbed; the 5-pixel overlap is not worth 50 more pixels
  merge_rects(r, 60);
  ASSERT_EQ(r.size(), 2u);
  long total = 0;
  for (const PixelRect& p : r) total += p.area();
  EXPECT_EQ(total, 15 * 15 + 10 * 10);
}

}  // namespace

namespace {

TEST(RenderScreenRects, GroundCoversViewOnlyWhenNoSkyCanShow) {
  using namespace snake::render;
  Camera down;  // steep view of the ground: covered
  down.eye = Eigen::Vector3d(0, -2, 4);
  const double aspect = double(W) / H;
  auto vp = [&](const Camera& c) {
    return Eigen::Matrix4d(projection_matrix(c, aspect) * view_matrix(c));
  };
  EXPECT_TRUE(ground_covers_view(vp(down), Eigen::Vector2d::Zero(), 40.0, 0.0));
  EXPECT_FALSE(ground_covers_view(vp(down), Eigen::Vector2d::Zero(), 1.0, 0.0));   // a small square
  EXPECT_FALSE(ground_covers_view(vp(down), Eigen::Vector2d(100, 0), 40.0, 0.0));  // elsewhere
  Camera side;  // level view: the horizon is in the picture
  side.eye = Eigen::Vector3d(0, -5, 0.3);
  side.target = Eigen::Vector3d(0, 0, 0.3);
  EXPECT_FALSE(ground_covers_view(vp(side), Eigen::Vector2d::Zero(), 40.0, 0.0));
  Camera top;  // orthographic, straight down
  top.orthographic = true;
  top.eye = Eigen::Vector3d(0, 0, 10);
  top.up = Eigen::Vector3d::UnitY();
  EXPECT_TRUE(ground_covers_view(vp(top), Eigen::Vector2d::Zero(), 40.0, 0.0));
  top.ortho_half_height = 50.0;  // wider than the ground
  EXPECT_FALSE(ground_covers_view(vp(top), Eigen::Vector2d::Zero(), 40.0, 0.0));
}

}  // namespace
