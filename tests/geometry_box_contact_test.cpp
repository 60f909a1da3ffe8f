// Analytic contact of a link capsule with a box (geometry/box_contact.cpp): closed-form cases,
// the end-sphere features, and FCL's box distance and finite differences as oracles.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "engine/force_directions.hpp"
#include "geometry/box_contact.hpp"
#include "tests/geometry_test_util.hpp"
#include "tests/support/scenes.hpp"

namespace snake::geometry {
namespace {

using testing::directional_fd;
using testing::point_velocity_fd;
using testing::pose_of;
using testing::pose_with_axis;
using testing::random_quaternion;
using testing::random_u;

using testing::kLink;

using testing::make_box;

double fcl_box_distance(const LinkPose& P, const BoxShape& B) {
  fcl::Capsuled cap(kLink.L_SC, 2.0 * kLink.L_GS);
  fcl::Boxd box(2.0 * B.half);
  fcl::Transform3d t1 = fcl::Transform3d::Identity(), t2 = fcl::Transform3d::Identity();
  t1.linear() = P.R;
  t1.translation() = P.r_G;
  t2.linear() =
      Eigen::AngleAxisd(std::atan2(B.sin_yaw, B.cos_yaw), Vec3::UnitZ()).toRotationMatrix();
  t2.translation() = B.center;
  fcl::DistanceRequestd req(false, false, 0.0, 0.0, 1e-10, fcl::GST_LIBCCD);
  fcl::DistanceResultd res;
  return fcl::distance(&cap, t1, &box, t2, req, res);
}

// Named cases with gaps known in closed form.
TEST(GeometryBoxContact, SimplePoses) {
  struct Case {
    const char* name;
    Obstacle box;
    Vec3 r_G, axis;
    double g;
    Vec3 normal;
  };
  const double d = 0.03, h = 0.5 * (0.1016 * 2);
  const Case cases[] = {
      {"side face, link parallel", make_box(0, 0, 1, 1, 1, 0), Vec3(0.5 + 0.0795 + d, 0, 0.3),
       Vec3::UnitY(), d, Vec3::UnitX()},
      {"side face, link end-on", make_box(0, 0, 1, 1, 1, 0), Vec3(0.5 + 0.0795 + h + d, 0.1, 0.3),
       Vec3::UnitX(), d, Vec3::UnitX()},
      {"top face", make_box(0, 0, 1, 1, 0.2, 0), Vec3(0.1, 0.1, 0.2 + 0.0795 + d), Vec3::UnitX(), d,
       Vec3::UnitZ()},
      {"vertical edge, yaw 45 deg", make_box(0, 0, 1, 1, 1, M_PI / 4),
       Vec3(std::sqrt(0.5) + 0.0795 + d, 0, 0.4), Vec3::UnitZ(), d, Vec3::UnitX()},
      {"penetrating side face", make_box(0, 0, 1, 1, 1, 0), Vec3(0.5 + 0.0795 - d, 0, 0.3),
       Vec3::UnitY(), -d, Vec3::UnitX()},
      {"yawed side face", make_box(1, 2, 0.4, 2, 1, 0.3),
       Vec3(1, 2, 0.3) + Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Vec3(0.2 + 0.0795 + d, 0.3, 0),
       Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Vec3(0, 1, 0), d,
       Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Vec3(1, 0, 0)},
  };
  for (const Case& k : cases) {
    const LinkPose P = pose_with_axis(k.r_G, k.axis, 0.2);
    const ContactPoint c = box_contact(P, kLink, box_shape(k.box), 0, 0, 0.0);
    EXPECT_NEAR(c.g, k.g, 1e-12) << k.name;
    EXPECT_NEAR((c.normal - k.normal).norm(), 0.0, 1e-9) << k.name;
  }
}

// box_contacts: a link flat on a face gives its two end spheres (feature 0 would duplicate
// one); a link across a vertical edge gives the nearest point (feature 0) and, within the
// margin, the end spheres with their own gaps and normals.
TEST(GeometryBoxContact, EndSpheresAreContactsOfTheirOwn) {
  const double d = 1e-3;
  const Obstacle o = make_box(0, 0, 1, 1, 1, 0);
  std::vector<ContactPoint> out;
  const LinkPose flat = pose_with_axis(Vec3(0.5 + kLink.L_SC + d, 0.1, 0.3), Vec3::UnitY(), 0.2);
  box_contacts(flat, kLink, box_shape(o), 3, 7, 0.2, 0.01, out);
  ASSERT_EQ(out.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const ContactPoint& c = out[k];
    EXPECT_EQ(c.feature, k + 1);
    EXPECT_EQ(c.link, 3);
    EXPECT_EQ(c.target, 7);
    EXPECT_EQ(c.mu, 0.2);
    EXPECT_NEAR(c.g, d, 1e-12);
    EXPECT_NEAR((c.normal - Vec3::UnitX()).norm(), 0.0, 1e-12);
    // The sphere's point on the face side, at the link's end.
    const double y_end = 0.1 + (k == 0 ? -1.0 : 1.0) * kLink.L_GS;
    EXPECT_NEAR((c.point - Vec3(0.5 + d, y_end, 0.3)).norm(), 0.0, 1e-9);
  }
  // Too far for the margin: nothing.
  out.clear();
  box_contacts(flat, kLink, box_shape(o), 0, 0, 0.0, 0.5 * d, out);
  EXPECT_TRUE(out.empty());
  // Across the vertical edge of a box turned by 45 deg.
  const Obstacle o45 = make_box(0, 0, 1, 1, 1, M_PI / 4);
  const LinkPose across =
      pose_with_axis(Vec3(std::sqrt(0.5) + kLink.L_SC + d, 0, 0.4), Vec3::UnitY(), 0.0);
  out.clear();
  box_contacts(across, kLink, box_shape(o45), 0, 0, 0.0, 1.0, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].feature, 0);
  EXPECT_NEAR(out[0].g, d, 1e-12);
  // Golden section finds t* to ~sqrt(eps) (phi is flat to second order there): the normal at
  // the edge turns with it.
  EXPECT_NEAR((out[0].normal - Vec3::UnitX()).norm(), 0.0, 1e-6);
  // The ends face the two faces through the edge (n = (1, +-1) / sqrt 2, n.p = 0.5 on them):
  // gap (x + L_GS) / sqrt 2 - 0.5 - L_SC.
  const double g_end =
      (std::sqrt(0.5) + kLink.L_SC + d + kLink.L_GS) / std::sqrt(2.0) - 0.5 - kLink.L_SC;
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(out[k].feature, k);
    EXPECT_NEAR(out[k].g, g_end, 1e-12);
    EXPECT_GT(out[k].g, out[0].g);
  }
  // Only the nearest point within a small margin.
  out.clear();
  box_contacts(across, kLink, box_shape(o45), 0, 0, 0.0, 2.0 * d, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].feature, 0);
}

