// A straight snake (gait none) sliding at v0 into one obstacle of each shape (cylinder, box with
// yaw, convex mesh) stops or glances off without passing through it: the deepest penetration at
// any step end is at most one step's travel v0 dt (Moreau's scheme detects the contact at the
// midpoint q_M: a gap just above 0 there is missed, and q_E and the next midpoint travel
// v0 dt / 2 each before the impact law acts, so it can overshoot by up to v0 dt), and the snake
// stays behind the obstacle. With obstacle friction, a snake pressed against a wall while sliding
// along it loses speed at the Coulomb rate mu_H F_N / m, faster than on a frictionless wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/runner.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "scene/mesh.hpp"
#include "tests/support/scenes.hpp"

namespace snake {
namespace {

constexpr double kPi = 3.14159265358979323846;

Model straight_snake(const Obstacle& obstacle, double mu_ground = 0.05) {
  Model m = scenes::straight_snake(mu_ground);
  m.obstacles.push_back(obstacle);
  return m;
}

// x of the head's tip of a straight snake along +x with its CG at the origin [m].
double head_tip_x(const Model& m) { return 0.5 * (m.n - 1) * m.link.L + m.link.L_GS + m.link.L_SC; }

using scenes::cylinder;

Obstacle box(double x, double y, const Vec3& size, double yaw_deg) {
  return scenes::box(x, y, size, yaw_deg * kPi / 180.0);
}

// The hexagonal prism of assets/meshes/hex_prism.obj (circumradius 0.15 m scale), loaded with io.
Obstacle hex_prism(double x, double y, double yaw_deg, double scale = 1.0) {
  Obstacle o;
  o.shape = Obstacle::Shape::Mesh;
  o.center = Eigen::Vector2d(x, y);
  o.yaw = yaw_deg * kPi / 180.0;
  o.mesh = SNAKESIM_ASSETS "/meshes/hex_prism.obj";
  io::TriMesh mesh;
  std::string error;
  EXPECT_TRUE(io::load_mesh(o.mesh, scale, mesh, error)) << error;
  o.mesh_vertices = mesh.vertices;
  o.mesh_triangles = mesh.triangles;
  return o;
}

struct SlideResult {
  double max_penetration = 0.0;  // max over steps of -StepReport.min_gap (0 if never negative) [m]
  long obstacle_steps = 0;       // steps with an active obstacle contact
  long unconverged = 0;
  Vec3 cg_end = Vec3::Zero();
  Vec3 v_cg_end = Vec3::Zero();                 // mean link velocity at the end [m/s]
  double max_link_x = -1e9, max_link_y = -1e9;  // largest link-CG x and y over the run [m]
  // Smallest horizontal distance of a link CG (a point of the link's axis) from the obstacle's
  // centre: independent of the detector, it must stay above r_in + L_SC - v0 dt, with r_in the
  // obstacle's inscribed radius, or the link's axis went into the obstacle [m].
  double min_clearance = 1e9;
  double seconds_per_step = 0.0;  // wall time of a step [s]
};

Vec3 mean_velocity(const Model& m, const State& s) {
  Vec3 v = Vec3::Zero();
  for (int i = 0; i < m.n; ++i) v += s.u.segment<3>(6 * i);
  return v / m.n;
}

// Steps the straight snake from `start` for `t` seconds with the FCL detector.
SlideResult slide(const Model& model, const StartParams& start, double t, StepOptions opt = {}) {
  geometry::FclDetector detector(contact_world(model));
  Workspace ws(model);
  StepReport rep;
  State s = initial_state(model, start);
  SlideResult r;
  const long steps = std::lround(t / opt.dt);
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    step(model, opt, opt.dt, &detector, s, ws, rep);
    if (!rep.converged) ++r.unconverged;
    r.max_penetration = std::max(r.max_penetration, -rep.min_gap);
    if (rep.active_obstacle > 0) ++r.obstacle_steps;
    const Eigen::Vector2d c = model.obstacles.front().center;
    for (int i = 0; i < model.n; ++i) {
      r.max_link_x = std::max(r.max_link_x, s.q(7 * i));
      r.max_link_y = std::max(r.max_link_y, s.q(7 * i + 1));
      r.min_clearance = std::min(r.min_clearance, (s.q.segment<2>(7 * i) - c).norm());
    }
  }
  r.seconds_per_step =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
  r.cg_end = center_of_gravity(model, s.q);
  r.v_cg_end = mean_velocity(model, s);
  return r;
}

constexpr double kV0 = 1.5;  // sliding speed [m/s]

// Head on along the snake's axis into `obstacle`, whose nearest surface point on the axis is at
// x_front: the snake stops there, and stays behind it.
SlideResult expect_stops(const char* name, const Obstacle& obstacle, double x_front,
                         const StepOptions& opt = {}) {
  const Model model = straight_snake(obstacle);
  StartParams st;
  st.velocity = Vec3(kV0, 0.0, 0.0);
  const SlideResult r = slide(model, st, 1.0, opt);
  std::printf(
      "%s: max penetration %.3e m (bound v0 dt = %.1e m), %ld steps in contact, "
      "CG end (%.4f, %.4f), v end (%.4f, %.4f) m/s\n",
      name, r.max_penetration, kV0 * opt.dt, r.obstacle_steps, r.cg_end.x(), r.cg_end.y(),
      r.v_cg_end.x(), r.v_cg_end.y());
  EXPECT_EQ(r.unconverged, 0);
  EXPECT_GT(r.obstacle_steps, 0) << name << ": the snake never reached the obstacle";
  EXPECT_LE(r.max_penetration, kV0 * opt.dt) << name;
  // The head link's centre never got past the obstacle's front, and the CG stays half a snake
  // behind it: the inelastic impact (57) took the forward momentum.
  EXPECT_LT(r.max_link_x, x_front) << name;
  EXPECT_LT(r.cg_end.x(), x_front - 0.5 * (model.n - 1) * model.link.L) << name;
  EXPECT_LT(std::abs(r.v_cg_end.x()), 1e-3) << name;
  return r;
}

// The same with an obstacle that deflects the head towards -y: the snake glances off and goes
// round it on the -y side (r_in: the obstacle's inscribed radius).
void expect_glances(const char* name, const Obstacle& obstacle, double r_in) {
  const Model model = straight_snake(obstacle);
  StartParams st;
  st.velocity = Vec3(kV0, 0.0, 0.0);
  const StepOptions opt;
  const SlideResult r = slide(model, st, 1.0, opt);
  const double clearance = r_in + model.link.L_SC - kV0 * opt.dt;
  std::printf(
      "%s: max penetration %.3e m (bound v0 dt = %.1e m), %ld steps in contact, "
      "link CGs at least %.4f m from the obstacle's centre (must be > %.4f), "
      "CG end (%.4f, %.4f), v end (%.4f, %.4f) m/s\n",
      name, r.max_penetration, kV0 * opt.dt, r.obstacle_steps, r.min_clearance, clearance,
      r.cg_end.x(), r.cg_end.y(), r.v_cg_end.x(), r.v_cg_end.y());
  EXPECT_EQ(r.unconverged, 0);
  EXPECT_GT(r.obstacle_steps, 0) << name << ": the snake never reached the obstacle";
  EXPECT_LE(r.max_penetration, kV0 * opt.dt) << name;
  EXPECT_GT(r.min_clearance, clearance) << name << ": a link went into the obstacle";
  EXPECT_LT(r.v_cg_end.y(), -1e-2) << name << ": the hit should push the snake towards -y";
  EXPECT_LT(r.cg_end.y(), obstacle.center.y()) << name << ": the snake should pass on the -y side";
  // Frictionless obstacle, inelastic impact: the snake lost speed but is not faster than before.
  EXPECT_LT(r.v_cg_end.norm(), kV0) << name;
}

TEST(ObstacleSlide, HeadOnIntoCylinderStopsWithinOneStepOfPenetration) {
  const Model probe;
  const double r = 0.2, x_front = head_tip_x(probe) + 0.1;
  expect_stops("cylinder r 0.2 head on", cylinder(x_front + r, 0.0, r), x_front);
}

TEST(ObstacleSlide, PredictiveContactsEndTheImpactTouching) {
  // Beyond the paper (and the default): with predictive contacts the head stops at the
  // surface, not up to v0 dt inside it as with the paper's midpoint activation.
  const Model probe;
  const double x_front = head_tip_x(probe) + 0.1;
  StepOptions opt;
  opt.predictive_contacts = false;
  const double r = 0.2;
  const SlideResult paper =
      expect_stops("cylinder r 0.2, paper activation", cylinder(x_front + r, 0.0, r), x_front, opt);
  opt.predictive_contacts = true;
  const SlideResult pred =
      expect_stops("cylinder r 0.2, predictive", cylinder(x_front + r, 0.0, r), x_front, opt);
  EXPECT_LT(pred.max_penetration, 1e-9);
  EXPECT_LT(pred.max_penetration, 0.1 * paper.max_penetration);
  const SlideResult box_pred = expect_stops(
      "box 0.3 m, predictive", box(x_front + 0.15, 0.0, Vec3(0.3, 0.3, 0.5), 0.0), x_front, opt);
  EXPECT_LT(box_pred.max_penetration, 1e-9);
}

TEST(ObstacleSlide, HeadOnIntoConvexMeshStops) {
  const Model probe;
  const double x_front = head_tip_x(probe) + 0.1;
  // Hex prism with yaw 0: its vertex at angle 180 deg points at the snake.
  expect_stops("hex prism mesh yaw 0", hex_prism(x_front + 0.15, 0.0, 0.0), x_front);
  // Yaw 30 deg: a face (apothem 0.15 cos 30 deg) faces the snake.
  const double apothem = 0.15 * std::cos(30.0 * kPi / 180.0);
  expect_stops("hex prism mesh yaw 30", hex_prism(x_front + apothem, 0.0, 30.0), x_front);
}

TEST(ObstacleSlide, HeadOnIntoBoxStops) {
  const Model probe;
  const double x_front = head_tip_x(probe) + 0.1;
  expect_stops("box 0.3 m yaw 0", box(x_front + 0.15, 0.0, Vec3(0.3, 0.3, 0.5), 0.0), x_front);
}

TEST(ObstacleSlide, OffCentreCylinderGlancesOff) {
  const Model probe;
  const double r = 0.05, x_front = head_tip_x(probe) + 0.1;
  // Hit 5 cm off the axis: the head is pushed towards -y and the snake slides past.
  expect_glances("cylinder r 0.05 off centre", cylinder(x_front + r, 0.05, r), r);
}

TEST(ObstacleSlide, YawedBoxGlancesOff) {
  const Model probe;
  // A 0.3 m x 0.3 m box turned by 30 deg: the face towards the snake is tilted, its normal
  // (-cos 30, -sin 30) pushes the head towards -y.
  const double half = 0.15, yaw = 30.0;
  const double xc = head_tip_x(probe) + 0.1 + half / std::cos(yaw * kPi / 180.0);
  expect_glances("box 0.3 m yaw 30 deg", box(xc, 0.0, Vec3(0.3, 0.3, 0.5), yaw), half);
}

TEST(ObstacleSlide, BroadsideIntoCylinderAndBoxCornerStops) {
  // The snake slides along +y (broadside) into a cylinder, then into the corner of a box turned
  // by 45 deg, both in front of link 6 (index 5, CG at x = 0); the snake folds round it and
  // must not go through it.
  const Model probe;
  const double y_front = probe.link.L_SC + 0.1;  // the obstacle's nearest point [m]
  const double half = 0.1;
  for (int shape = 0; shape < 2; ++shape) {
    Obstacle o = shape == 0 ? cylinder(0.03, y_front + 0.1, 0.1)
                            : box(0.03, y_front + half * std::sqrt(2.0), Vec3(0.2, 0.2, 0.5), 45.0);
    const Model model = straight_snake(o);
    StartParams st;
    st.velocity = Vec3(0.0, kV0, 0.0);
    const StepOptions opt;
    const SlideResult r = slide(model, st, 1.0, opt);
    const double clearance = (shape == 0 ? 0.1 : half) + model.link.L_SC - kV0 * opt.dt;
    std::printf(
        "broadside into %s: max penetration %.3e m (bound %.1e m), %ld steps in "
        "contact, link CGs at least %.4f m from its centre (must be > %.4f), "
        "v end (%.4f, %.4f) m/s\n",
        shape == 0 ? "cylinder r 0.1" : "box corner (yaw 45)", r.max_penetration, kV0 * opt.dt,
        r.obstacle_steps, r.min_clearance, clearance, r.v_cg_end.x(), r.v_cg_end.y());
    EXPECT_EQ(r.unconverged, 0);
    EXPECT_GT(r.obstacle_steps, 0);
    EXPECT_LE(r.max_penetration, kV0 * opt.dt);
    EXPECT_GT(r.min_clearance, clearance);
    EXPECT_LT(r.v_cg_end.y(), 0.5 * kV0);
  }
}

// Sliding along +x at v0 beside a wall, with a gravity component a_y pressing the snake into
// it (a floor tilted sideways). The wall is a cylinder of radius 50 m, nearly flat over the
// snake's length (see SnakePressedFlatAgainstBoxFaceDoesNotSink for a box face). The
// wall's friction mu_H adds a deceleration of about mu_H a_y to the ground's mu_T g.
TEST(ObstacleSlide, FrictionalWallSlowsSidewaysPushedSnake) {
  const double a_y = 3.0, mu_T = 0.05, g = 9.81, T = 0.5, R = 50.0;
  double vx[2] = {0.0, 0.0}, pen[2] = {0.0, 0.0};
  const double mu_H[2] = {0.0, 0.5};
  for (int k = 0; k < 2; ++k) {
    Obstacle wall = cylinder(0.0, -(0.0795 + 1e-4 + R), R);
    wall.friction = mu_H[k];
    Model model = straight_snake(wall, mu_T);
    model.gravity = Vec3(0.0, -a_y, -g);
    StartParams st;
    st.velocity = Vec3(kV0, 0.0, 0.0);
    const SlideResult r = slide(model, st, T);
    vx[k] = r.v_cg_end.x();
    pen[k] = r.max_penetration;
    EXPECT_EQ(r.unconverged, 0);
    EXPECT_GT(r.obstacle_steps, std::lround(0.9 * T / 1e-3)) << "the snake left the wall";
    EXPECT_LE(r.max_penetration, 1e-3);
  }
  const double vx_frictionless = kV0 - mu_T * g * T;
  const double vx_friction = kV0 - (mu_T * g + mu_H[1] * a_y) * T;
  std::printf(
      "along the wall after %.1f s: v_x %.5f m/s frictionless (flat wall %.5f), %.5f m/s "
      "at mu_H 0.5 (flat wall %.5f); max penetration %.2e / %.2e m\n",
      T, vx[0], vx_frictionless, vx[1], vx_friction, pen[0], pen[1]);
  // The wall's curvature adds ~1 cm/s (its normal leans forward past x = 0).
  EXPECT_NEAR(vx[0], vx_frictionless, 2e-2);
  EXPECT_NEAR(vx[0] - vx[1], mu_H[1] * a_y * T, 3e-2);
  EXPECT_LT(vx[1], vx[0] - 0.5);
}

// A snake lying flat against a flat face, pressed into it by a_y = 3 m/s^2 (a floor tilted
// sideways), at rest and sliding along it at v0. The whole axis of each link is at the minimal
// distance; a single contact per link and obstacle (one point of that stretch, in practice an
// alternating link end) let the link yaw about it and the other end sink at ~3.4 mm/s (1.2 cm
// in 3 s, resting steps ~70 ms each). With the end spheres as contacts of their own
// (ContactPoint::feature 1, 2) the face holds each link at both ends, like the ground.
void expect_flat_face_holds(const char* name, const Obstacle& wall, double t_rest, double t_slide) {
  Model model = straight_snake(wall, 0.05);
  model.gravity = Vec3(0.0, -3.0, -9.81);
  const double bound_rest = t_rest > 1.0 ? 2e-4 : 1e-4;
  const SlideResult rest = slide(model, StartParams{}, t_rest);
  StartParams st;
  st.velocity = Vec3(kV0, 0.0, 0.0);
  const SlideResult sliding = slide(model, st, t_slide);
  std::printf(
      "%s, pressed flat: max penetration %.3e m at rest (%.1f s, %.2f ms/step), "
      "%.3e m sliding at %.1f m/s (%.1f s, %.2f ms/step), v_x end %.4f m/s\n",
      name, rest.max_penetration, t_rest, 1e3 * rest.seconds_per_step, sliding.max_penetration, kV0,
      t_slide, 1e3 * sliding.seconds_per_step, sliding.v_cg_end.x());
  for (const SlideResult* r : {&rest, &sliding}) {
    EXPECT_EQ(r->unconverged, 0) << name;
    EXPECT_GT(r->obstacle_steps, 0) << name;
  }
  EXPECT_LT(rest.max_penetration, bound_rest) << name << " at rest";
  EXPECT_LT(sliding.max_penetration, 1e-4) << name << " sliding";
  // The snake is held, not pushed away either: it stays at the wall.
  EXPECT_LT(std::abs(rest.cg_end.y()), 1e-3) << name;
  EXPECT_LT(std::abs(sliding.cg_end.y()), 1e-3) << name;
  // Step times are printed, not asserted (speed belongs to bench/; under sanitizers a step is
  // 30x slower): before the fix a resting step took ~70 ms, now ~0.1 ms in Release.
}

TEST(ObstacleSlide, SnakePressedFlatAgainstBoxFaceDoesNotSink) {
  // Box face at y = -(L_SC + 1e-4): a 0.1 mm gap at the start.
  expect_flat_face_holds("box face", box(0.0, -(0.0795 + 0.1 + 1e-4), Vec3(8.0, 0.2, 0.5), 0.0),
                         3.0, 0.5);
}

TEST(ObstacleSlide, SnakePressedFlatAgainstMeshFaceDoesNotSink) {
  // The hex prism scaled by 40 (circumradius 6 m): its face with normal +y (between the
  // vertices at 60 and 120 deg) spans x in [-3, 3] at y = apothem, 1e-4 m from the snake.
  const double R = 40.0 * 0.15, apothem = R * std::cos(30.0 * kPi / 180.0);
  expect_flat_face_holds("mesh face", hex_prism(0.0, -(0.0795 + 1e-4 + apothem), 0.0, 40.0), 0.5,
                         0.5);
}

}  // namespace
}  // namespace snake
