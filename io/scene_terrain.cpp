#include "io/scene_terrain.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "geometry/terrain_mesh.hpp"
#include "io/mesh.hpp"

namespace snake::io {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr long kMaxTerrainTriangles = 20'000'000;  // per piece: beyond this memory runs out

// A small reader of one piece's fields (the scene's own reader is private to scene.cpp).
struct PieceReader {
  const json& obj;
  std::string path;
  FieldErrors& errors;
  std::set<std::string> known;

  std::string field(const std::string& key) const { return path + "." + key; }
  bool fail(const std::string& key, const std::string& msg) {
    errors.emplace_back(field(key), msg);
    return false;
  }
  const json* get(const std::string& key) {
    known.insert(key);
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  bool number(const std::string& key, double& out, bool positive, bool required = false) {
    const json* v = get(key);
    if (!v) return required ? fail(key, "required field missing") : true;
    if (!v->is_number() || !std::isfinite(v->get<double>()))
      return fail(key, "must be a finite number");
    const double x = v->get<double>();
    if (positive && !(x > 0.0)) return fail(key, "must be > 0");
    if (!positive && key == "friction" && !(x >= 0.0)) return fail(key, "must be >= 0");
    out = x;
    return true;
  }
  template <int N>
  bool vector(const std::string& key, Eigen::Matrix<double, N, 1>& out, bool required,
              bool positive = false) {
    const json* v = get(key);
    if (!v) return required ? fail(key, "required field missing") : true;
    const std::string what = "must be an array of " + std::to_string(N) + " numbers";
    if (!v->is_array() || v->size() != N) return fail(key, what);
    for (int k = 0; k < N; ++k) {
      const json& e = (*v)[static_cast<std::size_t>(k)];
      if (!e.is_number() || !std::isfinite(e.get<double>())) return fail(key, what);
      if (positive && !(e.get<double>() > 0.0)) return fail(key, "must be > 0");
      out[k] = e.get<double>();
    }
    return true;
  }
  bool file(const std::string& key, const std::string& base_dir, std::string& out) {
    const json* v = get(key);
    if (!v) return fail(key, "required field missing");
    if (!v->is_string() || v->get<std::string>().empty()) return fail(key, "must be a file name");
    fs::path p(v->get<std::string>());
    if (p.is_relative()) p = fs::path(base_dir) / p;
    std::error_code ec;
    const fs::path abs = fs::absolute(p, ec);
    out = (ec ? p : abs).lexically_normal().string();
    if (!fs::is_regular_file(out, ec)) return fail(key, "cannot open file " + out);
    return true;
  }
  void finish() {
    for (auto it = obj.begin(); it != obj.end(); ++it)
      if (!known.count(it.key())) errors.emplace_back(field(it.key()), "unknown field");
  }
};

bool read_piece(const json& value, const std::string& path, const std::string& base_dir,
                double default_friction, TerrainPiece& p, FieldErrors& errors) {
  if (!value.is_object()) {
    errors.emplace_back(path, "must be an object");
    return false;
  }
  PieceReader r{value, path, errors, {}};
  const json* tv = r.get("type");
  if (!tv) return r.fail("type", "required field missing");
  const std::string type = tv->is_string() ? tv->get<std::string>() : "";
  bool ok = true;
  p.friction = default_friction;
  ok = r.number("friction", p.friction, false) && ok;
  if (type == "box") {
    p.type = TerrainPiece::Type::Box;
    double yaw_deg = 0.0;
    ok = r.vector<2>("center", p.center, true) && ok;
    ok = r.vector<3>("size", p.size, true, true) && ok;
    ok = r.number("yaw_deg", yaw_deg, false) && ok;
    p.yaw = yaw_deg * kDegToRad;
    r.finish();
    if (ok) geometry::triangulate_box(p);
    return ok;
  }
  if (type == "heightfield") {
    p.type = TerrainPiece::Type::Heightfield;
    ok = r.vector<2>("origin", p.origin, false) && ok;
    ok = r.number("cell", p.cell, true, true) && ok;
    ok = r.file("file", base_dir, p.file) && ok;
    r.finish();
    if (!ok) return false;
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
    double yaw_deg = 0.0;
    ok = r.vector<3>("position", p.position, false) && ok;
    ok = r.number("yaw_deg", yaw_deg, false) && ok;
    ok = r.number("scale", p.scale, true) && ok;
    ok = r.file("file", base_dir, p.file) && ok;
    p.yaw = yaw_deg * kDegToRad;
    r.finish();
    if (!ok) return false;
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
  r.fail("type", "unknown terrain type \"" + type + "\" (expected mesh, heightfield, box)");
  return false;
}

}  // namespace

bool read_heightfield_csv(const std::string& path, std::vector<double>& heights, int& rows,
                          int& cols, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot open file " + path;
    return false;
  }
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
      const double h = std::strtod(cell.c_str(), &end);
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
                  std::vector<TerrainPiece>& out, FieldErrors& errors) {
  out.clear();
  if (value.is_null()) return;
  if (!value.is_array()) {
    errors.emplace_back("terrain", "must be an array");
    return;
  }
  out.resize(value.size());
  for (std::size_t k = 0; k < value.size(); ++k)
    read_piece(value[k], "terrain[" + std::to_string(k) + "]", base_dir, default_friction, out[k],
               errors);
}

}  // namespace snake::io
