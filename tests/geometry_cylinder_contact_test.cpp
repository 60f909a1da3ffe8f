// Analytic link-cylinder contact (eqs. (5)-(11), (20)-(21), (25)): gaps against FCL, force
// directions against finite differences, invariance under rigid motions of the world.
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "engine/force_directions.hpp"
#include "geometry/cylinder_contact.hpp"
#include "tests/geometry_test_util.hpp"

namespace snake::geometry {
namespace {

using testing::directional_fd;
using testing::point_velocity_fd;
using testing::pose_of;
using testing::pose_with_axis;
using testing::random_quaternion;
using testing::random_u;

using testing::kLink;

double fcl_distance(const LinkPose& P, const VerticalCylinder& H) {
  fcl::Capsuled cap(kLink.L_SC, 2.0 * kLink.L_GS);
  fcl::Cylinderd cyl(H.L_H, 100.0);  // tall: z in [-50, 50]
  fcl::Transform3d t1 = fcl::Transform3d::Identity(), t2 = fcl::Transform3d::Identity();
  t1.linear() = P.R;
  t1.translation() = P.r_G;
  t2.translation() = Vec3(H.r_H.x(), H.r_H.y(), 0.0);
  fcl::DistanceRequestd req(false, false, 0.0, 0.0, 1e-10, fcl::GST_LIBCCD);
  fcl::DistanceResultd res;
  return fcl::distance(&cap, t1, &cyl, t2, req, res);
}

// >= 1000 random separated poses per feature; g vs FCL's GJK (libccd, tolerance 1e-10).
// Exception: near-vertical links (s < 0.02: the capsule axis within ~1 deg of the cylinder axis)
// are compared only to 1e-5 m, since GJK converges slowly on the nearly parallel flat sides.
// Penetrating poses are not compared (FCL's unsigned distance returns -1 there).
TEST(GeometryCylinderContact, GapMatchesFclDistance) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int count[3] = {0, 0, 0};
  double worst[3] = {0, 0, 0};
  double worst_parallel = 0.0;
  int parallel = 0;
  for (int it = 0; it < 200000 && (count[0] < 1000 || count[1] < 1000 || count[2] < 1000); ++it) {
    const Vec3 r_G(0.0, 0.0, kLink.L_SC + 0.5 * U(rng));
    LinkPose P = pose_of(r_G, random_quaternion(rng));
    if (it % 10 == 0)  // some nearly flat links, as on the ground
      P = pose_with_axis(
          r_G, Vec3(std::cos(7.0 * it), std::sin(7.0 * it), 0.2 * (U(rng) - 0.5)).normalized(),
          U(rng) * 6.0);
    const double ang = 2.0 * M_PI * U(rng);
    const double L_H = 0.02 + 0.28 * U(rng);
    const double rho = L_H + kLink.L_SC + 0.6 * U(rng);
    const VerticalCylinder H{Eigen::Vector2d(rho * std::cos(ang), rho * std::sin(ang)), L_H};
    CylinderFeature f;
    const ContactPoint c = cylinder_contact(P, kLink, H, 0, 0, 0.0, &f);
    if (c.g < 1e-4) continue;
    const double err = std::abs(c.g - fcl_distance(P, H));
    const double s = std::hypot(P.e_z.x(), P.e_z.y());
    if (s < 0.02) {
      worst_parallel = std::max(worst_parallel, err);
      ++parallel;
      EXPECT_LT(err, 1e-5) << "near-vertical, s = " << s;
      continue;
    }
    const int k = static_cast<int>(f);
    ++count[k];
    worst[k] = std::max(worst[k], err);
    EXPECT_LT(err, 1e-6) << "feature " << k << " g " << c.g;
  }
  std::printf(
      "max |g - g_FCL|: cylinder %.2e (%d poses), front sphere %.2e (%d), rear sphere %.2e "
      "(%d), near-vertical %.2e (%d)\n",
      worst[0], count[0], worst[1], count[1], worst[2], count[2], worst_parallel, parallel);
  EXPECT_GE(count[0], 1000);
  EXPECT_GE(count[1] + count[2], 1000);
}

// The contact point lies on the link surface and is g away (horizontally) from the obstacle.
TEST(GeometryCylinderContact, ContactPointAndFrame) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int it = 0; it < 2000; ++it) {
    const LinkPose P =
        pose_of(Vec3(0.3 * U(rng), 0.3 * U(rng), 0.2 + 0.1 * U(rng)), random_quaternion(rng));
    const VerticalCylinder H{Eigen::Vector2d(0.5 * U(rng), 0.5 * U(rng)), 0.1 + 0.05 * U(rng)};
    const ContactPoint c = cylinder_contact(P, kLink, H, 3, 5, 0.4);
    EXPECT_EQ(c.link, 3);
    EXPECT_EQ(c.target, 5);
    EXPECT_EQ(c.mu, 0.4);
    EXPECT_NEAR(c.normal.norm(), 1.0, 1e-14);
    EXPECT_NEAR(c.normal.z(), 0.0, 1e-15);
    EXPECT_NEAR(c.t1.dot(c.normal), 0.0, 1e-14);
    EXPECT_NEAR(c.t1.z(), 0.0, 1e-15);
    EXPECT_NEAR((c.t2 - Vec3::UnitZ()).norm(), 0.0, 1e-14);
    // Distance of the point to the link axis segment = L_SC.
    const Vec3 A = S_R(P, kLink.L_GS), B = S_F(P, kLink.L_GS);
    const double t = std::clamp((c.point - A).dot(B - A) / (B - A).squaredNorm(), 0.0, 1.0);
    EXPECT_NEAR((c.point - (A + t * (B - A))).norm(), kLink.L_SC, 1e-12);
    // Horizontal distance of the point to the obstacle surface = g; along the normal.
    const Eigen::Vector2d h = c.point.head<2>() - H.r_H;
    if (c.g > -H.L_H) {
      EXPECT_NEAR(h.norm() - H.L_H, c.g, 1e-12);
      EXPECT_NEAR((h.normalized() - c.normal.head<2>()).norm(), 0.0, 1e-9);
    }
    EXPECT_NEAR(cylinder_gap(P, kLink, H), c.g, 1e-15);
  }
}

