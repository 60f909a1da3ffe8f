#include "figures/footprint.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "geometry/planar.hpp"

namespace snake::io {

using geometry::V2;

std::vector<PlotCircle> obstacle_footprints(const Model& model) {
  std::vector<PlotCircle> out;
  for (const Obstacle& o : model.obstacles) {
    PlotCircle c;
    c.x = o.center.x();
    c.y = o.center.y();
    if (o.shape == Obstacle::Shape::Cylinder) {
      c.r = o.radius;
      out.push_back(c);
      continue;
    }
    const double cy = std::cos(o.yaw), sy = std::sin(o.yaw);
    std::vector<V2> local;
    if (o.shape == Obstacle::Shape::Box) {
      const V2 h = 0.5 * o.size.head<2>();
      local = {V2(-h.x(), -h.y()), V2(h.x(), -h.y()), V2(h.x(), h.y()), V2(-h.x(), h.y())};
    } else {
      for (const Eigen::Vector3d& v : o.mesh_vertices) local.push_back(v.head<2>());
      local = geometry::convex_hull(local);
    }
    for (const V2& v : local) {
      const V2 w(c.x + cy * v.x() - sy * v.y(), c.y + sy * v.x() + cy * v.y());
      c.polygon.push_back(w.x());
      c.polygon.push_back(w.y());
      c.r = std::max(c.r, v.norm());
    }
    if (c.polygon.size() < 6) {  // a degenerate mesh: its extent as a circle
      c.polygon.clear();
      c.r = std::max(c.r, 1e-3);
    }
    out.push_back(c);
  }
  return out;
}

std::vector<PlotTerrain> terrain_heights(const Model& m) {
  std::vector<PlotTerrain> out;
  for (const TerrainPiece& t : m.terrain) {
    PlotTerrain p;
    if (t.type == TerrainPiece::Type::Heightfield) {
      p.x0 = t.origin.x();
      p.y0 = t.origin.y();
      p.cell = t.cell;
      p.rows = t.rows;
      p.cols = t.cols;
      p.heights = t.heights;
    } else {
      for (const Eigen::Vector3i& tri : t.triangles) {
        const Eigen::Vector3d a = t.vertices[tri(0)], b = t.vertices[tri(1)],
                              c = t.vertices[tri(2)];
        if ((b - a).cross(c - a).z() <= 1e-12) continue;  // only faces seen from above
        p.polygons.push_back({{a.x(), a.y()}, {b.x(), b.y()}, {c.x(), c.y()}});
        p.polygon_heights.push_back((a.z() + b.z() + c.z()) / 3.0);
        if (p.polygons.size() > 20000) break;  // a figure, not a renderer
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace snake::io
