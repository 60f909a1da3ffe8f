// Triangle meshes loaded with assimp (obstacle meshes, optional link / obstacle render meshes).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace snake::io {

struct TriMesh {
  std::vector<Eigen::Vector3d> vertices;   // [m] in the file's frame, times the scale
  std::vector<Eigen::Vector3d> normals;    // per vertex, unit (may be empty)
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, counter-clockwise from outside
};

/// Loads every mesh of the file into one TriMesh (triangulated, identical vertices joined,
/// smooth normals). On failure returns false and sets `error` to a message naming the file
/// (e.g. `Unable to open file "x.obj"`).
bool load_mesh(const std::string& path, double scale, TriMesh& out, std::string& error);

}  // namespace snake::io
