// Box and mesh contacts, FclDetector against BruteForceDetector and independent oracles, and the
// broad phase's margin guarantee.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "engine/contact.hpp"
#include "geometry/box_contact.hpp"
#include "geometry/brute_force_detector.hpp"
#include "geometry/cylinder_contact.hpp"
#include "geometry/fcl_detector.hpp"
#include "tests/geometry_test_util.hpp"

namespace snake::geometry {
namespace {

using testing::directional_fd;
using testing::point_velocity_fd;
using testing::pose_of;
using testing::pose_with_axis;
using testing::random_quaternion;
using testing::random_u;

const LinkShape kLink{0.1016, 0.0795};

Obstacle make_box(double x, double y, double sx, double sy, double sz, double yaw) {
  Obstacle o;
  o.shape = Obstacle::Shape::Box;
  o.center = Eigen::Vector2d(x, y);
  o.size = Vec3(sx, sy, sz);
  o.yaw = yaw;
  return o;
}

Obstacle make_cylinder(double x, double y, double r) {
  Obstacle o;
  o.shape = Obstacle::Shape::Cylinder;
  o.center = Eigen::Vector2d(x, y);
  o.radius = r;
  return o;
}

// The hexagonal prism of assets/meshes/hex_prism.obj: circumradius 0.15, z in [-0.2, 0.4].
constexpr double kHexR = 0.15, kHexZ0 = -0.2, kHexZ1 = 0.4;

Obstacle make_mesh(double x, double y, double yaw) {
  Obstacle o;
  o.shape = Obstacle::Shape::Mesh;
  o.center = Eigen::Vector2d(x, y);
  o.yaw = yaw;
  o.mesh = SNAKESIM_ASSETS "/meshes/hex_prism.obj";
  EXPECT_TRUE(testing::read_obj(o.mesh, o.mesh_vertices, o.mesh_triangles));
  return o;
}

// Oracle: exact signed distance of a point (obstacle frame) to the hexagonal prism.
double hex_sd(const Vec3& x) {
  // 2D: regular hexagon with vertices at angles k 60 deg; edge k has outward normal at 30 + 60 k.
  const double apothem = kHexR * std::cos(M_PI / 6.0);
  double plane = -1e300;
  for (int k = 0; k < 6; ++k) {
    const double a = M_PI / 6.0 + k * M_PI / 3.0;
    plane = std::max(plane, x.x() * std::cos(a) + x.y() * std::sin(a) - apothem);
  }
  double d2;  // 2D signed distance to the hexagon
  if (plane <= 0.0) {
    d2 = plane;
  } else {
    d2 = 1e300;
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector2d A(kHexR * std::cos(k * M_PI / 3), kHexR * std::sin(k * M_PI / 3));
      const Eigen::Vector2d B(kHexR * std::cos((k + 1) * M_PI / 3),
                              kHexR * std::sin((k + 1) * M_PI / 3));
      const Eigen::Vector2d p = x.head<2>();
      const double t = std::clamp((p - A).dot(B - A) / (B - A).squaredNorm(), 0.0, 1.0);
      d2 = std::min(d2, (p - A - t * (B - A)).norm());
    }
  }
  const double dz = std::max(kHexZ0 - x.z(), x.z() - kHexZ1);
  if (d2 > 0.0 || dz > 0.0) return std::hypot(std::max(d2, 0.0), std::max(dz, 0.0));
  return std::max(d2, dz);
}

// Oracle gap link-prism: dense sampling then golden section of the convex sd along the axis.
double hex_gap(const LinkPose& P, const Obstacle& o) {
  const Mat3 Rz = Eigen::AngleAxisd(o.yaw, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 c(o.center.x(), o.center.y(), 0.0);
  const Vec3 A = S_R(P, kLink.L_GS), B = S_F(P, kLink.L_GS);
  auto f = [&](double t) { return hex_sd(Rz.transpose() * (A + t * (B - A) - c)); };
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 200; ++k) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (f(m1) <= f(m2)) hi = m2; else lo = m1;
  }
  return std::min({f(0.5 * (lo + hi)), f(0.0), f(1.0)}) - kLink.L_SC;
}

