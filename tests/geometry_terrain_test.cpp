// Terrain narrow phase (geometry/terrain_contact.hpp): every contact's gap and force directions
// against central differences, and FclDetector's BVH descent against all triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "engine/contact.hpp"
#include "engine/force_directions.hpp"
#include "engine/model.hpp"
#include "geometry/fcl_detector.hpp"
#include "geometry/terrain_contact.hpp"
#include "geometry/terrain_mesh.hpp"
#include "tests/geometry_test_util.hpp"

namespace snake::geometry {
namespace {

using namespace snake::geometry::testing;

using testing::kLink;

// A rough heightfield: 12 x 12 samples, cell 0.1 m, heights in [0, 0.06] m.
TerrainPiece rough_field(std::uint64_t seed) {
  TerrainPiece p;
  p.type = TerrainPiece::Type::Heightfield;
  p.rows = p.cols = 12;
  p.cell = 0.1;
  p.origin = Eigen::Vector2d(-0.55, -0.55);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 0.06);
  for (int k = 0; k < p.rows * p.cols; ++k) p.heights.push_back(U(rng));
  triangulate_heightfield(p);
  return p;
}

TriangleSurface surface_of(const TerrainPiece& p) {
  return TriangleSurface{p.vertices.data(), p.triangles.data(),
                         static_cast<int>(p.triangles.size())};
}

// The gap of one contact (its feature and triangle) at pose Q.
double feature_gap(const LinkPose& Q, const TerrainPiece& p, const ContactPoint& c) {
  const Eigen::Vector3i& t = p.triangles[c.element];
  const Vec3 &a = p.vertices[t(0)], &b = p.vertices[t(1)], &cc = p.vertices[t(2)];
  const Vec3 A = Q.r_G - kLink.L_GS * Q.e_z, B = Q.r_G + kLink.L_GS * Q.e_z;
  if (c.feature != 0) {
    const Vec3 S = c.feature == 1 ? A : B;
    return (S - closest_point_on_triangle(S, a, b, cc)).norm() - kLink.L_SC;
  }
  double best = INFINITY;
  const Vec3* corners[3] = {&a, &b, &cc};
  for (int k = 0; k < 3; ++k) {
    double s, u;
    closest_segment_segment(A, B, *corners[k], *corners[(k + 1) % 3], s, u);
    best = std::min(
        best, (A + s * (B - A) - (*corners[k] + u * (*corners[(k + 1) % 3] - *corners[k]))).norm());
  }
  return best - kLink.L_SC;
}

TEST(GeometryTerrain, ContactDirectionsMatchGapDerivatives) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst_N = 0.0, worst_T = 0.0, worst_g = 0.0;
  int n[3] = {0, 0, 0};
  const Model model;  // the skin's friction law and the paper's link (L_SC = kLink.L_SC)
  TerrainScratch scratch;
  std::vector<ContactPoint> out;
  std::vector<int> all;
  for (int s = 0; s < 20; ++s) {
    const TerrainPiece p = rough_field(100 + s);
    const TriangleSurface S = surface_of(p);
    all.clear();
    for (int t = 0; t < S.n_triangles; ++t) all.push_back(t);
    for (int k = 0; k < 100; ++k) {
      const LinkPose P = pose_of(Vec3(0.3 * U(rng), 0.3 * U(rng), 0.1 + 0.06 * (U(rng) + 1.0)),
                                 random_quaternion(rng));
      out.clear();
      terrain_contacts(P, kLink, S, all.data(), static_cast<int>(all.size()), 0, terrain_target(0),
                       0.4, 0.05, scratch, out);
      // The link's gap is never merged away: the smallest kept gap is the gap of the link.
      const double g_link = terrain_gap(P, kLink, S, all.data(), static_cast<int>(all.size()));
      if (g_link <= 0.05) {
        double g_min = INFINITY;
        for (const ContactPoint& c : out) g_min = std::min(g_min, c.g);
        EXPECT_EQ(g_min, g_link);
      }
      for (const ContactPoint& c : out) {
        EXPECT_LE(c.g, 0.05);
        EXPECT_EQ(c.target, terrain_target(0));
        worst_g = std::max(worst_g, std::abs(c.g - feature_gap(P, p, c)));
        const Vec6 u = random_u(rng);
        const double fd =
            directional_fd(P, u, 1e-7, [&](const LinkPose& Q) { return feature_gap(Q, p, c); });
        // The engine's directions (engine/force_directions.hpp): the skin's friction law on
        // terrain, W_T of the velocity of the axis point L_SC above the touching point (the end
        // sphere's centre; FrictionPoint::SphereCentre) or of the touching point (ContactPoint).
        const double scale = u.norm();
        for (const FrictionPoint fp : {FrictionPoint::SphereCentre, FrictionPoint::ContactPoint}) {
          ContactPoint cl = c;
          const ForceDirections W = force_directions(model, fp, P, cl);
          const Vec3 at =
              fp == FrictionPoint::ContactPoint ? c.point : Vec3(c.point + kLink.L_SC * c.normal);
          const double fd1 = point_velocity_fd(P, at, cl.t1, u, 1e-7);
          const double fd2 = point_velocity_fd(P, at, cl.t2, u, 1e-7);
          worst_N = std::max(worst_N, std::abs(W.w_N.dot(u) - fd) / scale);
          worst_T = std::max({worst_T, std::abs(W.w_T1.dot(u) - fd1) / scale,
                              std::abs(W.w_T2.dot(u) - fd2) / scale});
        }
        EXPECT_NEAR(c.normal.norm(), 1.0, 1e-12);
        EXPECT_NEAR(c.t1.dot(c.normal), 0.0, 1e-12);
        ++n[c.feature];
      }
    }
  }
  std::printf(
      "terrain: %d side, %d rear, %d front contacts; max |g - g_feature| %.2e, "
      "max FD error w_N %.2e, W_T %.2e\n",
      n[0], n[1], n[2], worst_g, worst_N, worst_T);
  EXPECT_LT(worst_g, 1e-14);
  // 1e-6: a stencil of 1e-7 may cross a Voronoi boundary of the triangle (the gap is C^1 there).
  EXPECT_LT(worst_N, 1e-6);
  EXPECT_LT(worst_T, 1e-6);
  EXPECT_GT(n[0], 50);
  EXPECT_GT(n[1], 500);
  EXPECT_GT(n[2], 500);
}