// Box gaps vs FCL's GJK at random separated poses; w vs finite differences.
TEST(GeometryBoxContact, MatchesFclAndFiniteDifferences) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst_g = 0.0, worst_w = 0.0;
  int n = 0;
  for (int it = 0; it < 3000; ++it) {
    const Obstacle o =
        make_box(0, 0, 0.3 + 0.2 * U(rng), 0.3 + 0.2 * U(rng), 0.3 + 0.1 * U(rng), M_PI * U(rng));
    const BoxShape B = box_shape(o);
    const LinkPose P =
        pose_of(Vec3(0.6 * U(rng), 0.6 * U(rng), 0.1 + 0.4 * (U(rng) + 1)), random_quaternion(rng));
    const ContactPoint c = box_contact(P, kLink, B, 0, 0, 0.0);
    EXPECT_NEAR(c.g, box_gap(P, kLink, B), 1e-15);
    if (c.g > 1e-4) {
      const double e = std::abs(c.g - fcl_box_distance(P, B));
      worst_g = std::max(worst_g, e);
      ++n;
      EXPECT_LT(e, 1e-6);
    }
    // Deep penetration (axis inside the box, more than the stepper ever allows) is only checked
    // for the gap above: there the deepest point can sit where two faces tie (a kink of phi).
    if (c.g < -0.005) continue;
    // The normal points from the box to the link: the point moved along it leaves the box.
    EXPECT_GT(box_signed_distance(B, c.point + 1e-3 * c.normal, nullptr),
              box_signed_distance(B, c.point, nullptr));
    const Vec6 u = random_u(rng);
    const double fd =
        directional_fd(P, u, 1e-7, [&](const LinkPose& Q) { return box_gap(Q, kLink, B); });
    const double fd1 = point_velocity_fd(P, c.point, c.t1, u, 1e-7);
    const double fd2 = point_velocity_fd(P, c.point, c.t2, u, 1e-7);
    const ForceDirections W = contact_directions(P, c);
    const double s = W.w_N.norm() * u.norm();
    const double e = std::max({std::abs(W.w_N.dot(u) - fd), std::abs(W.w_T1.dot(u) - fd1),
                               std::abs(W.w_T2.dot(u) - fd2)}) /
                     s;
    worst_w = std::max(worst_w, e);
    // 1e-5: the FD stencil may cross an edge of the box (phi is C^1 only across faces).
    EXPECT_LT(e, 1e-5) << "g " << c.g;
  }
  std::printf("box: max |g - g_FCL| %.2e (%d poses), max relative FD error of w %.2e\n", worst_g, n,
              worst_w);
  EXPECT_GT(n, 1000);
}

}  // namespace
}  // namespace snake::geometry