double fcl_box_distance(const LinkPose& P, const BoxShape& B) {
  fcl::Capsuled cap(kLink.L_SC, 2.0 * kLink.L_GS);
  fcl::Boxd box(2.0 * B.half);
  fcl::Transform3d t1 = fcl::Transform3d::Identity(), t2 = fcl::Transform3d::Identity();
  t1.linear() = P.R;
  t1.translation() = P.r_G;
  t2.linear() = Eigen::AngleAxisd(std::atan2(B.sin_yaw, B.cos_yaw), Vec3::UnitZ()).toRotationMatrix();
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
      {"side face, link end-on", make_box(0, 0, 1, 1, 1, 0),
       Vec3(0.5 + 0.0795 + h + d, 0.1, 0.3), Vec3::UnitX(), d, Vec3::UnitX()},
      {"top face", make_box(0, 0, 1, 1, 0.2, 0), Vec3(0.1, 0.1, 0.2 + 0.0795 + d), Vec3::UnitX(),
       d, Vec3::UnitZ()},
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
  const double g_end = (std::sqrt(0.5) + kLink.L_SC + d + kLink.L_GS) / std::sqrt(2.0) - 0.5 -
                       kLink.L_SC;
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
    const Obstacle o = make_box(0, 0, 0.3 + 0.2 * U(rng), 0.3 + 0.2 * U(rng), 0.3 + 0.1 * U(rng),
                                M_PI * U(rng));
    const BoxShape B = box_shape(o);
    const LinkPose P = pose_of(Vec3(0.6 * U(rng), 0.6 * U(rng), 0.1 + 0.4 * (U(rng) + 1)),
                               random_quaternion(rng));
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
    const double s = c.w_N.norm() * u.norm();
    const double e = std::max({std::abs(c.w_N.dot(u) - fd), std::abs(c.w_T1.dot(u) - fd1),
                               std::abs(c.w_T2.dot(u) - fd2)}) / s;
    worst_w = std::max(worst_w, e);
    // 1e-5: the FD stencil may cross an edge of the box (phi is C^1 only across faces).
    EXPECT_LT(e, 1e-5) << "g " << c.g;
  }
  std::printf("box: max |g - g_FCL| %.2e (%d poses), max relative FD error of w %.2e\n", worst_g,
              n, worst_w);
  EXPECT_GT(n, 1000);
}

// FclDetector's convex mesh (hex prism asset) against the exact prism oracle.
TEST(GeometryFclDetector, MeshGapMatchesOracle) {
  Model model;
  model.n = 1;
  model.obstacles = {make_mesh(0.0, 0.0, 0.4)};
  FclDetector det(contact_world(model));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst = 0.0, worst_pen = 0.0, worst_w = 0.0;
  int n = 0, npen = 0;
  std::vector<ContactPoint> out;
  out.reserve(16);
  for (int it = 0; it < 3000; ++it) {
    const LinkPose P = pose_of(Vec3(0.5 * U(rng), 0.5 * U(rng), 0.1 + 0.3 * (U(rng) + 1)),
                               random_quaternion(rng));
    const double g_ref = hex_gap(P, model.obstacles[0]);
    out.clear();
    det.detect(&P, 10.0, out);
    // Up to 3 contacts (nearest point, end spheres); the pair's gap is the smallest of them.
    ASSERT_GE(out.size(), 1u);
    ASSERT_LE(out.size(), 3u);
    const ContactPoint& c = *std::min_element(
        out.begin(), out.end(), [](const ContactPoint& a, const ContactPoint& b) { return a.g < b.g; });
    if (g_ref > 1e-4) {
      worst = std::max(worst, std::abs(c.g - g_ref));
      ++n;
      EXPECT_LT(std::abs(c.g - g_ref), 1e-6);
      // Normal from obstacle to link, and w_N vs FD of the oracle gap.
      const Vec6 u = random_u(rng);
      const double fd = directional_fd(P, u, 1e-7, [&](const LinkPose& Q) {
        return hex_gap(Q, model.obstacles[0]);
      });
      const double e = std::abs(c.w_N.dot(u) - fd) / (c.w_N.norm() * u.norm());
      worst_w = std::max(worst_w, e);
      EXPECT_LT(e, 1e-4) << "g " << g_ref;
    } else if (g_ref > -0.02) {
      worst_pen = std::max(worst_pen, std::abs(c.g - g_ref));
      ++npen;
      EXPECT_LT(std::abs(c.g - g_ref), 1e-6) << "touching/penetrating";
    }
  }
  std::printf("mesh: max |g - g_oracle| %.2e (%d separated poses), %.2e (%d touching/penetrating), "
              "max relative error of w_N vs oracle FD %.2e, fallbacks %ld\n",
              worst, n, worst_pen, npen, worst_w, det.fallback_count());
  EXPECT_GT(n, 1000);
}

