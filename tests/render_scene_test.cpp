// The render scene without GL: primitives at the right places, camera presets, overlays.
#include "render/render_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/kinematics.hpp"
#include "engine/state.hpp"

namespace {

using namespace snake;
using namespace snake::render;

Model paper_model_with_obstacle() {
  Model m;  // the paper's snake: n = 11, L = 0.269, L_SC = 0.0795, L_GS = 0.1016
  Obstacle o;
  o.center = Eigen::Vector2d(1.0, 0.35);
  o.radius = 0.2;
  m.obstacles.push_back(o);
  return m;
}

State straight(const Model& m, double x, double y, double heading = 0.0) {
  StartParams s;
  s.position = Eigen::Vector2d(x, y);
  s.heading = heading;
  return initial_state(m, s);
}

TEST(RenderScene, CapsulesAtTheLinkEndpoints) {
  const Model m = paper_model_with_obstacle();
  const State st = straight(m, 0.5, -0.2, 0.3);
  const RenderScene s = build_render_scene(m, st, {}, RenderOptions{});
  ASSERT_EQ(int(s.capsules.size()), m.n);
  double worst = 0.0;
  for (int i = 0; i < m.n; ++i) {
    const LinkPose P = link_pose(st.q, i);
    worst = std::max(worst, (s.capsules[std::size_t(i)].a - S_R(P, m.link.L_GS)).norm());
    worst = std::max(worst, (s.capsules[std::size_t(i)].b - S_F(P, m.link.L_GS)).norm());
    EXPECT_DOUBLE_EQ(s.capsules[std::size_t(i)].radius, m.link.L_SC);
    EXPECT_EQ(s.capsules[std::size_t(i)].link, i);
  }
  EXPECT_LT(worst, 1e-12) << "largest endpoint error";
  // Alternate colours, the head distinct from both.
  EXPECT_NE(s.capsules[0].color, s.capsules[1].color);
  EXPECT_EQ(s.capsules[0].color, s.capsules[2].color);
  EXPECT_NE(s.capsules[10].color, s.capsules[0].color);
  EXPECT_NE(s.capsules[10].color, s.capsules[1].color);
  // Joints between consecutive links: midway between the link CGs of a straight snake.
  ASSERT_EQ(int(s.spheres.size()), m.n - 1);
  const Eigen::Vector3d mid = 0.5 * (link_pose(st.q, 3).r_G + link_pose(st.q, 4).r_G);
  EXPECT_LT((s.spheres[3].center - mid).norm(), 1e-12);
}

TEST(RenderScene, ObstaclesAndTouchedTint) {
  Model m = paper_model_with_obstacle();
  Obstacle box;
  box.shape = Obstacle::Shape::Box;
  box.center = Eigen::Vector2d(-1.0, 1.0);
  box.size = Eigen::Vector3d(0.4, 0.2, 0.3);
  box.yaw = 0.5;
  m.obstacles.push_back(box);
  Obstacle mesh;
  mesh.shape = Obstacle::Shape::Mesh;
  mesh.center = Eigen::Vector2d(2.0, -1.0);
  mesh.mesh_vertices = {{0, 0, 0}, {0.3, 0, 0}, {0, 0.3, 0}, {0, 0, 0.3}};
  mesh.mesh_triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.obstacles.push_back(mesh);
  const State st = straight(m, 0.0, 0.0);

  const RenderScene plain = build_render_scene(m, st, {}, RenderOptions{});
  ASSERT_EQ(plain.cylinders.size(), 1u);
  EXPECT_DOUBLE_EQ(plain.cylinders[0].radius, 0.2);
  EXPECT_DOUBLE_EQ(plain.cylinders[0].height, kObstacleDisplayHeight);
  EXPECT_LT((plain.cylinders[0].base - Eigen::Vector3d(1.0, 0.35, 0.0)).norm(), 1e-15);
  ASSERT_EQ(plain.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(plain.boxes[0].yaw, 0.5);
  EXPECT_DOUBLE_EQ(plain.boxes[0].center.z(), 0.15);  // standing on the ground
  ASSERT_EQ(plain.meshes.size(), 1u);
  EXPECT_EQ(plain.meshes[0].mesh->triangles.size(), 4u);
  EXPECT_EQ(plain.meshes[0].obstacle, 2);
  EXPECT_EQ(plain.cylinders[0].color, palette().obstacle);
  EXPECT_TRUE(plain.arrows.empty());

  ContactForce f;
  f.link = 5;
  f.target = 0;
  f.point = Eigen::Vector3d(0.8, 0.1, 0.08);
  f.normal_force = Eigen::Vector3d(0.0, -20.0, 0.0);
  RenderOptions opt;
  opt.show_forces = true;
  const RenderScene touched = build_render_scene(m, st, {f}, opt);
  EXPECT_EQ(touched.cylinders[0].color, palette().obstacle_touched);
  EXPECT_EQ(touched.boxes[0].color, palette().obstacle);
  ASSERT_EQ(touched.arrows.size(), 1u);
  EXPECT_LT((touched.arrows[0].tail - f.point).norm(), 1e-15);
  EXPECT_LT(touched.arrows[0].head.y(), f.point.y());  // along the force

  opt.tint_touched = false;
  opt.show_forces = false;
  const RenderScene off = build_render_scene(m, st, {f}, opt);
  EXPECT_EQ(off.cylinders[0].color, palette().obstacle);
  EXPECT_TRUE(off.arrows.empty());

  // Shared resources: the same mesh object every frame (uploaded once by the renderer).
  const SceneResources res = make_scene_resources(m);
  const RenderScene a = build_render_scene(m, st, {}, opt, &res);
  const RenderScene b = build_render_scene(m, st, {}, opt, &res);
  EXPECT_EQ(a.meshes[0].mesh.get(), b.meshes[0].mesh.get());
}

TEST(RenderScene, GridOnlyWithGround) {
  Model m = paper_model_with_obstacle();
  const State st = straight(m, 0.0, 0.0);
  const RenderScene with = build_render_scene(m, st, {}, RenderOptions{});
  EXPECT_TRUE(with.ground.enabled);
  EXPECT_DOUBLE_EQ(with.ground.grid_spacing, 0.5);
  m.has_ground = false;
  const RenderScene without = build_render_scene(m, st, {}, RenderOptions{});
  EXPECT_FALSE(without.ground.enabled);
}

TEST(RenderScene, CameraPresets) {
  CameraPreset p = CameraPreset::Side;
  EXPECT_TRUE(camera_from_name("follow", p));
  EXPECT_EQ(p, CameraPreset::Follow);
  EXPECT_TRUE(camera_from_name("top", p));
  EXPECT_EQ(p, CameraPreset::Top);
  EXPECT_TRUE(camera_from_name("side", p));
  EXPECT_EQ(p, CameraPreset::Side);
  EXPECT_FALSE(camera_from_name("Follow", p));
  EXPECT_FALSE(camera_from_name("", p));
  EXPECT_STREQ(camera_name(CameraPreset::Top), "top");

  const Model m = paper_model_with_obstacle();
  const State st = straight(m, 1.5, -0.7, 1.0);
  const Eigen::Vector3d cg = center_of_gravity(m, st.q);

  RenderOptions opt;
  opt.camera = CameraPreset::Follow;
  const RenderScene f = build_render_scene(m, st, {}, opt);
  EXPECT_LT((f.camera.target - cg).norm(), 1e-12);
  EXPECT_FALSE(f.camera.orthographic);
  EXPECT_GT(f.camera.eye.z(), cg.z() + 0.5);  // above, looking down at an angle
  double px = 0, py = 0;
  ASSERT_TRUE(project_to_pixel(f.camera, opt.width, opt.height, cg, px, py));
  EXPECT_NEAR(px, 0.5 * opt.width, 1e-6);
  EXPECT_NEAR(py, 0.5 * opt.height, 1e-6);

  opt.camera = CameraPreset::Top;
  const RenderScene t = build_render_scene(m, st, {}, opt);
  EXPECT_TRUE(t.camera.orthographic);
  const Eigen::Vector3d dir = (t.camera.target - t.camera.eye).normalized();
  EXPECT_NEAR(dir.z(), -1.0, 1e-12);  // straight down
  EXPECT_NEAR(t.camera.target.x(), cg.x(), 1e-12);
  EXPECT_NEAR(t.camera.target.y(), cg.y(), 1e-12);
  // x to the right, y up in the image.
  double x0, y0, x1, y1, x2, y2;
  ASSERT_TRUE(project_to_pixel(t.camera, 160, 120, Eigen::Vector3d(cg.x(), cg.y(), 0), x0, y0));
  ASSERT_TRUE(
      project_to_pixel(t.camera, 160, 120, Eigen::Vector3d(cg.x() + 0.5, cg.y(), 0), x1, y1));
  ASSERT_TRUE(
      project_to_pixel(t.camera, 160, 120, Eigen::Vector3d(cg.x(), cg.y() + 0.5, 0), x2, y2));
  EXPECT_GT(x1, x0);
  EXPECT_NEAR(y1, y0, 1e-9);
  EXPECT_LT(y2, y0);
  EXPECT_NEAR(x2, x0, 1e-9);

  // A fixed rectangle: its corners land inside the image, the centre at the image centre.
  opt.top_view = ViewRect{-1.0, -2.0, 5.0, 1.0};
  opt.width = 1000;
  opt.height = 500;
  const RenderScene r = build_render_scene(m, st, {}, opt);
  ASSERT_TRUE(project_to_pixel(r.camera, 1000, 500, Eigen::Vector3d(2.0, -0.5, 0), x0, y0));
  EXPECT_NEAR(x0, 500.0, 1e-6);
  EXPECT_NEAR(y0, 250.0, 1e-6);
  ASSERT_TRUE(project_to_pixel(r.camera, 1000, 500, Eigen::Vector3d(-1.0, 1.0, 0), x1, y1));
  EXPECT_GE(x1, -1e-6);
  EXPECT_GE(y1, -1e-6);
  ASSERT_TRUE(project_to_pixel(r.camera, 1000, 500, Eigen::Vector3d(5.0, -2.0, 0), x2, y2));
  EXPECT_LE(x2, 1000 + 1e-6);
  EXPECT_LE(y2, 500 + 1e-6);

  opt.camera = CameraPreset::Side;
  const RenderScene sd = build_render_scene(m, st, {}, opt);
  EXPECT_LT((sd.camera.target - cg).norm(), 1e-12);
  EXPECT_LT(sd.camera.eye.y(), cg.y());
}

TEST(RenderScene, Timestamp) {
  EXPECT_EQ(format_timestamp(12.345), "t = 12.35 s");
  EXPECT_EQ(format_timestamp(0.0), "t = 0.00 s");
  const Model m;
  State st = straight(m, 0, 0);
  st.t = 1.5;
  RenderOptions opt;
  EXPECT_EQ(build_render_scene(m, st, {}, opt).text->text, "t = 1.50 s");
  opt.show_timestamp = false;
  EXPECT_FALSE(build_render_scene(m, st, {}, opt).text.has_value());
}

}  // namespace