// Two faces of one flat plane give one contact per sphere; a V-groove two (one per face).
TEST(GeometryTerrain, CreaseContactSets) {
  TerrainPiece flat;
  flat.vertices = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 3}};
  TerrainScratch scratch;
  std::vector<ContactPoint> out;
  const int ids[2] = {0, 1};
  // Link along the shared diagonal: both triangles touch both spheres.
  const LinkPose P = pose_with_axis(Vec3(0.0, 0.0, kLink.L_SC), Vec3(1, 1, 0).normalized(), 0.3);
  terrain_contacts(P, kLink, surface_of(flat), ids, 2, 0, terrain_target(0), 0.3, 0.01, scratch,
                   out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].g, 0.0, 1e-15);
  EXPECT_NEAR(out[1].g, 0.0, 1e-15);
  // A V-groove along x, faces at +-30 degrees: each sphere touches both faces.
  TerrainPiece v;
  const double s = std::tan(30.0 * M_PI / 180.0);
  v.vertices = {{-1, -1, s}, {1, -1, s}, {1, 0, 0}, {-1, 0, 0}, {1, 1, s}, {-1, 1, s}};
  v.triangles = {{0, 1, 2}, {0, 2, 3}, {3, 2, 4}, {3, 4, 5}};
  const int vid[4] = {0, 1, 2, 3};
  const double z = kLink.L_SC / std::cos(30.0 * M_PI / 180.0);
  const LinkPose Q = pose_with_axis(Vec3(0.1, 0.0, z), Vec3::UnitX(), 0.0);
  out.clear();
  terrain_contacts(Q, kLink, surface_of(v), vid, 4, 0, terrain_target(0), 0.3, 0.01, scratch, out);
  ASSERT_EQ(out.size(), 4u);
  for (const ContactPoint& c : out) {
    EXPECT_NEAR(c.g, 0.0, 1e-15);
    EXPECT_NEAR(std::abs(c.normal.y()), 0.5, 1e-12);
  }
}

