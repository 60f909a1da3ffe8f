// FclDetector's candidate caches (geometry/fcl_detector.hpp): one detector, asked along a path
// of small and large moves, must answer exactly (bit for bit) as a new detector does at each
// pose, which has no cached lists: the same contacts and the same counts of candidates.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "geometry/fcl_detector.hpp"
#include "geometry/terrain_mesh.hpp"
#include "tests/geometry_test_util.hpp"

namespace {

using namespace snake;
using namespace snake::geometry;
using namespace snake::geometry::testing;

TEST(FclCandidateCache, SameContactsAsAFreshDetectorAlongAPath) {
  // A rough heightfield (2 cm cells, +-3 cm) and a row of cylinders across the path.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.03, 0.03);
  std::vector<TerrainPiece> terrain(1);
  TerrainPiece& hf = terrain[0];
  hf.type = TerrainPiece::Type::Heightfield;
  hf.origin = Eigen::Vector2d(-1.0, -1.0);
  hf.cell = 0.02;
  hf.rows = hf.cols = 101;
  for (int k = 0; k < hf.rows * hf.cols; ++k) hf.heights.push_back(U(rng));
  triangulate_heightfield(hf);
  std::vector<Obstacle> obstacles;
  for (int j = 0; j < 8; ++j) {
    Obstacle o;
    o.center = Eigen::Vector2d(-0.8 + 0.2 * j, 0.25 + 0.05 * (j % 3));
    o.radius = 0.05 + 0.01 * j;
    obstacles.push_back(o);
  }
  ContactWorld world;
  world.links.assign(3, LinkShape{});
  world.obstacles = obstacles;
  world.terrain = terrain;
  world.has_ground = false;

  FclDetector cached(world);
  std::vector<ContactPoint> a, b;
  int compared = 0, with_obstacles = 0, with_terrain = 0;
  double x = -0.8;
  for (int s = 0; s < 200; ++s) {
    // Mostly steps of 1 mm (inside the 2 cm slack), every 37th a jump of 10 cm, and back.
    x += s % 37 == 0 ? 0.1 : (s % 74 < 37 ? 0.001 : -0.0005);
    std::vector<LinkPose> P;
    for (int i = 0; i < 3; ++i)
      P.push_back(lying_pose(Vec3(x + 0.2 * i, 0.05 + 0.1 * std::sin(0.05 * s + i), 0.07),
                             0.3 * std::sin(0.02 * s + i), 0.05 * i));
    for (const double margin : {0.05, 0.0}) {
      a.clear();
      b.clear();
      cached.detect(P.data(), margin, 0.5 * margin, a);
      FclDetector fresh(world);
      fresh.detect(P.data(), margin, 0.5 * margin, b);
      ASSERT_EQ(a.size(), b.size()) << "step " << s << ", margin " << margin;
      for (std::size_t k = 0; k < a.size(); ++k)
        ASSERT_TRUE(same_contact_bytes(a[k], b[k])) << "step " << s << ", contact " << k;
      ASSERT_EQ(cached.last_candidate_count(), fresh.last_candidate_count()) << "step " << s;
      ASSERT_EQ(cached.last_terrain_triangle_count(), fresh.last_terrain_triangle_count())
          << "step " << s;
      with_obstacles += cached.last_candidate_count() > 0;
      with_terrain += cached.last_terrain_triangle_count() > 0;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 400);
  EXPECT_GT(with_obstacles, 20);  // the path meets the cylinders and the terrain
  EXPECT_GT(with_terrain, 350);
}

}  // namespace
