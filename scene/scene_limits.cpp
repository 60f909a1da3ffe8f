#include "scene/scene_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "base/input_file.hpp"

namespace snake::io {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> check_scene_limits(const Scene& scene) {
  std::vector<std::pair<std::string, std::string>> out;
  const Model& m = scene.model;
  const Options& o = scene.options;
  auto add = [&](std::string field, std::string message) {
    out.emplace_back(std::move(field), std::move(message));
  };
  const std::string coord = "must be within +-" + num(kMaxCoordinate) + " m";
  auto coordinate = [&](const std::string& field, double v) {
    if (!(std::abs(v) <= kMaxCoordinate)) add(field, coord + " (got " + num(v) + ")");
  };

  // Time: steps and samples.
  if (o.step.dt > 0.0 && o.run.duration / o.step.dt > kMaxSteps)
    add("simulation.duration", "more than 1e12 steps of dt (duration / dt too large)");
  // (dt > duration is reported by the reader already.)
  if (o.step.dt > 0.0 && o.step.dt <= o.run.duration && o.run.sample_rate * o.step.dt > 1.0 + 1e-9)
    add("simulation.sample_rate", "must be <= 1 / simulation.dt = " + num(1.0 / o.step.dt) +
                                      " Hz (one row per step at most; got " +
                                      num(o.run.sample_rate) + ")");
  if (o.step.max_fallback_iterations > kMaxFallbackIterations)
    add("solver.max_fallback_iterations",
        "must be <= " + std::to_string(kMaxFallbackIterations) +
            " (Gauss-Seidel sweeps per step; more could keep one step busy for hours)");
  if (o.step.max_iterations > kMaxNewtonIterations)
    add("solver.max_iterations",
        "must be <= " + std::to_string(kMaxNewtonIterations) + " (Newton iterations per step)");

  // Geometry: every length and position.
  double length = 0.0;  // the straight snake, joint to joint
  for (int i = 0; i < m.n; ++i) {
    const LinkBody b = m.body(i);
    coordinate("snake.link_length", b.L);
    coordinate("snake.radius", b.L_SC);
    coordinate("snake.half_length", b.L_GS);
    length += b.L;
    if (m.uniform()) break;
  }
  if (m.uniform()) length = m.n * m.link.L;
  coordinate("snake.start.position", scene.start.position.x());
  coordinate("snake.start.position", scene.start.position.y());
  coordinate("snake.start.height", scene.start.height);
  if (m.n > 0 && std::abs(scene.start.position.norm()) + length > kMaxCoordinate)
    add("snake.links", "the snake reaches beyond +-" + num(kMaxCoordinate) + " m");
  std::size_t mesh_triangles = 0;
  for (std::size_t j = 0; j < m.obstacles.size(); ++j) {
    const Obstacle& ob = m.obstacles[j];
    const std::string f = "obstacles[" + std::to_string(j) + "]";
    if (!(std::abs(ob.center.x()) <= kMaxCoordinate && std::abs(ob.center.y()) <= kMaxCoordinate)) {
      add(f + ".center", coord + " (got [" + num(ob.center.x()) + ", " + num(ob.center.y()) + "])");
      continue;
    }
    if (ob.shape == Obstacle::Shape::Cylinder) coordinate(f + ".radius", ob.radius);
    if (ob.shape == Obstacle::Shape::Box)
      for (int k = 0; k < 3; ++k) coordinate(f + ".size", ob.size(k));
    if (ob.shape == Obstacle::Shape::Mesh) {
      double reach = 0.0;
      for (const Eigen::Vector3d& v : ob.mesh_vertices)
        reach = std::max(reach, v.cwiseAbs().maxCoeff());
      if (!(reach <= kMaxCoordinate))
        add(f + ".scale", "the scaled mesh " + coord + " (reaches " + num(reach) + " m)");
      if (ob.mesh_triangles.size() > kMaxMeshTriangles)
        add(f + ".file", "mesh has " + std::to_string(ob.mesh_triangles.size()) +
                             " triangles, more than the limit of " +
                             std::to_string(kMaxMeshTriangles));
      mesh_triangles += ob.mesh_triangles.size();
    }
  }

  // Terrain: every vertex of every piece (a heightfield's origin, cell and heights, a box, a
  // placed mesh), named by the key that put it there.
  for (std::size_t k = 0; k < m.terrain.size(); ++k) {
    const TerrainPiece& p = m.terrain[k];
    const std::string f = "terrain[" + std::to_string(k) + "]";
    double reach = 0.0, height = 0.0;
    for (const Eigen::Vector3d& v : p.vertices) {
      reach = std::max({reach, std::abs(v.x()), std::abs(v.y())});
      height = std::max(height, std::abs(v.z()));
    }
    if (reach <= kMaxCoordinate && height <= kMaxCoordinate) continue;
    if (p.type == TerrainPiece::Type::Heightfield) {
      if (!(std::abs(p.origin.x()) <= kMaxCoordinate && std::abs(p.origin.y()) <= kMaxCoordinate))
        add(f + ".origin", coord + " (got [" + num(p.origin.x()) + ", " + num(p.origin.y()) + "])");
      else if (!(reach <= kMaxCoordinate))
        add(f + ".cell", "the heightfield " + coord + " (reaches " + num(reach) + " m)");
      if (!(height <= kMaxCoordinate))
        add(f + ".file", "heights " + coord + " (got " + num(height) + ")");
    } else {
      add(p.type == TerrainPiece::Type::Mesh ? f + ".position" : f + ".center",
          "the piece " + coord + " (reaches " + num(std::max(reach, height)) + " m)");
    }
  }

  // Work: counts and their products.
  const double n = m.n, nu = static_cast<double>(m.obstacles.size());
  if (m.obstacles.size() > kMaxObstacles)
    add("obstacles", std::to_string(m.obstacles.size()) + " obstacles, more than the limit of " +
                         std::to_string(kMaxObstacles) + " (collision broad phase built per run)");
  else if (n * nu > kMaxLinkObstaclePairs)
    add("obstacles", "snake.links x obstacles = " + num(n * nu) + ", more than the limit of " +
                         num(kMaxLinkObstaclePairs) +
                         " (the engine keeps contact state for every link-obstacle pair)");
  if (n * static_cast<double>(mesh_triangles) > kMaxLinkMeshTrianglePairs)
    add("obstacles",
        "snake.links x mesh triangles = " + num(n * static_cast<double>(mesh_triangles)) +
            ", more than the limit of " + num(kMaxLinkMeshTrianglePairs));
  return out;
}

bool read_scene_file(const std::string& path, std::string& text, std::string& error) {
  return read_input_file(path, {kMaxSceneFileBytes, "scene files"}, text, error);
}

}  // namespace snake::io