struct FdStats {
  double worst = 0.0;
  const char* what = "";
  int n = 0;
  void add(double an, double fd, double scale, const char* w) {
    const double e = std::abs(an - fd) / scale;
    ++n;
    if (e > worst) {
      worst = e;
      what = w;
    }
  }
};

// Checks the engine's w_N (vs d g / dt), w_T1 and w_T2 (vs d/dt of t . x for the material contact
// point) of the contact at P (engine/force_directions.hpp) along a random u. Errors are relative
// to |w| |u|.
void check_fd(const LinkPose& P, const VerticalCylinder& H, std::mt19937_64& rng, FdStats& st,
              const char* label, double tol) {
  const Vec6 u = random_u(rng);
  const double h = 1e-7;
  CylinderFeature f;
  const ContactPoint c = cylinder_contact(P, kLink, H, 0, 0, 0.0, &f);
  const ForceDirections W = contact_directions(P, c);
  const double fd =
      directional_fd(P, u, h, [&](const LinkPose& Q) { return cylinder_gap(Q, kLink, H); });
  const double sN = W.w_N.norm() * u.norm();
  const double sT1 = W.w_T1.norm() * u.norm(), sT2 = W.w_T2.norm() * u.norm();
  const double eN = std::abs(W.w_N.dot(u) - fd) / sN;
  const double fd1 = point_velocity_fd(P, c.point, c.t1, u, h);
  const double fd2 = point_velocity_fd(P, c.point, c.t2, u, h);
  const double e1 = std::abs(W.w_T1.dot(u) - fd1) / sT1, e2 = std::abs(W.w_T2.dot(u) - fd2) / sT2;
  st.add(W.w_N.dot(u), fd, sN, label);
  st.add(W.w_T1.dot(u), fd1, sT1, label);
  st.add(W.w_T2.dot(u), fd2, sT2, label);
  EXPECT_LT(eN, tol) << label << " w_N feature " << static_cast<int>(f) << " g " << c.g;
  EXPECT_LT(e1, tol) << label << " w_T1";
  EXPECT_LT(e2, tol) << label << " w_T2";
}