// Touching and slightly penetrating a mesh face: signed fallback, normal from the obstacle.
TEST(GeometryFclDetector, MeshTouchingAndPenetrating) {
  Model model;
  model.n = 1;
  model.obstacles = {make_mesh(0.0, 0.0, 0.0)};
  FclDetector det(contact_world(model));
  const double apothem = kHexR * std::cos(M_PI / 6.0);
  const Vec3 face_n(std::cos(M_PI / 6), std::sin(M_PI / 6), 0.0);
  for (const double d : {1e-3, 1e-7, 0.0, -1e-4, -5e-3}) {
    const Vec3 r = (apothem + kLink.L_SC + d) * face_n + Vec3(0, 0, 0.1);
    const LinkPose P = pose_with_axis(r, Vec3::UnitZ().cross(face_n), 0.0);
    std::vector<ContactPoint> out;
    det.detect(&P, 0.1, out);
    // The link lies parallel to the face (0.15 m wide), its axis (0.2032 m) centred on it: the
    // middle of the axis is nearest (feature 0), the end spheres beyond the face's vertical
    // edges are farther but within the margin (features 1, 2).
    ASSERT_EQ(out.size(), 3u) << d;
    EXPECT_EQ(out[0].feature, 0) << d;
    EXPECT_NEAR(out[0].g, d, 1e-6) << d;
    EXPECT_NEAR((out[0].normal - face_n).norm(), 0.0, 1e-3) << d;
    for (int k = 1; k < 3; ++k) {
      EXPECT_EQ(out[k].feature, k) << d;
      EXPECT_GT(out[k].g, d + 1e-3) << d;
    }
  }
}

Model random_scene(std::mt19937_64& rng, int nu, bool meshes) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Model m;
  for (int j = 0; j < nu; ++j) {
    const int kind = meshes ? j % 3 : j % 2;
    const double x = 2.0 * U(rng), y = 2.0 * U(rng);
    if (kind == 0)
      m.obstacles.push_back(make_cylinder(x, y, 0.05 + 0.1 * (U(rng) + 1)));
    else if (kind == 1)
      m.obstacles.push_back(make_box(x, y, 0.2 + 0.1 * U(rng), 0.3 + 0.1 * U(rng),
                                     0.3 + 0.1 * U(rng), M_PI * U(rng)));
    else
      m.obstacles.push_back(make_mesh(x, y, M_PI * U(rng)));
    m.obstacles.back().friction = 0.1 * j;
  }
  return m;
}

std::vector<LinkPose> random_snake(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<LinkPose> poses;
  for (int i = 0; i < n; ++i)
    poses.push_back(pose_of(Vec3(2.0 * U(rng), 2.0 * U(rng), 0.08 + 0.1 * (U(rng) + 1)),
                            random_quaternion(rng)));
  return poses;
}

// On cylinders and boxes both detectors return the same contacts, in the same order.
TEST(GeometryFclDetector, AgreesWithBruteForce) {
  std::mt19937_64 rng(31);
  int total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Model model = random_scene(rng, 30, false);
    const std::vector<LinkPose> poses = random_snake(rng, model.n);
    BruteForceDetector bf(contact_world(model));
    FclDetector fd(contact_world(model));
    std::vector<ContactPoint> a, b;
    bf.detect(poses.data(), 0.05, a);
    fd.detect(poses.data(), 0.05, b);
    ASSERT_EQ(a.size(), b.size()) << "trial " << trial;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].link, b[k].link);
      EXPECT_EQ(a[k].target, b[k].target);
      EXPECT_EQ(a[k].feature, b[k].feature);
      EXPECT_EQ(a[k].g, b[k].g);
      EXPECT_EQ(a[k].w_N, b[k].w_N);
      EXPECT_EQ(a[k].mu, b[k].mu);
      EXPECT_LE(a[k].g, 0.05);
    }
    total += static_cast<int>(a.size());
  }
  std::printf("detectors agreed on %d contacts\n", total);
  EXPECT_GT(total, 200);
}

