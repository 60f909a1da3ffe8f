// Shared scene builders of the tests (tests/) and the benchmarks (bench/), as Box2D keeps its
// samples' scenes in shared/: the straight snake, single obstacles, a random obstacle field and
// the scenes of assets/scenes/ (the paper's among them). Header-only; needs SNAKESIM_ASSETS.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/model.hpp"
#include "geometry/terrain_mesh.hpp"
#include "scene/scene.hpp"

namespace snake::scenes {

/// The paper's snake (section VII: 11 uniform links) lying still: no gait (the joints hold
/// their zero references), ground friction mu_T, `links` links.
inline Model straight_snake(double mu_T = 0.05, int links = 11) {
  Model m;
  m.n = links;
  m.gait.type = GaitParams::Type::None;
  m.ground_friction.mu_T = mu_T;
  return m;
}

/// Smooth bumps: a heightfield of 0.01 sin(2 pi x / 0.8) cos(2 pi y / 0.6) m, cells of 5 cm over
/// [-2.5, 2.5] x [-1, 1] m, friction 0.5, triangulated.
inline TerrainPiece bump_field() {
  TerrainPiece hf;
  hf.type = TerrainPiece::Type::Heightfield;
  hf.cell = 0.05;
  hf.rows = 41;
  hf.cols = 101;
  hf.origin = Eigen::Vector2d(-2.5, -1.0);
  hf.friction = 0.5;
  for (int rr = 0; rr < hf.rows; ++rr)
    for (int c = 0; c < hf.cols; ++c) {
      const double x = hf.origin.x() + c * hf.cell, y = hf.origin.y() + rr * hf.cell;
      hf.heights.push_back(0.01 * std::sin(2 * M_PI * x / 0.8) * std::cos(2 * M_PI * y / 0.6));
    }
  geometry::triangulate_heightfield(hf);
  return hf;
}

/// A vertical cylinder obstacle (the paper's kind) at (x, y) of radius r [m].
inline Obstacle cylinder(double x, double y, double r) {
  Obstacle o;
  o.shape = Obstacle::Shape::Cylinder;
  o.center = Eigen::Vector2d(x, y);
  o.radius = r;
  return o;
}

/// A box obstacle standing on the ground: centre (x, y), full extents `size`, yaw [rad].
inline Obstacle box(double x, double y, const Eigen::Vector3d& size, double yaw) {
  Obstacle o;
  o.shape = Obstacle::Shape::Box;
  o.center = Eigen::Vector2d(x, y);
  o.size = size;
  o.yaw = yaw;
  return o;
}

/// `count` cylinders of radius 0.02-0.3 m placed uniformly in a square of side 2 sqrt(count) m
/// centred on the origin (about one per 4 m^2: most are far from a snake at the origin).
inline std::vector<Obstacle> random_cylinder_field(int count, std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  const double half = std::sqrt(static_cast<double>(count));
  std::uniform_real_distribution<double> U(-half, half), R(0.02, 0.3);
  std::vector<Obstacle> field;
  field.reserve(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) {
    const double x = U(rng), y = U(rng);
    field.push_back(cylinder(x, y, R(rng)));
  }
  return field;
}

/// The scene assets/scenes/<name> (e.g. "paper.json", the paper's section VII scene);
/// throws std::runtime_error with the loader's first error when it does not load.
inline io::Scene asset_scene(const std::string& name) {
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/" + name);
  if (!l.ok)
    throw std::runtime_error("cannot load " + name + ": " +
                             (l.errors.empty() ? std::string("?") : l.errors.front()));
  return l.scene;
}

/// The paper's scene (assets/scenes/paper.json).
inline io::Scene paper_scene() { return asset_scene("paper.json"); }

}  // namespace snake::scenes