TEST(GeometryCylinderContact, ForceDirectionsMatchFiniteDifferences) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  FdStats st;
  const double tol = 1e-6;
  int feat[3] = {0, 0, 0};
  // Generic random states.
  for (int it = 0; it < 3000; ++it) {
    const LinkPose P =
        pose_of(Vec3(0.2 * U(rng), 0.2 * U(rng), 0.1 + 0.05 * U(rng)), random_quaternion(rng));
    const VerticalCylinder H{Eigen::Vector2d(0.6 * U(rng), 0.6 * U(rng)), 0.15 + 0.1 * U(rng)};
    CylinderFeature f;
    cylinder_contact(P, kLink, H, 0, 0, 0.0, &f);
    ++feat[static_cast<int>(f)];
    check_fd(P, H, rng, st, "generic", tol);
  }
  EXPECT_GT(feat[0], 300);
  EXPECT_GT(feat[1], 300);
  EXPECT_GT(feat[2], 300);
  // Both sides of the cylinder/sphere switch: the foot of H at lambda = +/- L_GS (1 +/- 1e-4).
  for (int it = 0; it < 1000; ++it) {
    const Vec3 e = Vec3(U(rng), U(rng), 0.5 * U(rng)).normalized();
    const LinkPose P = pose_with_axis(Vec3(U(rng), U(rng), 0.1), e, 3.0 * U(rng));
    const Vec3 n = Vec3::UnitZ().cross(e).normalized();
    const double lam = (it % 2 ? 1.0 : -1.0) * kLink.L_GS * (1.0 + (it % 4 < 2 ? 1e-4 : -1e-4));
    const double L_H = 0.1;
    const Vec3 foot = P.r_G + lam * e;
    const double side = (it % 3 ? 1.0 : -1.0) * (L_H + kLink.L_SC + 0.05 * (1.0 + U(rng)));
    const VerticalCylinder H{(foot - side * n).head<2>(), L_H};
    check_fd(P, H, rng, st, "switch", tol);
  }
  // Near-vertical links, s = 1e-3, interior and sphere branches.
  for (int it = 0; it < 1000; ++it) {
    const double tilt = 1e-3, az = M_PI * U(rng);
    const Vec3 e(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az),
                 (it % 2 ? 1.0 : -1.0) * std::cos(tilt));
    const LinkPose P = pose_with_axis(Vec3(U(rng), U(rng), 0.3), e, 3.0 * U(rng));
    const Vec3 n = Vec3::UnitZ().cross(e).normalized();
    const Vec3 m = n.cross(Vec3::UnitZ());
    // Foot at a = (0.5 or 2) L_GS s along m: interior or beyond an end.
    const double a = (it % 4 < 2 ? 0.5 : 2.0) * kLink.L_GS * std::sin(tilt) * (U(rng) > 0 ? 1 : -1);
    const VerticalCylinder H{(P.r_G - 0.3 * n - a * m).head<2>(), 0.1};
    // Keep the stencil from crossing the vertical: small rotation rates.
    Vec6 u = random_u(rng);
    u.tail<3>() *= 1e-2;
    const double h = 1e-7;
    const ContactPoint c = cylinder_contact(P, kLink, H, 0, 0, 0.0);
    const ForceDirections W = contact_directions(P, c);
    const double fd =
        directional_fd(P, u, h, [&](const LinkPose& Q) { return cylinder_gap(Q, kLink, H); });
    const double s = W.w_N.norm() * u.norm();
    st.add(W.w_N.dot(u), fd, s, "near-vertical");
    EXPECT_LT(std::abs(W.w_N.dot(u) - fd) / s, tol) << "near-vertical";
  }
  // Axis crossing: d_ij = +/- 1e-4 m (deep penetration, interior branch).
  for (int it = 0; it < 1000; ++it) {
    const Vec3 e = Vec3(U(rng), U(rng), 0.5 * U(rng)).normalized();
    const LinkPose P = pose_with_axis(Vec3(U(rng), U(rng), 0.1), e, 3.0 * U(rng));
    const Vec3 n = Vec3::UnitZ().cross(e).normalized();
    const double d = (it % 2 ? 1.0 : -1.0) * 1e-4;
    const VerticalCylinder H{(P.r_G + 0.5 * kLink.L_GS * U(rng) * e - d * n).head<2>(), 0.1};
    check_fd(P, H, rng, st, "axis-crossing", 1e-5);
  }
  std::printf("max relative error of w vs FD over %d checks: %.2e (%s)\n", st.n, st.worst, st.what);
}

