// The terrain narrow phase's shortcuts (issue 29; geometry/terrain_contact.hpp, FclDetector's
// TriangleCache and LastCall records in geometry/fcl_detector.cpp): the cull's lower bound never
// exceeds a feature's distance, and the culled, cached and recorded path gives exactly (bit for
// bit) the contacts of every triangle of the piece through terrain_contacts without a cull, along
// a path of small and large moves that crosses cell borders, climbs a steep heightfield wall and
// leans on a box's vertical side, at the detection margin and at the step end's margin 0.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "geometry/fcl_detector.hpp"
#include "geometry/terrain_contact.hpp"
#include "geometry/terrain_mesh.hpp"
#include "tests/geometry_test_util.hpp"

namespace snake::geometry {
namespace {

using namespace snake::geometry::testing;

const LinkShape kShape{0.1016, 0.0795};

// The smallest distance of the features of axis [A, B] against triangle abc: the end spheres'
// nearest points and the axis' nearest points to the edges (what the exact features compute).
double feature_distance(const Vec3& A, const Vec3& B, const Vec3& a, const Vec3& b, const Vec3& c) {
  double d = std::min((A - closest_point_on_triangle(A, a, b, c)).norm(),
                      (B - closest_point_on_triangle(B, a, b, c)).norm());
  const Vec3* corners[3] = {&a, &b, &c};
  for (int k = 0; k < 3; ++k) {
    const Vec3 &e0 = *corners[k], &e1 = *corners[(k + 1) % 3];
    double s, u;
    closest_segment_segment(A, B, e0, e1, s, u);
    d = std::min(d, (A + s * (B - A) - (e0 + u * (e1 - e0))).norm());
  }
  return d;
}

TEST(TerrainCull, BoundNeverExceedsAFeatureDistance) {
  // Random triangles (flat, steep, vertical, slivers) against random axes near and far.
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int positive = 0, tight = 0;
  for (int k = 0; k < 20000; ++k) {
    std::vector<Vec3> v(3);
    const double scale = k % 3 == 0 ? 0.02 : 0.1;
    for (Vec3& x : v) x = scale * Vec3(U(rng), U(rng), U(rng));
    if (k % 5 == 0) v[2] = v[0] + 1e-6 * (v[1] - v[0]) + Vec3(0.0, 0.0, scale);        // vertical
    if (k % 7 == 0) v[2] = 0.5 * (v[0] + v[1]) + 1e-9 * Vec3(U(rng), U(rng), U(rng));  // sliver
    const std::vector<Eigen::Vector3i> tri{Eigen::Vector3i(0, 1, 2)};
    const TriangleBound tb = triangle_bounds(v, tri)[0];
    const Vec3 A = 0.2 * Vec3(U(rng), U(rng), U(rng)), B = A + 0.2 * Vec3(U(rng), U(rng), U(rng));
    const double bound = segment_triangle_bound(A, B - A, v[0], v[1], v[2], tb);
    const double d = feature_distance(A, B, v[0], v[1], v[2]);
    ASSERT_LE(bound, d + 1e-12) << "case " << k;
    positive += bound > 0.0;
    tight += bound > 0.5 * d;
  }
  std::printf("cull bound: positive %d, within 2x %d of 20000\n", positive, tight);
  EXPECT_GT(positive, 19000);  // the bound culls: positive for most pairs apart
  EXPECT_GT(tight, 18000);     // and within a factor of 2 of the distance for half of them
}

// A heightfield of 2 cm cells: random bumps of +-1.5 cm, and a wall 6 cm high across x = 0.3 m
// (one cell wide: steep triangles); and a box step 6 cm high beside it (vertical sides).
std::vector<TerrainPiece> rough_terrain() {
  std::vector<TerrainPiece> terrain(2);
  TerrainPiece& hf = terrain[0];
  hf.type = TerrainPiece::Type::Heightfield;
  hf.origin = Eigen::Vector2d(-0.6, -0.4);
  hf.cell = 0.02;
  hf.cols = 71;
  hf.rows = 41;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.015, 0.015);
  for (int r = 0; r < hf.rows; ++r)
    for (int c = 0; c < hf.cols; ++c) {
      const double x = hf.origin.x() + c * hf.cell;
      hf.heights.push_back(x > 0.3 ? 0.06 : (c % 4 == 0 || r % 3 == 0) ? 0.0 : U(rng));
    }
  triangulate_heightfield(hf);
  TerrainPiece& box = terrain[1];
  box.type = TerrainPiece::Type::Box;
  box.center = Eigen::Vector2d(0.0, 0.55);
  box.size = Vec3(0.4, 0.2, 0.06);
  box.yaw = 0.3;
  triangulate_box(box);
  return terrain;
}

TEST(TerrainCull, CulledCachedAndRecordedContactsEqualEveryTriangle) {
  const std::vector<TerrainPiece> terrain = rough_terrain();
  ContactWorld world;
  world.links.assign(2, kShape);
  world.terrain = terrain;
  world.has_ground = true;
  FclDetector detector(world);

  // The full path: every triangle of each piece, no cull (a surface without bounds).
  std::vector<std::vector<std::uint8_t>> flat;
  std::vector<TriangleSurface> full;
  std::vector<std::vector<int>> all;
  for (const TerrainPiece& p : terrain) {
    flat.push_back(flat_edges(p.vertices, p.triangles));
    full.push_back(TriangleSurface{p.vertices.data(), p.triangles.data(),
                                   static_cast<int>(p.triangles.size()), flat.back().data()});
    all.emplace_back();
    for (int t = 0; t < static_cast<int>(p.triangles.size()); ++t) all.back().push_back(t);
  }
  const Vec3 n_g = Vec3::UnitZ();
  TerrainScratch scratch;
  auto full_contacts = [&](const std::vector<LinkPose>& P, double margin,
                           std::vector<ContactPoint>& out) {
    int near = 0;
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 2; ++k)
        near += terrain_contacts(P[static_cast<std::size_t>(i)], kShape, full[k], all[k].data(),
                                 static_cast<int>(all[k].size()), i, terrain_target(k),
                                 terrain[k].friction, margin, scratch, out, &n_g);
    return near;
  };
  auto check = [&](const std::vector<ContactPoint>& a, const std::vector<ContactPoint>& b,
                   const char* what, int s) {
    ASSERT_EQ(a.size(), b.size()) << what << ", step " << s;
    for (std::size_t k = 0; k < a.size(); ++k)
      ASSERT_TRUE(same_contact_bytes(a[k], b[k])) << what << ", step " << s << ", contact " << k;
  };

