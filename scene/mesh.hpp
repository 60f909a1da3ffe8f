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

/// False with `why` when the mesh cannot be a solid obstacle: fewer than 4 vertices, or no
/// triangle of nonzero area (every vertex on one line). Such a mesh passed the validator and
/// then stopped `run` in the contact detector's setup (exit 3 with no summary.json).
bool is_solid_enough(const TriMesh& mesh, std::string& why);

/// True when every triangle's plane has all vertices on one side (within 1e-6 of the mesh's
/// size): the mesh bounds a convex body. Otherwise false, with `why` naming a triangle and
/// how far a vertex lies beyond its plane. Degenerate triangles are skipped.
bool is_convex(const TriMesh& mesh, std::string& why);

}  // namespace snake::io
