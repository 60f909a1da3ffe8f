// Checks of a loaded TriMesh (scene/mesh.hpp) that need no mesh reader: a solid that FCL can
// take, a convex hull. In snake_io, so the command line checks meshes without the assimp plugin.
#include <Eigen/Geometry>
#include <algorithm>
#include <string>

#include "scene/mesh.hpp"

namespace snake::io {

bool is_solid_enough(const TriMesh& mesh, std::string& why) {
  if (mesh.vertices.size() < 4) {
    why = "mesh has " + std::to_string(mesh.vertices.size()) + " vertices, at least 4 are needed";
    return false;
  }
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double tol = 1e-6 * std::max((hi - lo).norm(), 1e-300);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<size_t>(t[0])];
    if ((mesh.vertices[static_cast<size_t>(t[1])] - a)
            .cross(mesh.vertices[static_cast<size_t>(t[2])] - a)
            .norm() > tol * tol)
      return true;
  }
  why = "every triangle of the mesh has zero area (its vertices lie on one line)";
  return false;
}

bool is_convex(const TriMesh& mesh, std::string& why) {
  if (mesh.vertices.empty()) return true;
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double tol = 1e-6 * std::max((hi - lo).norm(), 1e-300);
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<size_t>(t[0])];
    Eigen::Vector3d n = (mesh.vertices[static_cast<size_t>(t[1])] - a)
                            .cross(mesh.vertices[static_cast<size_t>(t[2])] - a);
    const double len = n.norm();
    if (!(len > tol * tol)) continue;  // degenerate
    n /= len;
    double below = 0.0, above = 0.0;
    for (const Eigen::Vector3d& v : mesh.vertices) {
      const double d = n.dot(v - a);
      below = std::min(below, d);
      above = std::max(above, d);
    }
    if (below < -tol && above > tol) {
      why = "not convex: vertices lie " + std::to_string(std::min(-below, above)) +
            " m on both sides of triangle " + std::to_string(f + 1) + "'s plane";
      return false;
    }
  }
  return true;
}

}  // namespace snake::io
