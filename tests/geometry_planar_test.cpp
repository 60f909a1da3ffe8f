// Ground-plane geometry (geometry/planar.hpp) against distances worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry/planar.hpp"

namespace snake::geometry {
namespace {

constexpr double kTol = 1e-15;

TEST(Planar, PointSegmentDistanceToInteriorEndAndPoint) {
  const V2 a(0.0, 0.0), b(2.0, 0.0);
  EXPECT_NEAR(point_segment_distance(V2(1.0, 0.5), a, b), 0.5, kTol);  // over the inside
  EXPECT_NEAR(point_segment_distance(V2(3.0, 4.0), a, b), std::sqrt(17.0), kTol);  // past b
  EXPECT_NEAR(point_segment_distance(V2(-3.0, -4.0), a, b), 5.0, kTol);            // before a
  EXPECT_NEAR(point_segment_distance(V2(3.0, 4.0), a, a), 5.0, kTol);              // a point
}

TEST(Planar, SegmentsCrossOnlyInsideBoth) {
  EXPECT_TRUE(segments_intersect(V2(0, 0), V2(2, 2), V2(0, 2), V2(2, 0)));
  EXPECT_FALSE(segments_intersect(V2(0, 0), V2(1, 0), V2(0, 1), V2(1, 1)));  // parallel
  EXPECT_FALSE(segments_intersect(V2(0, 0), V2(2, 0), V2(1, 0), V2(1, 1)));  // touching
  EXPECT_DOUBLE_EQ(segment_segment_distance(V2(0, 0), V2(2, 2), V2(0, 2), V2(2, 0)), 0.0);
  EXPECT_NEAR(segment_segment_distance(V2(0, 0), V2(1, 0), V2(0, 1), V2(1, 1)), 1.0, kTol);
  // Skew: the nearest points are b = (1, 0) and the end (2, 0.5) of the other.
  EXPECT_NEAR(segment_segment_distance(V2(0, 0), V2(1, 0), V2(2, 0.5), V2(3, 3)),
              std::hypot(1.0, 0.5), kTol);
}

TEST(Planar, SegmentPolygonDistanceInsideCrossingAndApart) {
  const std::vector<V2> square = {V2(0, 0), V2(1, 0), V2(1, 1), V2(0, 1)};
  std::vector<V2> clockwise(square.rbegin(), square.rend());
  for (const auto& poly : {square, clockwise}) {
    EXPECT_DOUBLE_EQ(segment_polygon_distance(V2(0.2, 0.5), V2(0.8, 0.5), poly), 0.0);  // inside
    EXPECT_DOUBLE_EQ(segment_polygon_distance(V2(-1, 0.5), V2(2, 0.5), poly), 0.0);     // through
    EXPECT_NEAR(segment_polygon_distance(V2(2, -1), V2(2, 2), poly), 1.0, kTol);        // beside
    EXPECT_NEAR(segment_polygon_distance(V2(2, 2), V2(3, 3), poly), std::sqrt(2.0), kTol);
  }
  EXPECT_TRUE(inside_convex(V2(1, 1), square));  // on a corner
  EXPECT_FALSE(inside_convex(V2(1.01, 0.5), square));
}

TEST(Planar, ConvexHullDropsInnerPointsCounterClockwise) {
  const std::vector<V2> hull =
      convex_hull({V2(1, 1), V2(0, 0), V2(2, 0), V2(0.5, 0.5), V2(2, 2), V2(0, 2), V2(1, 0)});
  ASSERT_EQ(hull.size(), 4u);  // (1, 1), (0.5, 0.5) inside; (1, 0) on an edge
  double area2 = 0.0;
  for (size_t k = 0; k < hull.size(); ++k) area2 += cross2(hull[k], hull[(k + 1) % hull.size()]);
  EXPECT_NEAR(area2, 8.0, kTol);  // twice the area, positive: counter-clockwise
  EXPECT_EQ(hull.front(), V2(0, 0));
}

TEST(Planar, FootprintDistanceOfEachShape) {
  Obstacle cyl;
  cyl.shape = Obstacle::Shape::Cylinder;
  cyl.center = V2(0.0, 1.0);
  cyl.radius = 0.25;
  EXPECT_NEAR(footprint_distance(cyl, V2(-1, 0), V2(1, 0), 0.0, 0.2), 0.75, kTol);
  Obstacle box;
  box.shape = Obstacle::Shape::Box;
  box.center = V2(0.0, 1.0);
  box.size = Eigen::Vector3d(1.0, 0.5, 0.3);
  box.yaw = M_PI / 2.0;  // turned: 0.5 along x, 1.0 along y, so its near side is at y = 0.5
  EXPECT_NEAR(footprint_distance(box, V2(-1, 0), V2(1, 0), 0.0, 0.2), 0.5, 1e-12);
  // A mesh triangle above the band is out of reach, inside the band it counts.
  Obstacle mesh;
  mesh.shape = Obstacle::Shape::Mesh;
  mesh.center = V2(0.0, 0.0);
  mesh.mesh_vertices = {Eigen::Vector3d(-1, 0.5, 1.0), Eigen::Vector3d(1, 0.5, 1.0),
                        Eigen::Vector3d(0, 2.0, 1.2)};
  mesh.mesh_triangles = {Eigen::Vector3i(0, 1, 2)};
  EXPECT_EQ(footprint_distance(mesh, V2(-1, 0), V2(1, 0), 0.0, 0.2),
            std::numeric_limits<double>::infinity());
  EXPECT_NEAR(footprint_distance(mesh, V2(-1, 0), V2(1, 0), 0.0, 1.1), 0.5, kTol);
}

}  // namespace
}  // namespace snake::geometry