// The literal eqs. (20)-(21) against the implementation's simplified c_ij = (a / s) n_ij.
TEST(GeometryCylinderContact, LiteralEquation21Agrees) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst = 0.0;
  int n = 0;
  for (int it = 0; it < 5000; ++it) {
    const LinkPose P = pose_of(Vec3(0.2 * U(rng), 0.2 * U(rng), 0.1), random_quaternion(rng));
    const VerticalCylinder H{Eigen::Vector2d(0.4 * U(rng), 0.4 * U(rng)), 0.1};
    CylinderFeature f;
    const ContactPoint c = cylinder_contact(P, kLink, H, 0, 0, 0.0, &f);
    if (f != CylinderFeature::Cylinder) continue;
    const Vec3 ez = Vec3::UnitZ(), e = P.e_z;
    const double s = ez.cross(e).norm();
    const Vec3 nij = ez.cross(e) / s;  // (5)
    const Vec3 r = P.r_G - Vec3(H.r_H.x(), H.r_H.y(), 0.0);
    const double d = r.dot(nij);  // (6)
    const Eigen::Matrix3d Axy = Eigen::Vector3d(1, 1, 0).asDiagonal();
    const Eigen::RowVector3d cT =
        r.transpose() / s * (nij * e.transpose() * Axy / s - skew(ez));  // (21)
    Vec6 w;
    w.head<3>() = nij;
    w.tail<3>() = (cT * P.R * skew(Vec3::UnitZ())).transpose();  // (20)
    w *= d >= 0 ? 1.0 : -1.0;
    worst = std::max(worst, (w - contact_directions(P, c).w_N).norm());
    ++n;
  }
  std::printf("max |w_literal(20),(21) - w_N| over %d states: %.2e\n", n, worst);
  EXPECT_GT(n, 500);
  EXPECT_LT(worst, 1e-12);
}

