// The fixed bodies a link can touch and the link's own contact shape: obstacles (the paper's
// vertical cylinders, boxes, convex meshes), terrain pieces (triangle surfaces) and the link
// capsule. Plain data, filled by the scene loader (scene/scene.cpp) and read by the detectors
// (geometry/); the engine's Model holds them (engine/model.hpp).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace snake {

/// One external obstacle. The paper's obstacles are vertical cylinders of infinite height
/// through H_j (section II-A); boxes and convex meshes go beyond the paper.
struct Obstacle {
  enum class Shape { Cylinder, Box, Mesh };
  Shape shape = Shape::Cylinder;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // r_Hj in the (e_x^I, e_y^I) plane [m]
  double radius = 0.2;                               // L_Hj, cylinder radius [m]
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    // box full extents (x, y, z) [m]
  double yaw = 0.0;                                  // box / mesh rotation about e_z^I [rad]
  double friction = 0.0;  // mu between link and obstacle; 0 = the paper's frictionless [-]
  std::string mesh;       // mesh file path (Shape::Mesh), resolved to an absolute path
  double scale = 1.0;     // mesh scale factor [-]
  // Mesh vertices in the obstacle frame (after scale), filled by the scene loader [m].
  std::vector<Eigen::Vector3d> mesh_vertices;
  std::vector<Eigen::Vector3i> mesh_triangles;
};

/// One static piece of terrain (beyond the paper): a triangle surface the snake rests on and
/// climbs, beside the ground plane or instead of it. The scene loader fills `vertices` and
/// `triangles` (in I) from the piece's description; the engine only sees the triangles.
struct TerrainPiece {
  enum class Type { Mesh, Heightfield, Box };
  Type type = Type::Box;
  std::string file;                                    // mesh / heightfield file (absolute path)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // mesh: translation [m]
  double yaw = 0.0;                                    // mesh / box: rotation about e_z^I [rad]
  double scale = 1.0;                                  // mesh: scale factor [-]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();    // heightfield: (x, y) of sample (0, 0) [m]
  double cell = 0.02;                                  // heightfield: sample spacing [m]
  int rows = 0, cols = 0;                              // heightfield: samples
  std::vector<double> heights;                         // heightfield: row-major, rows x cols [m]
  Eigen::Vector2d center = Eigen::Vector2d::Zero();    // box: centre in the ground plane [m]
  Eigen::Vector3d size = Eigen::Vector3d::Ones();      // box: full extents, standing on z = 0 [m]
  double friction = 0.05;                              // mu between link and piece [-]
  std::vector<Eigen::Vector3d> vertices;               // in I [m]
  std::vector<Eigen::Vector3i> triangles;              // counter-clockwise seen from outside
};

}  // namespace snake

namespace snake::geometry {

/// The link's geometry: what a contact needs of a link's body (LinkBody in engine/model.hpp):
/// the capsule around the segment S_R..S_F.
struct LinkShape {
  double L_GS = 0.1016;  // distance from G_i to the sphere centres [m]
  double L_SC = 0.0795;  // capsule radius [m]
};

}  // namespace snake::geometry
