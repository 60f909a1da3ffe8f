// The scene's obstacles (cylinders, boxes, convex meshes), the generated obstacle_field, and
// the terrain pieces (scene/scene_terrain.cpp).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/box_contact.hpp"
#include "scene/mesh.hpp"
#include "scene/obstacle_field.hpp"
#include "scene/scene_sections.hpp"
#include "scene/scene_terrain.hpp"

namespace snake::io {
namespace {

// Reads obstacles[j] into `ob`; returns whether it is valid (every field read without error).
bool read_obstacle(const json& value, const std::string& path, const std::string& base_dir,
                   Errors& err, Obstacle& ob) {
  if (!value.is_object()) {
    err.add(path, "must be an object");
    return false;
  }
  ObjectReader r(&value, path, err);
  bool ok = true;
  std::string shape = "cylinder";  // the paper's obstacles; "shape" may be omitted
  if (!r.string("shape", shape)) return false;
  if (shape == "cylinder") {
    ob.shape = Obstacle::Shape::Cylinder;
  } else if (shape == "box") {
    ob.shape = Obstacle::Shape::Box;
  } else if (shape == "mesh") {
    ob.shape = Obstacle::Shape::Mesh;
  } else {
    r.fail("shape", "unknown shape " + in_quotes(shape) + " (expected cylinder, box, mesh)");
    return false;  // its other fields mean nothing without a shape
  }
  ok = r.require("center") && ok;
  ok = r.vector<2>("center", ob.center) && ok;
  ok = r.number("friction", ob.friction, Bound::NonNegative) && ok;
  if (ob.shape == Obstacle::Shape::Cylinder) {
    ok = r.require("radius") && ok;
    ok = r.number("radius", ob.radius, Bound::Positive) && ok;
  } else if (ob.shape == Obstacle::Shape::Box) {
    ok = r.require("size") && ok;
    if (r.vector<3>("size", ob.size)) {
      if (!(ob.size.array() > 0.0).all()) ok = r.fail("size", "every extent must be > 0") && ok;
    } else {
      ok = false;
    }
    ok = r.number("yaw_deg", ob.yaw, Bound::Any, kDegToRad) && ok;
  } else {
    ok = r.number("yaw_deg", ob.yaw, Bound::Any, kDegToRad) && ok;
    const bool scale_ok = r.number("scale", ob.scale, Bound::Positive);
    ok = scale_ok && ok;
    std::string file;
    bool present = false;
    const bool file_ok = r.string("file", file, &present);
    if (!present) {
      ok = r.fail("file", "required field missing") && ok;
    } else if (!file_ok) {
      ok = false;
    } else if (file.empty()) {
      ok = r.fail("file", "must not be empty") && ok;
    } else if (scale_ok) {
      TriMesh mesh;
      std::string message;
      if (!r.existing_file("file", file, base_dir, ob.mesh)) {
        ok = false;
      } else if (!load_mesh(ob.mesh, ob.scale, mesh, message)) {
        ok = r.fail("file", message) && ok;
      } else if (!is_solid_enough(mesh, message)) {
        ok = r.fail("file", in_quotes(file) + ": " + message) && ok;
      } else if (!is_convex(mesh, message)) {  // the GJK contact needs a convex body
        ok = r.fail("file", in_quotes(file) + ": " + message +
                                " (mesh obstacles must be convex; split it into convex pieces)") &&
             ok;
      } else {
        ob.mesh_vertices = std::move(mesh.vertices);
        ob.mesh_triangles = std::move(mesh.triangles);
      }
    }
  }
  const size_t before = err.count();
  r.finish();
  return ok && err.count() == before;
}

// On an inclined ground (ground.slope_deg) boxes and mesh obstacles stay vertical prisms in I,
// placed as on the flat ground: a box reaches kBoxBelowFloor below z = 0, a mesh from its own
// lowest vertex. Either must reach below the plane everywhere under it, else the snake could
// slip under it (a combination that cannot work): an error naming the obstacle.
void check_on_slope(const Model& model, const std::vector<Obstacle>& obstacles,
                    const std::vector<bool>& valid, Errors& err) {
  if (!model.has_ground || model.ground_slope == 0.0) return;
  const Vec3 n = model.ground_frame.col(2);
  auto plane_z = [&](const Vec3& x) { return -(n.x() * x.x() + n.y() * x.y()) / n.z(); };
  for (size_t j = 0; j < obstacles.size(); ++j) {
    const Obstacle& ob = obstacles[j];
    if (j < valid.size() && !valid[j]) continue;
    if (ob.shape == Obstacle::Shape::Cylinder) continue;  // infinitely tall both ways
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(ob.yaw, Vec3::UnitZ()).toRotationMatrix();
    const Vec3 c(ob.center.x(), ob.center.y(), 0.0);
    double bottom = -geometry::kBoxBelowFloor, lowest_plane = INFINITY;
    if (ob.shape == Obstacle::Shape::Box) {
      for (const double sx : {-0.5, 0.5})
        for (const double sy : {-0.5, 0.5})
          lowest_plane = std::min(lowest_plane,
                                  plane_z(c + Rz * Vec3(sx * ob.size.x(), sy * ob.size.y(), 0.0)));
    } else {
      bottom = INFINITY;
      for (const Vec3& v : ob.mesh_vertices) {
        bottom = std::min(bottom, v.z());
        lowest_plane = std::min(lowest_plane, plane_z(c + Rz * v));
      }
    }
    if (bottom > lowest_plane) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "does not reach below the inclined ground under it (its bottom z = %.4g m, "
                    "the plane down to z = %.4g m): the snake could slip under it",
                    bottom, lowest_plane);
      err.add("obstacles[" + std::to_string(j) + "]", buf);
    }
  }
}

}  // namespace

std::vector<bool> read_obstacles(ObjectReader& top, const std::string& base_dir, bool geometry_ok,
                                 const StartParams& start, Errors& err, Model& model) {
  // obstacles: default none.
  std::vector<bool> valid;
  if (const json* ov = top.get("obstacles"); ov != nullptr && !ov->is_null()) {
    if (!ov->is_array()) {
      err.add("obstacles", "must be an array");
    } else {
      // Invalid obstacles stay in the list (flagged), so index j is the file's index.
      model.obstacles.resize(ov->size());
      for (size_t j = 0; j < ov->size(); ++j)
        valid.push_back(read_obstacle((*ov)[j], "obstacles[" + std::to_string(j) + "]", base_dir,
                                      err, model.obstacles[j]));
    }
  }
  // obstacle_field: generated cylinders appended to the obstacles (scene/obstacle_field.hpp); it
  // needs the snake's start for keep_clear.
  if (const json* fv = top.get("obstacle_field"); fv != nullptr && !fv->is_null() && geometry_ok) {
    valid.resize(model.obstacles.size(), false);
    expand_obstacle_field(*fv, "obstacle_field", model, start, model.obstacles, err);
    valid.resize(model.obstacles.size(), true);
  }
  check_on_slope(model, model.obstacles, valid, err);
  return valid;
}

void read_terrain_section(ObjectReader& top, const std::string& base_dir, Errors& err,
                          Model& model) {
  // terrain: default none (scene/scene_terrain.cpp).
  if (const json* tv = top.get("terrain"); tv != nullptr) {
    read_terrain(*tv, base_dir, model.ground_friction.max_mu(), model.terrain, err);
  }
}

}  // namespace snake::io