// No pair with g <= margin is missed by the broad phase (cylinders, boxes and meshes).
TEST(GeometryFclDetector, NoPairWithinMarginIsMissed) {
  std::mt19937_64 rng(4242);
  int within = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Model model = random_scene(rng, 40, true);
    const std::vector<LinkPose> poses = random_snake(rng, model.n);
    const double margin = trial % 2 ? 0.02 : 0.2;
    FclDetector det(contact_world(model));
    std::vector<ContactPoint> out;
    det.detect(poses.data(), margin, out);
    for (int i = 0; i < model.n; ++i)
      for (int j = 0; j < static_cast<int>(model.obstacles.size()); ++j) {
        const Obstacle& o = model.obstacles[j];
        double g;
        if (o.shape == Obstacle::Shape::Cylinder)
          g = cylinder_gap(poses[i], kLink, VerticalCylinder{o.center, o.radius});
        else if (o.shape == Obstacle::Shape::Box)
          g = box_gap(poses[i], kLink, box_shape(o));
        else
          g = hex_gap(poses[i], o);
        if (g > margin - 1e-6) continue;  // the mesh oracle and GJK agree to ~1e-8
        ++within;
        const bool found = std::any_of(out.begin(), out.end(), [&](const ContactPoint& c) {
          return c.link == i && c.target == j;
        });
        EXPECT_TRUE(found) << "trial " << trial << " link " << i << " obstacle " << j << " g " << g;
      }
  }
  std::printf("pairs within the margin: %d, all found\n", within);
  EXPECT_GT(within, 300);
}

// detect_pairs re-evaluates exactly the pairs it is given: for every other candidate pair of a
// detect() call (both detectors), it returns that pair's contacts as detect() does, and
// nothing of the pairs left out.
TEST(GeometryDetector, DetectPairsEvaluatesOnlyTheGivenPairs) {
  std::mt19937_64 rng(77);
  int kept = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Model model = random_scene(rng, 30, false);
    const std::vector<LinkPose> poses = random_snake(rng, model.n);
    BruteForceDetector bf(contact_world(model));
    FclDetector fd(contact_world(model));
    for (ObstacleDetector* det : {static_cast<ObstacleDetector*>(&bf),
                                  static_cast<ObstacleDetector*>(&fd)}) {
      std::vector<ContactPoint> all, pairs, expected, got;
      det->detect(poses.data(), 0.05, all);
      // Every other (link, target) pair, in detect()'s order.
      int pair_index = -1;
      for (std::size_t k = 0; k < all.size(); ++k) {
        const bool new_pair =
            k == 0 || all[k].link != all[k - 1].link || all[k].target != all[k - 1].target;
        if (new_pair) ++pair_index;
        if (pair_index % 2 != 0) continue;
        if (new_pair) pairs.push_back(all[k]);
        expected.push_back(all[k]);
      }
      det->detect_pairs(poses.data(), pairs.data(), static_cast<int>(pairs.size()), 0.05, got);
      ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
      for (std::size_t k = 0; k < got.size(); ++k) {
        EXPECT_EQ(got[k].link, expected[k].link);
        EXPECT_EQ(got[k].target, expected[k].target);
        EXPECT_EQ(got[k].feature, expected[k].feature);
        EXPECT_EQ(got[k].g, expected[k].g);
      }
      kept += static_cast<int>(got.size());
    }
  }
  EXPECT_GT(kept, 50);
}

TEST(GeometryBruteForceDetector, RejectsMeshes) {
  Model model;
  model.obstacles = {make_mesh(0, 0, 0)};
  EXPECT_THROW(BruteForceDetector{contact_world(model)}, std::invalid_argument);
}

}  // namespace
}  // namespace snake::geometry
