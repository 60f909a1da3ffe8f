// FclDetector and BruteForceDetector: mesh contacts against an exact oracle, the two detectors
// against each other, the broad phase's margin guarantee and detect_pairs. (Box contacts:
// tests/geometry_box_contact_test.cpp.)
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

Obstacle make_cylinder(double x, double y, double r) { return scenes::cylinder(x, y, r); }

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
    if (f(m1) <= f(m2))
      hi = m2;
    else
      lo = m1;
  }
  return std::min({f(0.5 * (lo + hi)), f(0.0), f(1.0)}) - kLink.L_SC;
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
    const LinkPose P =
        pose_of(Vec3(0.5 * U(rng), 0.5 * U(rng), 0.1 + 0.3 * (U(rng) + 1)), random_quaternion(rng));
    const double g_ref = hex_gap(P, model.obstacles[0]);
    out.clear();
    det.detect(&P, 10.0, out);
    // Up to 3 contacts (nearest point, end spheres); the pair's gap is the smallest of them.
    ASSERT_GE(out.size(), 1u);
    ASSERT_LE(out.size(), 3u);
    const ContactPoint& c =
        *std::min_element(out.begin(), out.end(),
                          [](const ContactPoint& a, const ContactPoint& b) { return a.g < b.g; });
    if (g_ref > 1e-4) {
      worst = std::max(worst, std::abs(c.g - g_ref));
      ++n;
      EXPECT_LT(std::abs(c.g - g_ref), 1e-6);
      // Normal from obstacle to link, and w_N vs FD of the oracle gap.
      const Vec6 u = random_u(rng);
      const double fd = directional_fd(
          P, u, 1e-7, [&](const LinkPose& Q) { return hex_gap(Q, model.obstacles[0]); });
      const Vec6 w_N = contact_directions(P, c).w_N;  // the engine's (engine/force_directions.hpp)
      const double e = std::abs(w_N.dot(u) - fd) / (w_N.norm() * u.norm());
      worst_w = std::max(worst_w, e);
      EXPECT_LT(e, 1e-4) << "g " << g_ref;
    } else if (g_ref > -0.02) {
      worst_pen = std::max(worst_pen, std::abs(c.g - g_ref));
      ++npen;
      EXPECT_LT(std::abs(c.g - g_ref), 1e-6) << "touching/penetrating";
    }
  }
  std::printf(
      "mesh: max |g - g_oracle| %.2e (%d separated poses), %.2e (%d touching/penetrating), "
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
      EXPECT_EQ(a[k].axis_point, b[k].axis_point);
      EXPECT_EQ(a[k].normal, b[k].normal);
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
    for (ObstacleDetector* det :
         {static_cast<ObstacleDetector*>(&bf), static_cast<ObstacleDetector*>(&fd)}) {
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

// The x sweep (issue 29) finds what all n * nu pairs find, in the same order, bit for bit: every
// (link, obstacle) pair asked alone (detect_pair, no sweep) is the reference. Margins from 0 to
// one that puts every obstacle in every link's window (more than the sweep's 32 on the stack), a
// scene sorted by x and one not, and a link with a non-finite pose.
TEST(GeometryBruteForceDetector, SweepFindsWhatEveryPairFinds) {
  std::mt19937_64 rng(2929);
  int total = 0;
  for (int trial = 0; trial < 120; ++trial) {
    Model model = random_scene(rng, trial % 3 == 0 ? 40 : 12, false);
    if (trial % 4 == 1)
      std::sort(model.obstacles.begin(), model.obstacles.end(),
                [](const Obstacle& a, const Obstacle& b) { return a.center.x() < b.center.x(); });
    std::vector<LinkPose> poses = random_snake(rng, model.n);
    if (trial % 10 == 7) poses[3].r_G.x() = std::nan("");
    const double margins[] = {0.0, 0.05, 0.3, 10.0};
    const double margin = margins[trial % 4];
    BruteForceDetector bf(contact_world(model));
    std::vector<ContactPoint> got, expected;
    bf.detect(poses.data(), margin, got);
    for (int i = 0; i < model.n; ++i)
      for (int j = 0; j < static_cast<int>(model.obstacles.size()); ++j)
        bf.detect_pair(poses[static_cast<std::size_t>(i)], i, j, margin, expected);
    ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].link, expected[k].link) << "trial " << trial;
      EXPECT_EQ(got[k].target, expected[k].target);
      EXPECT_EQ(got[k].feature, expected[k].feature);
      EXPECT_EQ(got[k].g, expected[k].g);
      EXPECT_EQ(got[k].point, expected[k].point);
      EXPECT_EQ(got[k].normal, expected[k].normal);
    }
    total += static_cast<int>(got.size());
  }
  EXPECT_GT(total, 400);
}

TEST(GeometryBruteForceDetector, RejectsMeshes) {
  Model model;
  model.obstacles = {make_mesh(0, 0, 0)};
  EXPECT_THROW(BruteForceDetector{contact_world(model)}, std::invalid_argument);
}

}  // namespace
}  // namespace snake::geometry