// A link across two vertices of a bump (a seesaw) keeps a side row at each: one row would let it
// turn about that vertex into the other (issue 20, the heightfield drop). Two spikes (vertical
// triangles with their apex under the axis), 6 cm apart, normals both e_z.
TEST(GeometryTerrain, SideContactsAtTwoVerticesAreTwoRows) {
  TerrainPiece spikes;
  const double h1 = 0.010, h2 = 0.0095;
  spikes.vertices = {{-0.03, -0.05, 0}, {-0.03, 0.05, 0}, {-0.03, 0, h1},
                     {0.03, -0.05, 0},  {0.03, 0.05, 0},  {0.03, 0, h2}};
  spikes.triangles = {{0, 1, 2}, {3, 4, 5}};
  const int ids[2] = {0, 1};
  const double z = kLink.L_SC + h1 + 1e-3;
  const LinkPose P = pose_with_axis(Vec3(0.0, 0.0, z), Vec3::UnitX(), 0.0);
  TerrainScratch scratch;
  std::vector<ContactPoint> out;
  terrain_contacts(P, kLink, surface_of(spikes), ids, 2, 0, terrain_target(0), 0.3, 0.01, scratch,
                   out);
  std::vector<ContactPoint> side;
  for (const ContactPoint& c : out)
    if (c.feature == 0) side.push_back(c);
  ASSERT_EQ(side.size(), 2u);
  EXPECT_EQ(side[0].element, 0);
  EXPECT_EQ(side[1].element, 1);
  EXPECT_NEAR(side[0].g, 1e-3, 1e-15);
  EXPECT_NEAR(side[1].g, 1e-3 + h1 - h2, 1e-15);
  EXPECT_NEAR(side[0].normal.z(), 1.0, 1e-12);
  EXPECT_NEAR(side[1].normal.z(), 1.0, 1e-12);
}

// A side contact deeper than an end sphere's contact next to it (within
// kTerrainSideMergeDistance L_GS, the same normal) is the row kept, not the sphere's: a spike
// 6.6 mm inside the front end, 3 mm high, under a link lying 4 mm above a flat triangle.
TEST(GeometryTerrain, DeeperSideContactNextToASphereIsKept) {
  TerrainPiece p;
  const double x0 = 0.095, h = 0.003;
  p.vertices = {{0.0, -0.2, 0}, {0.3, -0.2, 0}, {0.15, 0.3, 0},
                {x0, -0.05, 0}, {x0, 0.05, 0},  {x0, 0, h}};
  p.triangles = {{0, 1, 2}, {3, 4, 5}};
  const int ids[2] = {0, 1};
  const double z = kLink.L_SC + 0.004;
  const LinkPose P = pose_with_axis(Vec3(0.0, 0.0, z), Vec3::UnitX(), 0.0);
  TerrainScratch scratch;
  std::vector<ContactPoint> out;
  terrain_contacts(P, kLink, surface_of(p), ids, 2, 0, terrain_target(0), 0.3, 0.01, scratch, out);
  double g_min = INFINITY;
  int feature = -1;
  for (const ContactPoint& c : out)
    if (c.g < g_min) {
      g_min = c.g;
      feature = c.feature;
    }
  EXPECT_NEAR(g_min, 0.004 - h, 1e-15);
  EXPECT_EQ(feature, 0);
  EXPECT_DOUBLE_EQ(g_min, terrain_gap(P, kLink, surface_of(p), ids, 2));
}

