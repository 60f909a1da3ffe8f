// The scene's obstacles (cylinders, boxes, convex meshes), the generated obstacle_field, and
// the terrain pieces (io/scene_terrain.cpp).
#include "io/mesh.hpp"
#include "io/obstacle_field.hpp"
#include "io/scene_sections.hpp"
#include "io/scene_terrain.hpp"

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
  // obstacle_field: generated cylinders appended to the obstacles (io/obstacle_field.hpp); it
  // needs the snake's start for keep_clear.
  if (const json* fv = top.get("obstacle_field"); fv != nullptr && !fv->is_null() && geometry_ok) {
    valid.resize(model.obstacles.size(), false);
    expand_obstacle_field(*fv, "obstacle_field", model, start, model.obstacles, err);
    valid.resize(model.obstacles.size(), true);
  }
  return valid;
}

void read_terrain_section(ObjectReader& top, const std::string& base_dir, Errors& err,
                          Model& model) {
  // terrain: default none (io/scene_terrain.cpp).
  if (const json* tv = top.get("terrain"); tv != nullptr) {
    read_terrain(*tv, base_dir, model.ground_friction.max_mu(), model.terrain, err);
  }
}

}  // namespace snake::io
