#include "scene/scene_terrain.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "base/input_file.hpp"
#include "geometry/terrain_mesh.hpp"
#include "scene/mesh.hpp"
#include "scene/scene_limits.hpp"
#include "scene/scene_reader.hpp"

namespace snake::io {
namespace {

// Per piece: FCL's BVH holds ~500 bytes a triangle, so 2e6 (a 1000 x 1000 heightfield) is
// ~1 GB; a 3160 x 3160 heightfield (2e7) ran out of memory in the BVH build and segfaulted.
constexpr long kMaxTerrainTriangles = 2'000'000;

// Reads terrain[k] into `p`; returns whether it is valid. Its keys are read and reported like
// every other section's (scene/scene_reader.hpp).
bool read_piece(const json& value, const std::string& path, const std::string& base_dir,
                double default_friction, TerrainPiece& p, Errors& err) {
  if (!value.is_object()) {
    err.add(path, "must be an object");
    return false;
  }
  ObjectReader r(&value, path, err);
  const size_t errors_before = err.count();
  // A file named relative to the scene; false (reported) when it is not there.
  auto file = [&](std::string& out) {
    std::string name;
    bool present = false;
    if (!r.string("file", name, &present)) return false;
    if (!present) return r.fail("file", "required field missing");
    if (name.empty()) return r.fail("file", "must not be empty");
    return r.existing_file("file", name, base_dir, out);
  };
  std::string type;
  if (!r.require("type") || !r.string("type", type)) return false;
  p.friction = default_friction;
  r.number("friction", p.friction, Bound::NonNegative);
  if (type == "box") {
    p.type = TerrainPiece::Type::Box;
    r.require("center");
    r.vector<2>("center", p.center);
    if (r.require("size") && r.vector<3>("size", p.size) && !(p.size.array() > 0.0).all())
      r.fail("size", "every extent must be > 0");
    r.number("yaw_deg", p.yaw, Bound::Any, kDegToRad);
    r.finish();
    if (err.count() != errors_before) return false;
    geometry::triangulate_box(p);
    return true;
  }
  if (type == "heightfield") {
    p.type = TerrainPiece::Type::Heightfield;
    r.vector<2>("origin", p.origin);
    r.number("cell", p.cell, Bound::Positive);
    const bool file_ok = file(p.file);
    r.finish();
    if (!file_ok || err.count() != errors_before) return false;
    std::string error;
    if (!read_heightfield_csv(p.file, p.heights, p.rows, p.cols, error))
      return r.fail("file", error);
    if (2.0 * (p.rows - 1.0) * (p.cols - 1.0) > kMaxTerrainTriangles)
      return r.fail("file", "heightfield too large (more than " +
                                std::to_string(kMaxTerrainTriangles) + " triangles)");
    geometry::triangulate_heightfield(p);
    return true;
  }
  if (type == "mesh") {
    p.type = TerrainPiece::Type::Mesh;
    r.vector<3>("position", p.position);
    r.number("yaw_deg", p.yaw, Bound::Any, kDegToRad);
    r.number("scale", p.scale, Bound::Positive);
    const bool file_ok = file(p.file);
    r.finish();
    if (!file_ok || err.count() != errors_before) return false;
    TriMesh mesh;
    std::string error;
    if (!load_mesh(p.file, 1.0, mesh, error)) return r.fail("file", error);
    if (mesh.triangles.empty()) return r.fail("file", "mesh has no triangles");
    if (static_cast<long>(mesh.triangles.size()) > kMaxTerrainTriangles)
      return r.fail("file", "mesh too large");
    p.vertices = std::move(mesh.vertices);
    p.triangles = std::move(mesh.triangles);
    geometry::place_mesh(p);
    return true;
  }
  return r.fail("type",
                "unknown terrain type " + in_quotes(type) + " (expected mesh, heightfield, box)");
}

}  // namespace

bool read_heightfield_csv(const std::string& path, std::vector<double>& heights, int& rows,
                          int& cols, std::string& error) {
  // A regular file within the scene files' limit (a FIFO blocked, an 8 GB file was read).
  std::string text;
  if (!read_input_file(path, {kMaxSceneFileBytes, "heightfield files"}, text, error)) {
    error = path + ": " + error;
    return false;
  }
  std::istringstream in(text);
  heights.clear();
  rows = cols = 0;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    int n = 0;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double h = std::strtod(cell.c_str(), &end);  // a subnormal (1e-320) is a number
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (end == cell.c_str() || (end && *end != '\0') || !std::isfinite(h)) {
        error = path + ": line " + std::to_string(line_no) + ": not a number: \"" + cell + "\"";
        return false;
      }
      heights.push_back(h);
      ++n;
    }
    if (rows > 0 && n != cols) {
      error = path + ": line " + std::to_string(line_no) + ": " + std::to_string(n) +
              " values, expected " + std::to_string(cols);
      return false;
    }
    cols = n;
    ++rows;
  }
  if (rows < 2 || cols < 2) {
    error = path + ": a heightfield needs at least 2 rows and 2 columns";
    return false;
  }
  return true;
}

void read_terrain(const json& value, const std::string& base_dir, double default_friction,
                  std::vector<TerrainPiece>& out, Errors& err) {
  out.clear();
  if (value.is_null()) return;
  if (!value.is_array()) {
    err.add("terrain", "must be an array");
    return;
  }
  out.resize(value.size());
  for (std::size_t k = 0; k < value.size(); ++k)
    read_piece(value[k], "terrain[" + std::to_string(k) + "]", base_dir, default_friction, out[k],
               err);
}

}  // namespace snake::io