// Degenerate inputs give finite, deterministic results with the documented choices.
TEST(GeometryCylinderContact, DegenerateCases) {
  const VerticalCylinder H{Eigen::Vector2d(0.5, 0.0), 0.1};
  // Exactly vertical link pointing up: the lower (rear) sphere; normal -x (from H towards link).
  {
    const LinkPose P = pose_with_axis(Vec3(0.0, 0.0, 0.5), Vec3::UnitZ(), 0.3);
    CylinderFeature f;
    const ContactPoint c = cylinder_contact(P, kLink, H, 0, 0, 0.0, &f);
    EXPECT_EQ(f, CylinderFeature::SphereRear);
    EXPECT_NEAR(c.g, 0.5 - 0.1 - kLink.L_SC, 1e-15);
    EXPECT_NEAR((c.normal - Vec3(-1, 0, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(c.point.z(), 0.5 - kLink.L_GS, 1e-15);
    // Pure translation and spin about e_z: the gap is smooth; w_N matches the FD there.
    std::mt19937_64 rng(3);
    for (int k = 0; k < 20; ++k) {
      Vec6 u = random_u(rng);
      u(3) = u(4) = 0.0;
      const double fd =
          directional_fd(P, u, 1e-7, [&](const LinkPose& Q) { return cylinder_gap(Q, kLink, H); });
      EXPECT_NEAR(contact_directions(P, c).w_N.dot(u), fd, 1e-7);
    }
  }
  // Vertical, pointing down: the front sphere is the lower one.
  {
    const LinkPose P = pose_with_axis(Vec3(0.0, 0.0, 0.5), -Vec3::UnitZ(), 0.0);
    CylinderFeature f;
    cylinder_contact(P, kLink, H, 0, 0, 0.0, &f);
    EXPECT_EQ(f, CylinderFeature::SphereFront);
  }
  // Obstacle axis exactly on the link's projected axis: d = 0, normal +n_ij.
  {
    const LinkPose P = pose_with_axis(Vec3(0.5, 0.0, 0.1), Vec3::UnitX(), 0.0);
    const ContactPoint c = cylinder_contact(P, kLink, H, 0, 0, 0.0);
    EXPECT_NEAR(c.g, -(0.1 + kLink.L_SC), 1e-15);
    EXPECT_NEAR((c.normal - Vec3::UnitZ().cross(Vec3::UnitX())).norm(), 0.0, 1e-15);
    EXPECT_TRUE(contact_directions(P, c).w_N.allFinite());
  }
  // Sphere centre right above H (r_HS = 0), vertical link: normal e_x^I.
  {
    const LinkPose P = pose_with_axis(Vec3(0.5, 0.0, 0.5), Vec3::UnitZ(), 0.0);
    const ContactPoint c = cylinder_contact(P, kLink, H, 0, 0, 0.0);
    EXPECT_NEAR((c.normal - Vec3::UnitX()).norm(), 0.0, 1e-15);
    const ForceDirections W = contact_directions(P, c);
    EXPECT_TRUE(W.w_N.allFinite() && W.w_T1.allFinite() && W.w_T2.allFinite());
  }
}

// Rotating the world about e_z^I and translating it in xy leaves g, the body-frame parts of w and
// the branch unchanged and rotates the world-frame parts.
TEST(GeometryCylinderContact, InvariantUnderWorldRotationAndTranslation) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst_g = 0.0, worst_w = 0.0;
  for (int it = 0; it < 2000; ++it) {
    const LinkPose P =
        pose_of(Vec3(0.3 * U(rng), 0.3 * U(rng), 0.1 + 0.05 * U(rng)), random_quaternion(rng));
    const VerticalCylinder H{Eigen::Vector2d(0.5 * U(rng), 0.5 * U(rng)), 0.1 + 0.05 * U(rng)};
    const Mat3 Rz = Eigen::AngleAxisd(M_PI * U(rng), Vec3::UnitZ()).toRotationMatrix();
    const Vec3 t(5.0 * U(rng), 5.0 * U(rng), 0.0);
    const LinkPose P2 = pose_of(Rz * P.r_G + t, euler_parameters(Rz * P.R));
    const VerticalCylinder H2{(Rz * Vec3(H.r_H.x(), H.r_H.y(), 0.0) + t).head<2>(), H.L_H};
    CylinderFeature f1, f2;
    const ContactPoint c1 = cylinder_contact(P, kLink, H, 0, 0, 0.0, &f1);
    const ContactPoint c2 = cylinder_contact(P2, kLink, H2, 0, 0, 0.0, &f2);
    EXPECT_EQ(f1, f2);
    worst_g = std::max(worst_g, std::abs(c1.g - c2.g));
    Vec6 w1 = contact_directions(P, c1).w_N;
    w1.head<3>() = Rz * w1.head<3>();
    worst_w = std::max(worst_w, (w1 - contact_directions(P2, c2).w_N).norm());
    EXPECT_NEAR((Rz * c1.point + t - c2.point).norm(), 0.0, 1e-12);
  }
  std::printf("invariance: max |dg| %.2e, max |dw_N| %.2e\n", worst_g, worst_w);
  EXPECT_LT(worst_g, 1e-12);
  EXPECT_LT(worst_w, 1e-9);
}

}  // namespace
}  // namespace snake::geometry
