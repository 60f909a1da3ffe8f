#include "geometry/terrain_mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace snake::geometry {

void triangulate_heightfield(TerrainPiece& p) {
  p.vertices.clear();
  p.triangles.clear();
  p.vertices.reserve(static_cast<std::size_t>(p.rows) * p.cols);
  for (int r = 0; r < p.rows; ++r)
    for (int c = 0; c < p.cols; ++c)
      p.vertices.emplace_back(p.origin.x() + c * p.cell, p.origin.y() + r * p.cell,
                              p.heights[static_cast<std::size_t>(r) * p.cols + c]);
  if (p.rows < 2 || p.cols < 2) return;
  p.triangles.reserve(2 * static_cast<std::size_t>(p.rows - 1) * (p.cols - 1));
  for (int r = 0; r + 1 < p.rows; ++r)
    for (int c = 0; c + 1 < p.cols; ++c) {
      const int v00 = r * p.cols + c, v10 = v00 + 1, v01 = v00 + p.cols, v11 = v01 + 1;
      p.triangles.emplace_back(v00, v10, v11);  // the diagonal (c, r) - (c+1, r+1)
      p.triangles.emplace_back(v00, v11, v01);
    }
}

void triangulate_box(TerrainPiece& p) {
  const double cy = std::cos(p.yaw), sy = std::sin(p.yaw);
  const Eigen::Vector3d h = 0.5 * p.size;
  p.vertices.clear();
  p.triangles.clear();
  // Corner k: bit 0 -> +x, bit 1 -> +y, bit 2 -> top.
  for (int k = 0; k < 8; ++k) {
    const double x = (k & 1) ? h.x() : -h.x(), y = (k & 2) ? h.y() : -h.y();
    p.vertices.emplace_back(p.center.x() + cy * x - sy * y, p.center.y() + sy * x + cy * y,
                            (k & 4) ? p.size.z() : 0.0);
  }
  const int quads[5][4] = {{4, 5, 7, 6},   // top (+z)
                           {0, 1, 5, 4},   // -y side
                           {1, 3, 7, 5},   // +x side
                           {3, 2, 6, 7},   // +y side
                           {2, 0, 4, 6}};  // -x side
  for (const auto& q : quads) {
    p.triangles.emplace_back(q[0], q[1], q[2]);
    p.triangles.emplace_back(q[0], q[2], q[3]);
  }
}

void place_mesh(TerrainPiece& p) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Eigen::Vector3d& v : p.vertices) v = R * (p.scale * v) + p.position;
}

double heightfield_height(const TerrainPiece& p, double x, double y) {
  const double u = (x - p.origin.x()) / p.cell, v = (y - p.origin.y()) / p.cell;
  if (!(u >= 0.0 && v >= 0.0 && u <= p.cols - 1 && v <= p.rows - 1)) return NAN;
  const int c = std::min(static_cast<int>(u), p.cols - 2),
            r = std::min(static_cast<int>(v), p.rows - 2);
  const double fu = u - c, fv = v - r;
  auto H = [&](int cc, int rr) { return p.heights[static_cast<std::size_t>(rr) * p.cols + cc]; };
  // Lower triangle (v00, v10, v11) where fu >= fv, upper (v00, v11, v01) otherwise.
  if (fu >= fv)
    return H(c, r) + fu * (H(c + 1, r) - H(c, r)) + fv * (H(c + 1, r + 1) - H(c + 1, r));
  return H(c, r) + fv * (H(c, r + 1) - H(c, r)) + fu * (H(c + 1, r + 1) - H(c, r + 1));
}

}  // namespace snake::geometry
