// Issue 25, one friction law on every surface: the snake's law (isotropic or the anisotropic
// ellipse) and its friction point act the same way on the flat plane, the inclined plane and
// flat terrain pieces; metamorphic equivalences between them, and the flat tessellation that
// neither brakes nor launches a sliding link.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "engine/contact.hpp"
#include "engine/ground.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "geometry/terrain_mesh.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/sim.hpp"

namespace snake {
namespace {

using test::Sim;

// Rigid motion of a state: x -> R x + d, orientations by R; velocities by R (body rates kept).
void move_state(const Model& model, const Mat3& R, const Vec3& d, State& s) {
  for (int i = 0; i < model.n; ++i) {
    s.q.segment<3>(7 * i) = R * s.q.segment<3>(7 * i) + d;
    s.q.segment<4>(7 * i + 3) = euler_parameters(R * rotation(s.q.segment<4>(7 * i + 3)));
    s.u.segment<3>(6 * i) = R * s.u.segment<3>(6 * i);
  }
}

// The largest |R x_a + d - x_b| over the link positions of two states.
double max_difference(const Model& model, const Mat3& R, const Vec3& d, const State& a,
                      const State& b) {
  double worst = 0.0;
  for (int i = 0; i < model.n; ++i)
    worst = std::max(worst, (R * a.q.segment<3>(7 * i) + d - b.q.segment<3>(7 * i)).norm());
  return worst;
}

// The equivalences compare two runs that differ only by rounding: solved to this residual
// (instead of 1e-10 N s), the contact problems' solutions differ by rounding too, and so the
// trajectories (at 1e-10 N s the two Newton runs stop at different iterates: 1e-7 m over 2 s).
constexpr double kTightTolerance = 1e-14;

void set_law(Model& m, bool aniso) {
  if (aniso) {
    m.ground_friction.kind = FrictionLaw::Kind::Anisotropic;
    m.ground_friction.mu_along = 0.05;
    m.ground_friction.mu_across = 0.3;
  } else {
    m.ground_friction.mu_T = 0.1;
  }
}

// The law's force directions against their analytic case: W_T^T u is the velocity along t1, t2
// of the friction point, the axis point r_G + s e_z (sphere_centre) or the touching point
// r_G + s e_z - L_SC n (contact_point), for a random pose, velocity and surface normal; the
// anisotropic tangents are along the axis projected on the surface and across it.
TEST(OneFrictionLaw, ForceDirectionsAreTheFrictionPointsVelocity) {
  std::srand(7);
  auto rnd = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  for (int trial = 0; trial < 50; ++trial) {
    LinkPose P;
    P.r_G = Vec3(rnd(), rnd(), rnd());
    P.p = Vec4(rnd(), rnd(), rnd(), rnd()).normalized();
    P.R = rotation(P.p);
    P.e_z = P.R.col(2);
    Vec6 u;
    for (int k = 0; k < 6; ++k) u(k) = rnd();
    const Vec3 n = Vec3(rnd(), rnd(), 1.5).normalized();
    const Vec3 t1 = n.cross(Vec3::UnitX()).normalized(), t2 = n.cross(t1);
    SurfaceFrame f;
    f.n = n;
    f.t1 = t1;
    f.t2 = t2;
    f.s = 0.1 * rnd();
    f.L_SC = 0.08;
    for (const bool aniso : {false, true})
      for (const FrictionPoint fp : {FrictionPoint::SphereCentre, FrictionPoint::ContactPoint}) {
        FrictionLaw law;
        if (aniso) {
          law.kind = FrictionLaw::Kind::Anisotropic;
          law.mu_along = 0.1;
          law.mu_across = 0.4;
        }
        ContactPoint c;
        ForceDirections W;
        apply_friction_law(law, 0.3, fp, P, f, c, W);
        const Vec3 omega_I = P.R * u.tail<3>();
        const Vec3 x = P.r_G + f.s * P.e_z - (fp == FrictionPoint::ContactPoint ? f.L_SC : 0.0) * n;
        const Vec3 v = u.head<3>() + omega_I.cross(x - P.r_G);
        EXPECT_NEAR(W.w_T1.dot(u), c.t1.dot(v), 1e-14);
        EXPECT_NEAR(W.w_T2.dot(u), c.t2.dot(v), 1e-14);
        EXPECT_NEAR(c.t1.dot(n), 0.0, 1e-15);
        EXPECT_NEAR(c.t2.dot(n), 0.0, 1e-15);
        EXPECT_NEAR(c.t1.cross(c.t2).dot(n), 1.0, 1e-14);
        EXPECT_EQ(c.mu, 0.3);
        if (aniso) {
          const Vec3 along = (P.e_z - P.e_z.dot(n) * n).normalized();
          EXPECT_NEAR((c.t1 - along).norm(), 0.0, 1e-14);
          EXPECT_NEAR(c.friction_scale(0), 0.25, 1e-15);
          EXPECT_EQ(c.friction_scale(1), 1.0);
        } else {
          EXPECT_EQ(c.t1, t1);
          EXPECT_EQ(c.friction_scale, Eigen::Vector2d::Ones());
        }
      }
  }
}

// A passive straight snake lying across a 10 deg slope (axis horizontal, downhill across it):
// with friction_across 0.3 > tan 10 deg it holds; before, the inclined plane dropped the
// ellipse and it slid 2.44 m in 2 s (the unused default 0.05).
TEST(OneFrictionLaw, AnisotropicHoldsAcrossASlope) {
  Sim a;
  a.model = scenes::straight_snake(0.05, 11);
  set_law(a.model, true);
  set_ground_slope(a.model, 10.0 * M_PI / 180.0, 0.0);
  StartParams start;
  start.heading = 0.5 * M_PI;  // along e_y: horizontal on a plane falling towards e_x
  a.s = initial_state(a.model, start);
  a.init();
  const Vec3 c0 = a.cg();
  a.run(2.0);
  const double slid = (a.cg() - c0).norm();
  std::printf("across a 10 deg slope, across 0.3: slid %.3e m in 2 s\n", slid);
  EXPECT_LT(slid, 1e-3);
  // Along the slope (downhill along the axis, friction_along 0.05 < tan 10 deg) it slides.
  Sim b;
  b.model = a.model;
  start.heading = 0.0;
  b.s = initial_state(b.model, start);
  b.init();
  const Vec3 b0 = b.cg();
  b.run(2.0);
  EXPECT_GT((b.cg() - b0).norm(), 1.0);
}

// slope_deg against the same slope made by tilting gravity (the flat plane is the inclined one
// with n = e_z), isotropic and anisotropic, both friction points: a straight snake sliding
// obliquely down the slope agrees to rounding (1e-9 m over 2 s); under the paper's gait the
// stick-slip switches amplify rounding: how far depends on the rounding of the build (measured
// up to 2.6e-6 m over 2 s in earlier rounds; 4.1e-6, 5.7e-6 and 1.3e-5 m with this round's
// elimination and projection changes alone and together, anisotropic at the sphere centre), so
// the bound is 5e-5 m, far below the slope's effect (metres in 2 s).
TEST(OneFrictionLaw, InclinedPlaneEqualsTiltedGravity) {
  const double slope = 10.0 * M_PI / 180.0, downhill = 30.0 * M_PI / 180.0;
  for (const bool gait : {false, true})
    for (const bool aniso : {false, true})
      for (const FrictionPoint fp : {FrictionPoint::SphereCentre, FrictionPoint::ContactPoint}) {
        Sim inclined;
        inclined.model.n = 11;
        if (!gait) inclined.model.gait.type = GaitParams::Type::None;
        set_law(inclined.model, aniso);
        set_ground_slope(inclined.model, slope, downhill);
        inclined.opt.friction_point = fp;
        inclined.opt.tolerance = kTightTolerance;
        const Mat3 R = inclined.model.ground_frame;  // plane frame -> I
        StartParams start;
        start.heading = 100.0 * M_PI / 180.0;
        if (!gait) start.velocity = R * Vec3(0.6, -0.4, 0.0);  // in the plane, oblique to the axis
        inclined.s = initial_state(inclined.model, start);
        inclined.init();
        Sim flat;
        flat.model = inclined.model;
        set_ground_slope(flat.model, 0.0, 0.0);
        flat.model.gravity = R.transpose() * inclined.model.gravity;
        flat.opt = inclined.opt;
        flat.s = inclined.s;
        move_state(flat.model, R.transpose(), Vec3::Zero(), flat.s);
        flat.init();
        double worst = 0.0;
        for (int k = 0; k < 20; ++k) {
          inclined.run(0.1);
          flat.run(0.1);
          worst = std::max(
              worst, max_difference(flat.model, R.transpose(), Vec3::Zero(), inclined.s, flat.s));
        }
        std::printf("slope vs tilted gravity, %s, %s, %s: max difference %.2e m over 2 s\n",
                    gait ? "paper gait" : "sliding", aniso ? "anisotropic" : "isotropic",
                    fp == FrictionPoint::ContactPoint ? "contact_point" : "sphere_centre", worst);
        EXPECT_LT(worst, gait ? 5e-5 : 1e-9);
        EXPECT_EQ(inclined.unconverged, 0);
      }
}

// The whole scene rotated about e_z and translated: the trajectory is rotated and translated
// (open ground, isotropic and anisotropic; both friction points): a sliding straight snake to
// 1e-8 m over 2 s; under the paper's gait rounding is amplified (up to 7.2e-7 m, bound 5e-6 m).
TEST(OneFrictionLaw, RotationAboutVerticalAndTranslation) {
  const double phi = 0.7;
  const Mat3 R = Eigen::AngleAxisd(phi, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 d(3.0, -2.0, 0.0);
  for (const bool gait : {false, true})
    for (const bool aniso : {false, true})
      for (const FrictionPoint fp : {FrictionPoint::SphereCentre, FrictionPoint::ContactPoint}) {
        Sim a;
        a.model.n = 11;
        if (!gait) a.model.gait.type = GaitParams::Type::None;
        set_law(a.model, aniso);
        a.opt.friction_point = fp;
        a.opt.tolerance = kTightTolerance;
        StartParams start;
        start.heading = 0.3;
        if (!gait) start.velocity = Vec3(1.5, 0.8, 0.0);
        a.s = initial_state(a.model, start);
        a.init();
        Sim b;
        b.model = a.model;
        b.opt = a.opt;
        StartParams moved = start;
        moved.heading = start.heading + phi;
        moved.velocity = R * start.velocity;
        moved.position = (R * Vec3(start.position.x(), start.position.y(), 0.0) + d).head<2>();
        b.s = initial_state(b.model, moved);
        b.init();
        double worst = 0.0;
        for (int k = 0; k < 20; ++k) {
          a.run(0.1);
          b.run(0.1);
          worst = std::max(worst, max_difference(a.model, R, d, a.s, b.s));
        }
        std::printf("rotated about e_z + translated, %s, %s, fp %d: max difference %.2e m\n",
                    gait ? "paper gait" : "sliding", aniso ? "anisotropic" : "isotropic",
                    static_cast<int>(fp), worst);
        EXPECT_LT(worst, gait ? 5e-6 : 1e-8);
      }
}

// Flat terrain at z = 0 (no ground plane): a heightfield, a triangulated mesh, a box top.
enum class Flat { Heightfield, Mesh, BoxTop };
const char* name(Flat f) {
  return f == Flat::Heightfield ? "heightfield" : f == Flat::Mesh ? "mesh" : "box top";
}

TerrainPiece flat_piece(Flat kind, double x0, double x1, double half_y, double mu) {
  TerrainPiece p;
  p.friction = mu;
  switch (kind) {
    case Flat::Heightfield:
      p.type = TerrainPiece::Type::Heightfield;
      p.cell = 0.1;
      p.origin = Eigen::Vector2d(x0, -half_y);
      p.cols = static_cast<int>(std::lround((x1 - x0) / p.cell)) + 1;
      p.rows = static_cast<int>(std::lround(2.0 * half_y / p.cell)) + 1;
      p.heights.assign(static_cast<std::size_t>(p.rows * p.cols), 0.0);
      geometry::triangulate_heightfield(p);
      break;
    case Flat::Mesh: {  // a grid of 0.25 m squares, each split along the other diagonal
      p.type = TerrainPiece::Type::Mesh;
      const double h = 0.25;
      const int nx = static_cast<int>(std::lround((x1 - x0) / h)),
                ny = static_cast<int>(std::lround(2.0 * half_y / h));
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) p.vertices.emplace_back(x0 + i * h, -half_y + j * h, 0.0);
      auto v = [&](int i, int j) { return j * (nx + 1) + i; };
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          p.triangles.emplace_back(v(i, j), v(i + 1, j), v(i, j + 1));
          p.triangles.emplace_back(v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
        }
      break;
    }
    case Flat::BoxTop:
      p.type = TerrainPiece::Type::Box;
      p.center = Eigen::Vector2d(0.5 * (x0 + x1), 0.0);
      p.size = Vec3(x1 - x0, 2.0 * half_y, 0.5);
      geometry::triangulate_box(p);
      for (Vec3& v : p.vertices) v.z() -= p.size.z();  // its top at z = 0
      break;
  }
  return p;
}

// A frictionless link sliding along its axis over flat terrain keeps its speed and
// stays on the surface (before: look-ahead contacts with the next cell's edges, normals tilted
// 11 deg, carried force; at 1 m/s, dt 1e-2, it covered 0.79 m instead of 1 m in 1 s, at 10 m/s
// it was thrown 27 cm up).
TEST(FlatTerrain, FrictionlessSlideKeepsSpeedAndSurface) {
  for (const Flat kind : {Flat::Heightfield, Flat::Mesh, Flat::BoxTop})
    for (const double v0 : {1.0, 10.0})
      for (const double dt : {1e-2, 1e-3}) {
        Sim a;
        a.model = scenes::straight_snake(0.0, 1);  // one link: no joint to limit dt
        a.model.has_ground = false;
        a.model.terrain.push_back(flat_piece(kind, -2.0, 13.0, 1.0, 0.0));
        a.opt.dt = dt;
        StartParams start;
        start.velocity = Vec3(v0, 0.0, 0.0);
        a.s = initial_state(a.model, start);
        a.init();
        const double x0 = a.cg().x();
        double lift = 0.0, v_min = INFINITY, v_max = 0.0;
        const long steps = std::lround(1.0 / dt);
        for (long k = 0; k < steps; ++k) {
          a.step_once();
          for (int i = 0; i < a.model.n; ++i) {
            const LinkPose P = link_pose(a.s.q, i);
            const double low =
                P.r_G.z() - a.model.body(i).L_GS * std::abs(P.e_z.z()) - a.model.body(i).L_SC;
            lift = std::max(lift, low);
          }
          double vx = 0.0;
          for (int i = 0; i < a.model.n; ++i) vx += a.s.u(6 * i) / a.model.n;
          v_min = std::min(v_min, vx);
          v_max = std::max(v_max, vx);
        }
        const double covered = a.cg().x() - x0;
        std::printf("%s, %g m/s, dt %g: covered %.4f m in 1 s, speed %.4f..%.4f, lift %.2e m\n",
                    name(kind), v0, dt, covered, v_min, v_max, lift);
        EXPECT_NEAR(covered, v0, 0.01 * v0) << name(kind) << " v0 " << v0 << " dt " << dt;
        EXPECT_GT(v_min, 0.99 * v0) << name(kind) << " v0 " << v0 << " dt " << dt;
        EXPECT_LT(v_max, 1.01 * v0) << name(kind) << " v0 " << v0 << " dt " << dt;
        EXPECT_LT(lift, 1e-3) << name(kind) << " v0 " << v0 << " dt " << dt;
      }
}

// The paper's gait and the rolling gait on flat terrain give the plane's CG to 1 cm over 5 s:
// the terrain carries the snake's law and friction point (before, friction_point was ignored on
// terrain: rolling went 0.063 m instead of 0.278 m in 5 s).
TEST(FlatTerrain, GaitsOnFlatTerrainMatchThePlane) {
  for (const bool rolling : {false, true}) {
    Sim plane;
    plane.model.n = 11;
    if (rolling) {
      plane.model.gait.type = GaitParams::Type::Rolling;
      plane.model.gait.A_h = plane.model.gait.A_v = 10.0 * M_PI / 180.0;
      plane.model.gait.delta_h = plane.model.gait.delta_v = 0.0;
      plane.model.gait.phi_v = 0.5 * M_PI;
      plane.model.ground_friction.mu_T = 0.3;
      plane.opt.friction_point = FrictionPoint::ContactPoint;
    }
    plane.s = initial_state(plane.model, StartParams{});
    plane.init();
    const Vec3 c0 = plane.cg();
    plane.run(5.0);
    const Vec3 c_plane = plane.cg();
    for (const Flat kind : {Flat::Heightfield, Flat::Mesh, Flat::BoxTop}) {
      Sim t;
      t.model = plane.model;
      t.model.has_ground = false;
      t.model.terrain.push_back(flat_piece(kind, -3.0, 3.0, 3.0, t.model.ground_friction.max_mu()));
      t.opt = plane.opt;
      t.s = initial_state(t.model, StartParams{});
      t.init();
      t.run(5.0);
      const double diff = (t.cg() - c_plane).norm();
      std::printf(
          "%s on a flat %s: CG moved %.3f m on the plane, terrain differs by %.2e m, "
          "penetration %.2e m\n",
          rolling ? "rolling" : "paper gait", name(kind), (c_plane - c0).norm(), diff, t.max_pen);
      EXPECT_LT(diff, 0.01) << name(kind) << (rolling ? " rolling" : " paper");
    }
    if (rolling) {
      // The friction point acts on terrain: at the sphere centre rolling feels no friction.
      Sim centre;
      centre.model = plane.model;
      centre.model.has_ground = false;
      centre.model.terrain.push_back(flat_piece(Flat::Heightfield, -3.0, 3.0, 3.0, 0.3));
      centre.s = initial_state(centre.model, StartParams{});
      centre.init();
      centre.run(5.0);
      EXPECT_GT((centre.cg() - c_plane).norm(), 0.1);
    }
  }
}

}  // namespace
}  // namespace snake