// Flat edges (between coplanar triangles) are no features: a box's face diagonals and the
// inner edges of a flat stretch of heightfield are flagged, its creases are not; a link lying
// tilted on the flat stretch gets its end-sphere contacts only (without the flags: one side
// contact per edge crossing under it, redundant rows).
TEST(GeometryTerrain, FlatEdgesGiveNoSideContacts) {
  TerrainPiece box;
  box.type = TerrainPiece::Type::Box;
  box.center = Eigen::Vector2d(0.0, 0.0);
  box.size = Vec3(1.0, 2.0, 0.1);
  triangulate_box(box);
  const std::vector<std::uint8_t> fb = flat_edges(box.vertices, box.triangles);
  int flagged = 0;
  for (std::size_t t = 0; t < fb.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (fb[t] & (1u << k)) {
        ++flagged;
        const Vec3 a = box.vertices[box.triangles[t](k)],
                   b = box.vertices[box.triangles[t]((k + 1) % 3)];
        // a diagonal: neither along x, y nor z
        EXPECT_GT(((b - a).cwiseAbs().array() > 1e-12).count(), 1) << t << " " << k;
      }
  EXPECT_EQ(flagged, 2 * 5);  // one diagonal (two triangle edges) per face: top and four sides

  TerrainPiece hf;
  hf.type = TerrainPiece::Type::Heightfield;
  hf.rows = hf.cols = 8;
  hf.cell = 0.05;
  hf.origin = Eigen::Vector2d(-0.175, -0.175);
  hf.heights.assign(64, 0.0);
  const int raised = 5 * 8 + 2;  // one raised sample (x, y) = (-0.075, 0.075), away from the link
  hf.heights[raised] = 0.01;
  triangulate_heightfield(hf);
  const std::vector<std::uint8_t> fh = flat_edges(hf.vertices, hf.triangles);
  TriangleSurface S = surface_of(hf);
  std::vector<int> all;
  for (int t = 0; t < S.n_triangles; ++t) all.push_back(t);
  // Lying along x over y = -0.06, tilted 1 degree (rear end down, touching).
  const double tilt = 1.0 * M_PI / 180.0;
  const Vec3 axis(std::cos(tilt), 0.0, std::sin(tilt));
  const Vec3 r_G = Vec3(-0.1, -0.06, kLink.L_SC) + kLink.L_GS * axis;
  const LinkPose P = pose_with_axis(r_G, axis, 0.0);
  TerrainScratch scratch;
  std::vector<ContactPoint> out;
  auto sides = [&]() {
    int n = 0;
    for (const ContactPoint& c : out) n += c.feature == 0 ? 1 : 0;
    return n;
  };
  terrain_contacts(P, kLink, S, all.data(), static_cast<int>(all.size()), 0, terrain_target(0), 0.3,
                   0.01, scratch, out);
  EXPECT_GT(sides(), 0);  // without the flags: the flat edges give side contacts
  S.flat_edges = fh.data();
  out.clear();
  terrain_contacts(P, kLink, S, all.data(), static_cast<int>(all.size()), 0, terrain_target(0), 0.3,
                   0.01, scratch, out);
  EXPECT_EQ(sides(), 0);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out[0].feature, 1);
  EXPECT_NEAR(out[0].g, 0.0, 1e-15);
  // The raised sample's six edges and the six around them are creases (each seen from two
  // triangles), the 28 border edges belong to one triangle; every other edge is flat.
  int flagged_hf = 0, crease_at_raised = 0;
  for (std::size_t t = 0; t < fh.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const bool flat = fh[t] & (1u << k);
      flagged_hf += flat ? 1 : 0;
      if (hf.triangles[t](k) == raised || hf.triangles[t]((k + 1) % 3) == raised) {
        EXPECT_FALSE(flat);
        ++crease_at_raised;
      }
    }
  EXPECT_EQ(crease_at_raised, 12);
  EXPECT_EQ(flagged_hf, 3 * static_cast<int>(fh.size()) - 28 - 12 - 12);
}