  std::vector<ContactPoint> a, b;
  int compared = 0, with_contacts = 0, recheck_contacts = 0, steep = 0, on_box = 0;
  double x = -0.5;
  for (int s = 0; s < 400; ++s) {
    // Steps of 0.3 mm (across many cell borders), every 50th a jump of 5 cm; the second link
    // leans on the box's side for a while.
    x += s % 50 == 49 ? 0.05 : 0.0003;
    std::vector<LinkPose> P;
    for (int i = 0; i < 2; ++i) {
      const double xi = x + 0.25 * i, y = 0.05 * std::sin(0.03 * s + i);
      const double h = xi > 0.32 ? 0.06 : xi > 0.28 ? 0.06 * (xi - 0.28) / 0.04 : 0.0;
      const double z = kShape.L_SC + h + 0.004 * std::sin(0.07 * s + 2.0 * i) - 0.0005;
      P.push_back(
          lying_pose(Vec3(xi, y, z), 0.4 * std::sin(0.01 * s + i), 0.3 * std::sin(0.02 * s)));
    }
    if (s >= 200 && s < 260) {  // along the box's long side, leaning on it, sliding into it
      const double off = 0.1 + kShape.L_SC + 0.003 - 0.0001 * (s - 200);
      P[1] =
          lying_pose(Vec3(std::sin(0.3) * off, 0.55 - std::cos(0.3) * off, 0.04 + 0.0005 * (s % 7)),
                     0.3 + 0.002 * (s % 5), 0.1);
    }
    const double margin = 0.005;
    a.clear();
    b.clear();
    detector.detect(P.data(), 0.05, margin, a);
    const int near = full_contacts(P, margin, b);
    check(a, b, "detect", s);
    ASSERT_EQ(detector.last_terrain_triangle_count(), near) << "step " << s;
    with_contacts += !a.empty();
    for (const ContactPoint& c : a) {
      steep += std::abs(c.normal.z()) < 0.7;
      on_box += c.target == terrain_target(1);
    }
    // The step end's re-check: margin 0, half a step on (0.05 mm), each (link, piece) pair.
    std::vector<LinkPose> Q = P;
    for (LinkPose& q : Q) q.r_G += Vec3(0.00005, -0.00002, -0.00003);
    a.clear();
    b.clear();
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 2; ++k)
        detector.detect_pair(Q[static_cast<std::size_t>(i)], i, terrain_target(k), 0.0, a);
    full_contacts(Q, 0.0, b);
    check(a, b, "re-check", s);
    recheck_contacts += !a.empty();
    ++compared;
  }
  std::printf(
      "terrain path: %d poses with contacts, %d re-checks with contacts, %d steep, %d on the box\n",
      with_contacts, recheck_contacts, steep, on_box);
  EXPECT_EQ(compared, 400);
  EXPECT_GT(with_contacts, 390);     // the path touches the terrain nearly everywhere
  EXPECT_GT(recheck_contacts, 300);  // and penetrates it (margin 0 contacts) often
  EXPECT_GT(steep, 1000);            // on the wall's and the box's steep faces
  EXPECT_GT(on_box, 50);
}

}  // namespace
}  // namespace snake::geometry
