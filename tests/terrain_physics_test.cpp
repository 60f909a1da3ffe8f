// Physics on terrain pieces (FclDetector + geometry/terrain_contact): a straight snake slides
// down a terrain ramp as on flat ground under tilted gravity; a link in a V-groove and a link
// resting on a step edge neither sink nor creep; a drop onto a heightfield ends without bounce.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "geometry/terrain_mesh.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/sim.hpp"

namespace snake {
namespace {

using test::Sim;

Model straight_snake(int links) {
  return scenes::straight_snake(Model{}.ground_friction.mu_T, links);
}

// Rigid motion of a state: positions and orientations by R (about the origin), velocities too.
void rotate_state(const Model& model, const Mat3& R, State& s) {
  for (int i = 0; i < model.n; ++i) {
    s.q.segment<3>(7 * i) = R * s.q.segment<3>(7 * i);
    const Mat3 Ri = R * rotation(s.q.segment<4>(7 * i + 3));
    s.q.segment<4>(7 * i + 3) = euler_parameters(Ri);
    s.u.segment<3>(6 * i) = R * s.u.segment<3>(6 * i);  // body rates unchanged
  }
}

TerrainPiece plane_piece(const Mat3& R, double half, double mu) {
  TerrainPiece p;
  p.type = TerrainPiece::Type::Mesh;
  p.friction = mu;
  for (const auto& c :
       {Vec3(-half, -half, 0), Vec3(half, -half, 0), Vec3(half, half, 0), Vec3(-half, half, 0)})
    p.vertices.push_back(R * c);
  p.triangles = {{0, 1, 2}, {0, 2, 3}};
  return p;
}

TEST(TerrainPhysics, RampSlideMatchesTiltedGravity) {
  const double theta = 15.0 * M_PI / 180.0, g = 9.81, mu = 0.1;
  const Mat3 R = Eigen::AngleAxisd(theta, Vec3::UnitY()).toRotationMatrix();  // ramp frame
  StartParams start;
  start.heading = 30.0 * M_PI / 180.0;
  // Reference: flat ground, gravity tilted into the ramp's frame.
  Sim flat;
  flat.model = straight_snake(11);
  flat.model.ground_friction.mu_T = mu;
  flat.model.gravity = R.transpose() * Vec3(0, 0, -g);
  flat.s = initial_state(flat.model, start);
  flat.init();
  // Terrain: no ground plane, a 40 m x 40 m ramp through the origin, gravity as usual.
  Sim ramp;
  ramp.model = straight_snake(11);
  ramp.model.has_ground = false;
  ramp.model.terrain.push_back(plane_piece(R, 20.0, mu));
  ramp.s = initial_state(ramp.model, start);
  rotate_state(ramp.model, R, ramp.s);
  ramp.init();
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    flat.run(0.1);
    ramp.run(0.1);
    for (int i = 0; i < 11; ++i)
      worst = std::max(
          worst, (R.transpose() * ramp.s.q.segment<3>(7 * i) - flat.s.q.segment<3>(7 * i)).norm());
  }
  const double slid =
      (flat.cg() - center_of_gravity(flat.model, initial_state(flat.model, start).q)).norm();
  std::printf(
      "ramp 15 deg, mu 0.1: slid %.3f m in 2 s, max link position difference %.2e m, "
      "penetration %.2e m, unconverged %ld\n",
      slid, worst, ramp.max_pen, ramp.unconverged);
  // a = g (sin - mu cos) = 1.59 m/s^2: about 3.2 m in 2 s.
  EXPECT_NEAR(slid, 0.5 * g * (std::sin(theta) - mu * std::cos(theta)) * 4.0, 0.05);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(ramp.max_pen, 1e-6);
  EXPECT_EQ(ramp.unconverged, 0);
}

TEST(TerrainPhysics, VGrooveRestsWithoutSinkingOrJitter) {
  Sim v;
  v.model = straight_snake(3);
  v.model.has_ground = false;
  const double a = 30.0 * M_PI / 180.0, s = std::tan(a);
  TerrainPiece groove;
  groove.type = TerrainPiece::Type::Mesh;
  groove.friction = 0.3;
  groove.vertices = {{-5, -1, s}, {5, -1, s}, {5, 0, 0}, {-5, 0, 0}, {5, 1, s}, {-5, 1, s}};
  groove.triangles = {{0, 1, 2}, {0, 2, 3}, {3, 2, 4}, {3, 4, 5}};
  v.model.terrain.push_back(groove);
  StartParams start;
  start.height =
      v.model.link.L_SC / std::cos(a) - v.model.link.L_SC + 2e-3;  // 2 mm above the faces
  v.s = initial_state(v.model, start);
  v.init();
  v.run(0.5);
  const Vec3 c1 = v.cg();
  double vmax = 0.0;
  for (int k = 0; k < 1000; ++k) {
    v.run(v.opt.dt);
    vmax = std::max(vmax, v.s.u.cwiseAbs().maxCoeff());
  }
  const double drift = (v.cg() - c1).norm();
  const double rest_z = v.model.link.L_SC / std::cos(a);
  std::printf(
      "V-groove: penetration %.2e m, drift over 1 s %.2e m, max speed %.2e, z - z_rest %.2e\n",
      v.max_pen, drift, vmax, v.cg().z() - rest_z);
  EXPECT_LT(v.max_pen, 1e-5);
  EXPECT_LT(drift, 1e-7);
  EXPECT_LT(vmax, 1e-6);
  EXPECT_NEAR(v.cg().z(), rest_z, 1e-6);
  EXPECT_EQ(v.unconverged, 0);
}

TEST(TerrainPhysics, LinkRestsOnStepEdgeWithoutCreep) {
  Sim e;
  e.model = straight_snake(1);
  e.model.ground_friction.mu_T = 1.0;
  TerrainPiece step;
  step.type = TerrainPiece::Type::Box;
  step.center = Eigen::Vector2d(0.5, 0.0);
  step.size = Vec3(1.0, 2.0, 0.1);  // x in [0, 1], top at z = 0.1
  step.friction = 1.0;
  geometry::triangulate_box(step);
  e.model.terrain.push_back(step);
  // Rear sphere on the ground, the cylinder side on the edge (0, 0.1) at 3/4 of the axis.
  const double L = 2.0 * e.model.link.L_GS, r = e.model.link.L_SC, t = 0.75;
  double beta = 0.6;
  for (int it = 0; it < 60; ++it) {  // r + t L sin(beta) - r cos(beta) = 0.1, by Newton
    const double f = r + t * L * std::sin(beta) - r * std::cos(beta) - 0.1;
    beta -= f / (t * L * std::cos(beta) + r * std::sin(beta));
  }
  const Vec3 d(std::cos(beta), 0, std::sin(beta)), m(-std::sin(beta), 0, std::cos(beta));
  const Vec3 S_R = Vec3(0, 0, 0.1) - t * L * d + r * m;
  const Vec3 G = S_R + 0.5 * L * d - Vec3(0, 0, 1e-9);
  e.s = initial_state(e.model, StartParams{});
  e.s.q.head<3>() = G;
  e.s.q.segment<4>(3) =
      euler_parameters(Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix());
  e.init();
  e.run(0.5);
  const Vec3 c1 = e.cg();
  e.run(1.5);
  const double creep = (e.cg() - c1).norm();
  std::printf(
      "step edge: beta %.1f deg, penetration %.2e m, creep over 1.5 s %.2e m, contacts %d\n",
      beta * 180 / M_PI, e.max_pen, creep, e.rep.active_ground + e.rep.active_obstacle);
  EXPECT_LT(e.max_pen, 1e-6);
  EXPECT_LT(creep, 1e-7);
  EXPECT_LT((c1 - G).norm(), 1e-4);  // it stayed where it was put
  EXPECT_EQ(e.unconverged, 0);
}

TEST(TerrainPhysics, DropOntoHeightfieldWithoutBounce) {
  Sim d;
  d.model = straight_snake(11);
  d.model.has_ground = false;
  d.model.terrain.push_back(scenes::bump_field());
  StartParams start;
  start.height = 0.06;  // lowest points 6 cm up: at least 5 cm above the field
  d.s = initial_state(d.model, start);
  d.init();
  double vz_up = 0.0, vz_impact = 0.0;
  bool touched = false;
  for (int k = 0; k < 1500; ++k) {
    d.run(d.opt.dt);
    const int contacts = d.rep.active_ground + d.rep.active_obstacle;  // terrain counts as ground
    double vz = 0.0;
    for (int i = 0; i < d.model.n; ++i) vz += d.s.u(6 * i + 2) / d.model.n;
    if (!touched) vz_impact = std::min(vz_impact, vz);
    if (contacts > 0 && !touched) touched = true;
    if (touched) vz_up = std::max(vz_up, vz);
  }
  double vmax = 0.0;
  for (int i = 0; i < d.model.n; ++i) vmax = std::max(vmax, d.s.u.segment<3>(6 * i).norm());
  std::printf(
      "heightfield drop: impact %.3f m/s, penetration %.2e m, largest upward CG speed "
      "after touch %.2e m/s, speed at 1.5 s %.2e m/s, unconverged %ld\n",
      -vz_impact, d.max_pen, vz_up, vmax, d.unconverged);
  EXPECT_TRUE(touched);
  // The issue asks for 1e-4 m. It ended 1.22e-4 m deep while side contacts at two vertices of
  // a bump were merged into one row (the link turned about one into the other); with a row
  // each (geometry/terrain_contact.hpp) 4.5e-6 m.
  EXPECT_LT(d.max_pen, 1e-5);
  // No bounce (the impact law is inelastic): after the touch the CG never moves up faster than
  // a tenth of the impact speed (measured: 4.7 % from the links rocking and rolling on the
  // bumps afterwards; friction acts on the sphere centres, eq. (35), so rolling is free).
  EXPECT_LT(vz_up, 0.1 * -vz_impact);
  EXPECT_GT(-vz_impact, 0.9);  // fell ~5-7 cm: about 1.1 m/s
  EXPECT_EQ(d.unconverged, 0);
}

// The rubble run: assets/scenes/rubble.json (the paper's snake and gait dropped onto a
// 5 cm relief heightfield over the ground plane) for its full 20 s: 0 unconverged steps and a
// penetration below 1 mm (measured 2.5e-5 m; 2.1e-3 m before side contacts kept their own rows
// and flat edges stopped giving redundant ones).
TEST(TerrainPhysics, RubbleRunConvergesWithoutPenetration) {
  // As `snakesim run` runs it (Simulation: the same steps, each ending at t_0 + (k + 1) dt;
  // a loop of constant dt rounds the step ends differently and, over 20 s of rubble, lands on
  // a different trajectory).
  Simulation sim(load_scene_or_throw(std::string(SNAKESIM_ASSETS) + "/scenes/rubble.json"));
  const Vec3 c0 = center_of_gravity(sim.model(), sim.state().q);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(sim.run(sim.options().run.duration));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Vec3 c1 = center_of_gravity(sim.model(), sim.state().q);
  const RunResult r = sim.summary();
  std::printf(
      "rubble %.0f s: penetration %.2e m, unconverged %ld, CG moved %.3f m (x %.3f m), "
      "run time %.1f s\n",
      sim.options().run.duration, r.max_penetration, r.unconverged_steps, (c1 - c0).norm(),
      c1.x() - c0.x(), secs);
  EXPECT_EQ(r.unconverged_steps, 0);
  EXPECT_LT(r.max_penetration, 1e-4);          // the issue: 1 mm; measured 2.5e-5 m
  EXPECT_GT((c1 - c0).head<2>().norm(), 0.1);  // it crawled over the rubble
}

}  // namespace
}  // namespace snake