// Terrain lying in the model's inclined ground plane duplicates the plane's own end-sphere rows
// (a singular problem): they are left out by the plane's normal, not by e_z.
TEST(GeometryTerrain, TerrainInTheInclinedPlaneLeavesTheGroundRowsToTheGround) {
  const double slope = 20.0 * M_PI / 180.0;
  const Vec3 n(std::sin(slope), 0.0, std::cos(slope));  // downhill along +x
  const Vec3 t1 = Vec3(std::cos(slope), 0.0, -std::sin(slope)), t2 = Vec3::UnitY();
  TerrainPiece plane;  // a 4 m square of the plane n.x = 0
  for (const auto& [a, b] : {std::pair{-2, -2}, {2, -2}, {2, 2}, {-2, 2}})
    plane.vertices.push_back(double(a) * t1 + double(b) * t2);
  plane.triangles = {{0, 1, 2}, {0, 2, 3}};
  const int ids[2] = {0, 1};
  // A link resting on the plane along the slope's contour line (e_y), spheres touching.
  const LinkPose P = pose_with_axis(kLink.L_SC * n + 0.1 * t1, t2, 0.0);
  TerrainScratch scratch;
  std::vector<ContactPoint> out;
  terrain_contacts(P, kLink, surface_of(plane), ids, 2, 0, terrain_target(0), 0.3, 0.01, scratch,
                   out);
  ASSERT_EQ(out.size(), 2u);  // without a ground plane: both end spheres on the terrain
  for (const ContactPoint& c : out) {
    EXPECT_NEAR(c.g, 0.0, 1e-15);
    EXPECT_NEAR(c.normal.dot(n), 1.0, 1e-12);
  }
  out.clear();
  const Vec3 e_z = Vec3::UnitZ();
  terrain_contacts(P, kLink, surface_of(plane), ids, 2, 0, terrain_target(0), 0.3, 0.01, scratch,
                   out, &e_z);
  EXPECT_EQ(out.size(), 2u);  // a horizontal ground is another surface: nothing is left out
  out.clear();
  terrain_contacts(P, kLink, surface_of(plane), ids, 2, 0, terrain_target(0), 0.3, 0.01, scratch,
                   out, &n);
  EXPECT_EQ(out.size(), 0u);  // the inclined ground's own rows: nothing is repeated
}

// FclDetector: the BVH descent finds exactly the contacts of the brute force over all triangles.
TEST(GeometryTerrain, DetectorMatchesAllTriangles) {
  Model model;
  model.n = 1;
  model.has_ground = false;  // no plane rows to leave out: the same as terrain_contacts alone
  model.terrain.push_back(rough_field(7));
  model.terrain.push_back(rough_field(8));
  for (Vec3& v : model.terrain[1].vertices) v.x() += 1.0;
  FclDetector det(contact_world(model));
  const TriangleSurface S0 = surface_of(model.terrain[0]), S1 = surface_of(model.terrain[1]);
  std::vector<int> all0, all1;
  for (int t = 0; t < S0.n_triangles; ++t) all0.push_back(t);
  for (int t = 0; t < S1.n_triangles; ++t) all1.push_back(t);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  TerrainScratch scratch;
  int compared = 0;
  for (int k = 0; k < 500; ++k) {
    const LinkPose P = pose_of(Vec3(0.5 + 0.8 * U(rng), 0.4 * U(rng), 0.1 + 0.1 * (U(rng) + 1.0)),
                               random_quaternion(rng));
    std::vector<ContactPoint> a, b;
    det.detect(&P, 0.02, a);
    terrain_contacts(P, kLink, S0, all0.data(), static_cast<int>(all0.size()), 0, terrain_target(0),
                     model.terrain[0].friction, 0.02, scratch, b);
    terrain_contacts(P, kLink, S1, all1.data(), static_cast<int>(all1.size()), 0, terrain_target(1),
                     model.terrain[1].friction, 0.02, scratch, b);
    ASSERT_EQ(a.size(), b.size()) << k;
    for (std::size_t j = 0; j < a.size(); ++j) {
      EXPECT_EQ(a[j].target, b[j].target);
      EXPECT_EQ(a[j].element, b[j].element);
      EXPECT_EQ(a[j].g, b[j].g);
    }
    compared += static_cast<int>(a.size());
  }
  EXPECT_GT(compared, 300);
}

}  // namespace
}  // namespace snake::geometry
