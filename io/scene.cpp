// Scene files (../shared/contract.md) read with nlohmann::json into Model, Options, StartParams.
//
// Every problem becomes one line "<file>: <field>: <message>" and reading goes on, so one run
// reports all of them. File-level problems have no field: "<file>: cannot open file",
// "<file>: empty file", "<file>: line L, column C: invalid JSON: ...".
#include "io/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <system_error>

#include "engine/kinematics.hpp"
#include "io/gait_table.hpp"
#include "io/mesh.hpp"
#include "io/obstacle_field.hpp"
#include "io/scene_limits.hpp"
#include "io/scene_terrain.hpp"

namespace snake::io {
namespace {

// Bounds that keep a scene runnable: 10000 links is far beyond any snake robot, and 1e12 steps
// is years of wall time; larger values only arise from typos or fuzzing (they hung or ran out of
// memory before these bounds).
// The other limits (coordinates, counts, work, sample rate, iterations): io/scene_limits.hpp.
constexpr int kMaxLinks = 10000;

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

class Errors {
 public:
  Errors(std::string file, std::vector<std::string>& out, std::set<std::string>* keys = nullptr)
      : file_(std::move(file)), out_(out), keys_(keys) {}
  void add(const std::string& field, const std::string& message) {
    out_.push_back(file_ + ": " + field + ": " + message);
  }
  // Records a key path the loader looked up, indices as [] ("obstacles[3].radius" ->
  // "obstacles[].radius"): SceneLoad::keys.
  void consulted(const std::string& field) {
    if (keys_ == nullptr) return;
    std::string k;
    for (size_t i = 0; i < field.size(); ++i) {
      k += field[i];
      if (field[i] == '[') {
        while (i + 1 < field.size() && field[i + 1] != ']') ++i;
      }
    }
    keys_->insert(k);
  }
  void add_file(const std::string& message) { out_.push_back(file_ + ": " + message); }
  size_t count() const { return out_.size(); }

 private:
  std::string file_;
  std::vector<std::string>& out_;
  std::set<std::string>* keys_;
};

enum class Bound { Any, Positive, NonNegative };

// Reads one JSON object of the scene. Each getter marks its key as known and returns true
// when the key was absent (the default stays) or held a valid value; finish() reports the
// keys nobody asked for. A reader of an absent section (obj == nullptr) reads defaults only.
class ObjectReader {
 public:
  ObjectReader(const json* obj, std::string path, Errors& err)
      : obj_(obj), path_(std::move(path)), err_(err) {}

  std::string field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const std::string& path() const { return path_; }

  // The value of `key`, or nullptr when absent; marks the key as known.
  const json* get(const std::string& key) {
    known_.insert(key);
    err_.consulted(field(key));
    if (obj_ == nullptr) return nullptr;
    auto it = obj_->find(key);
    return it == obj_->end() ? nullptr : &*it;
  }

  bool number(const std::string& key, double& out, Bound bound, double factor = 1.0) {
    const json* v = get(key);
    if (v == nullptr) return true;
    if (!v->is_number()) return fail(key, "must be a number");
    const double x = v->get<double>();
    if (!std::isfinite(x)) return fail(key, "must be a finite number");
    if (bound == Bound::Positive && !(x > 0.0)) return fail(key, "must be > 0");
    if (bound == Bound::NonNegative && !(x >= 0.0)) return fail(key, "must be >= 0");
    out = x * factor;
    return true;
  }

  // A number (every link) or an array of `n` numbers (link 1 = tail first). `present` is set
  // when an array was given (then `per_link` holds it); each value is checked like number().
  bool number_or_links(const std::string& key, double& out, std::vector<double>& per_link, int n,
                       Bound bound) {
    const json* v = get(key);
    if (v == nullptr || v->is_number()) return number(key, out, bound);
    if (n <= 0 && v->is_array()) return true;  // snake.links is invalid (reported already)
    if (!v->is_array())
      return fail(
          key, "must be a number or an array of " + std::to_string(n) + " numbers (one per link)");
    if (v->size() != static_cast<size_t>(n))
      return fail(key, "must have " + std::to_string(n) +
                           " elements (one per link, snake.links), not " +
                           std::to_string(v->size()));
    std::vector<double> x(static_cast<size_t>(n));
    bool ok = true;
    for (size_t k = 0; k < v->size(); ++k) {
      const json& e = (*v)[k];
      const std::string f = field(key) + "[" + std::to_string(k) + "]";
      if (!e.is_number() || !std::isfinite(e.get<double>())) {
        err_.add(f, "must be a finite number");
        ok = false;
        continue;
      }
      x[k] = e.get<double>();
      if (bound == Bound::Positive && !(x[k] > 0.0)) {
        err_.add(f, "must be > 0");
        ok = false;
      } else if (bound == Bound::NonNegative && !(x[k] >= 0.0)) {
        err_.add(f, "must be >= 0");
        ok = false;
      }
    }
    if (ok) per_link = std::move(x);
    return ok;
  }

  bool integer(const std::string& key, int& out, int min,
               int max = std::numeric_limits<int>::max()) {
    const json* v = get(key);
    if (v == nullptr) return true;
    if (!v->is_number()) return fail(key, "must be an integer");
    double x = 0.0;
    if (v->is_number_unsigned()) {
      const std::uint64_t u = v->get<std::uint64_t>();
      x = u > static_cast<std::uint64_t>(std::numeric_limits<int>::max())
              ? static_cast<double>(std::numeric_limits<int>::max()) + 1.0
              : static_cast<double>(u);
    } else if (v->is_number_integer()) {
      x = static_cast<double>(v->get<std::int64_t>());
    } else {
      x = v->get<double>();
      if (!std::isfinite(x) || x != std::floor(x)) return fail(key, "must be an integer");
    }
    if (x < min) return fail(key, "must be >= " + std::to_string(min));
    if (x > max) return fail(key, "must be <= " + std::to_string(max));
    out = static_cast<int>(x);
    return true;
  }

  bool boolean(const std::string& key, bool& out) {
    const json* v = get(key);
    if (v == nullptr) return true;
    if (!v->is_boolean()) return fail(key, "must be true or false");
    out = v->get<bool>();
    return true;
  }

  // A string member; `present` tells whether it was there.
  bool string(const std::string& key, std::string& out, bool* present = nullptr) {
    const json* v = get(key);
    if (present != nullptr) *present = v != nullptr;
    if (v == nullptr) return true;
    if (!v->is_string()) return fail(key, "must be a string");
    out = v->get<std::string>();
    return true;
  }

  template <int N>
  bool vector(const std::string& key, Eigen::Matrix<double, N, 1>& out) {
    const json* v = get(key);
    if (v == nullptr) return true;
    const std::string what = "must be an array of " + std::to_string(N) + " numbers";
    if (!v->is_array() || v->size() != N) return fail(key, what);
    Eigen::Matrix<double, N, 1> x;
    for (int k = 0; k < N; ++k) {
      const json& e = (*v)[static_cast<size_t>(k)];
      if (!e.is_number()) return fail(key, what);
      x[k] = e.get<double>();
      if (!std::isfinite(x[k])) return fail(key, "must contain finite numbers only");
    }
    out = x;
    return true;
  }

  // A nested object: absent gives a reader of defaults; anything but an object is an error.
  ObjectReader object(const std::string& key, bool* ok = nullptr) {
    const json* v = get(key);
    if (ok != nullptr) *ok = true;
    if (v != nullptr && !v->is_object()) {
      err_.add(field(key), "must be an object");
      if (ok != nullptr) *ok = false;
      v = nullptr;
    }
    return ObjectReader(v, field(key), err_);
  }

  bool fail(const std::string& key, const std::string& message) {
    err_.add(field(key), message);
    return false;
  }

  void finish() const {
    if (obj_ == nullptr) return;
    for (auto it = obj_->begin(); it != obj_->end(); ++it)
      if (known_.count(it.key()) == 0) err_.add(field(it.key()), "unknown field");
  }

 private:
  const json* obj_;
  std::string path_;
  Errors& err_;
  std::set<std::string> known_;
};

// ---- 2D geometry for the "snake starts inside an obstacle" check -------------------------

using V2 = Eigen::Vector2d;

double cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

double point_segment_distance(const V2& p, const V2& a, const V2& b) {
  const V2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

bool segments_intersect(const V2& a, const V2& b, const V2& c, const V2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0) && d1 != 0 && d2 != 0) &&
         ((d3 > 0) != (d4 > 0) && d3 != 0 && d4 != 0);
}

double segment_segment_distance(const V2& a, const V2& b, const V2& c, const V2& d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

// Inside (or on) a convex polygon of either orientation with non-zero area.
bool inside_convex(const V2& p, const std::vector<V2>& poly) {
  bool pos = false, neg = false;
  for (size_t k = 0; k < poly.size(); ++k) {
    const double c = cross(poly[(k + 1) % poly.size()] - poly[k], p - poly[k]);
    pos = pos || c > 0;
    neg = neg || c < 0;
  }
  return !(pos && neg);
}

// Distance from segment ab to a filled convex polygon (0 when they overlap).
double segment_polygon_distance(const V2& a, const V2& b, const std::vector<V2>& poly) {
  double area2 = 0.0;
  for (size_t k = 0; k < poly.size(); ++k) area2 += cross(poly[k], poly[(k + 1) % poly.size()]);
  if (std::abs(area2) > 1e-18 && (inside_convex(a, poly) || inside_convex(b, poly))) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < poly.size(); ++k)
    d = std::min(d, segment_segment_distance(a, b, poly[k], poly[(k + 1) % poly.size()]));
  return d;
}

V2 rotate(double yaw, const V2& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return V2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

// Distance in the ground plane from the segment ab to obstacle `ob`'s footprint, or +inf when
// the obstacle cannot touch a snake lying in the height band [z_lo, z_hi].
// Cylinders are infinitely tall (paper, section II-A) and boxes are treated as vertical prisms
// of unlimited height (conservative). Meshes: exact footprint of all triangles, skipped when
// the mesh's z range misses the band.
double footprint_distance(const Obstacle& ob, const V2& a, const V2& b, double z_lo, double z_hi) {
  switch (ob.shape) {
    case Obstacle::Shape::Cylinder:
      return std::max(0.0, point_segment_distance(ob.center, a, b) - ob.radius);
    case Obstacle::Shape::Box: {
      const V2 h = 0.5 * ob.size.head<2>();
      std::vector<V2> poly;
      for (const V2& c :
           {V2(-h.x(), -h.y()), V2(h.x(), -h.y()), V2(h.x(), h.y()), V2(-h.x(), h.y())})
        poly.push_back(ob.center + rotate(ob.yaw, c));
      return segment_polygon_distance(a, b, poly);
    }
    case Obstacle::Shape::Mesh: {
      double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
      for (const Eigen::Vector3d& v : ob.mesh_vertices) {
        zmin = std::min(zmin, v.z());
        zmax = std::max(zmax, v.z());
      }
      if (zmax < z_lo || zmin > z_hi) return std::numeric_limits<double>::infinity();
      double d = std::numeric_limits<double>::infinity();
      std::vector<V2> tri(3);
      for (const Eigen::Vector3i& t : ob.mesh_triangles) {
        for (int k = 0; k < 3; ++k)
          tri[static_cast<size_t>(k)] =
              ob.center + rotate(ob.yaw, ob.mesh_vertices[static_cast<size_t>(t[k])].head<2>());
        d = std::min(d, segment_polygon_distance(a, b, tri));
        if (d == 0.0) break;
      }
      return d;
    }
  }
  return std::numeric_limits<double>::infinity();
}

// ---- sections ----------------------------------------------------------------------------

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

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
  auto require = [&](const std::string& key) {
    if (value.contains(key)) return true;
    r.fail(key, "required field missing");
    return false;
  };
  ok = require("center") && ok;
  ok = r.vector<2>("center", ob.center) && ok;
  ok = r.number("friction", ob.friction, Bound::NonNegative) && ok;
  if (ob.shape == Obstacle::Shape::Cylinder) {
    ok = require("radius") && ok;
    ok = r.number("radius", ob.radius, Bound::Positive) && ok;
  } else if (ob.shape == Obstacle::Shape::Box) {
    ok = require("size") && ok;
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
      fs::path p(file);
      if (p.is_relative()) p = fs::path(base_dir.empty() ? "." : base_dir) / p;
      std::error_code ec;
      fs::path abs = fs::absolute(p, ec);
      ob.mesh = (ec ? p : abs).lexically_normal().string();
      TriMesh mesh;
      std::string message;
      if (!fs::is_regular_file(ob.mesh, ec)) {
        ok = r.fail("file", "Unable to open file " + in_quotes(file)) && ok;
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

// Model::bodies from the per-link arrays read (empty: that key was one number, the model's
// scalar). No array, or arrays that give every link the same body: uniform links (the scalars;
// the paper's arithmetic).
void set_link_bodies(Model& model, const std::vector<double>& L, const std::vector<double>& L_SC,
                     const std::vector<double>& L_GS, const std::vector<double>& m,
                     const std::vector<double>& Theta1, const std::vector<double>& Theta3) {
  model.bodies.clear();
  if (L.empty() && L_SC.empty() && L_GS.empty() && m.empty() && Theta1.empty() && Theta3.empty())
    return;
  auto pick = [](const std::vector<double>& v, double uniform, int i) {
    return v.empty() ? uniform : v[static_cast<size_t>(i)];
  };
  std::vector<LinkBody> bodies(static_cast<size_t>(model.n));
  bool same = true;
  for (int i = 0; i < model.n; ++i) {
    LinkBody& b = bodies[static_cast<size_t>(i)];
    b.L = pick(L, model.link.L, i);
    b.L_SC = pick(L_SC, model.link.L_SC, i);
    b.L_GS = pick(L_GS, model.link.L_GS, i);
    b.m = pick(m, model.link.m, i);
    b.Theta1 = pick(Theta1, model.link.Theta1, i);
    b.Theta3 = pick(Theta3, model.link.Theta3, i);
    const LinkBody& f = bodies.front();
    same = same && b.L == f.L && b.L_SC == f.L_SC && b.L_GS == f.L_GS && b.m == f.m &&
           b.Theta1 == f.Theta1 && b.Theta3 == f.Theta3;
  }
  if (same && !bodies.empty()) {
    const LinkBody& f = bodies.front();
    model.link.L = f.L;
    model.link.L_SC = f.L_SC;
    model.link.L_GS = f.L_GS;
    model.link.m = f.m;
    model.link.Theta1 = f.Theta1;
    model.link.Theta3 = f.Theta3;
    return;
  }
  model.bodies = std::move(bodies);
}

// The snake of the contract's `start`: straight along the heading, link i (0-based, link n-1
// the head) centred at position + s_i heading (start_offsets: (i - (n-1)/2) L for uniform
// links), its axis at height + max L_SC. Reports every obstacle whose footprint comes closer
// than L_SC,i to some link's axis segment (S_R to S_F).
void check_start_overlap(const Model& model, const StartParams& start,
                         const std::vector<bool>& valid, Errors& err) {
  const V2 h(std::cos(start.heading), std::sin(start.heading));
  const std::vector<double> s_link = start_offsets(model);
  const double axis = start.height + model.max_radius();
  for (size_t j = 0; j < model.obstacles.size(); ++j) {
    if (!valid[j]) continue;
    for (int i = 0; i < model.n; ++i) {
      const LinkBody body = model.body(i);
      const double z_lo = axis - body.L_SC, z_hi = axis + body.L_SC;
      const V2 c = start.position + s_link[static_cast<size_t>(i)] * h;
      const V2 a = c - body.L_GS * h, b = c + body.L_GS * h;
      if (footprint_distance(model.obstacles[j], a, b, z_lo, z_hi) < body.L_SC) {
        err.add("obstacles[" + std::to_string(j) + "].center", "snake starts inside this obstacle");
        break;
      }
    }
  }
}

// Defaults that depend on the gait type (README, "Gaits"): sidewinding adds a vertical wave a
// quarter period behind the horizontal one; rolling bends every joint alike (no phase offset)
// in both planes a quarter period apart, so the bend turns about the snake's axis.
void apply_gait_defaults(GaitParams& gait) {
  constexpr double kQuarter = 90.0 * kDegToRad;
  if (gait.type == GaitParams::Type::Sidewinding) {
    gait.A_v = 15.0 * kDegToRad;
    gait.phi_v = kQuarter;
  } else if (gait.type == GaitParams::Type::Rolling) {
    gait.A_h = 10.0 * kDegToRad;
    gait.delta_h = 0.0;
    gait.phi_v = kQuarter;
  }
}

// gait: the type sets the defaults of the fields it uses (the vertical wave's, and rolling's
// zero phase offsets), then the fields are read over them.
void read_gait(const json* obj, const std::string& base_dir, int n, Errors& err, GaitParams& gait) {
  ObjectReader g(obj, "gait", err);
  std::string type;
  bool present = false;
  if (g.string("type", type, &present) && present) {
    if (type == "lateral_undulation") {
      gait.type = GaitParams::Type::LateralUndulation;
    } else if (type == "sidewinding") {
      gait.type = GaitParams::Type::Sidewinding;
    } else if (type == "rolling") {
      gait.type = GaitParams::Type::Rolling;
    } else if (type == "none") {
      gait.type = GaitParams::Type::None;
    } else if (type == "reference") {
      gait.type = GaitParams::Type::Reference;
    } else {
      g.fail("type", "unknown gait type " + in_quotes(type) +
                         " (expected lateral_undulation, sidewinding, rolling, none, reference)");
    }
  }
  apply_gait_defaults(gait);
  g.number("amplitude_deg", gait.A_h, Bound::Any, kDegToRad);
  g.number("frequency_deg_per_s", gait.omega_h, Bound::Any, kDegToRad);
  g.number("phase_offset_deg", gait.delta_h, Bound::Any, kDegToRad);
  g.number("direction_deg", gait.psi_h, Bound::Any, kDegToRad);
  g.number("ramp_time", gait.ramp_time, Bound::NonNegative);
  // The vertical wave's frequency and phase offset follow the horizontal one's unless given.
  gait.omega_v = gait.omega_h;
  gait.delta_v = gait.delta_h;
  if (gait.type == GaitParams::Type::Rolling) gait.A_v = gait.A_h;  // a circular bend by default
  g.number("vertical_amplitude_deg", gait.A_v, Bound::Any, kDegToRad);
  g.number("vertical_frequency_deg_per_s", gait.omega_v, Bound::Any, kDegToRad);
  g.number("vertical_phase_offset_deg", gait.delta_v, Bound::Any, kDegToRad);
  g.number("vertical_direction_deg", gait.psi_v, Bound::Any, kDegToRad);
  g.number("vertical_phase_deg", gait.phi_v, Bound::Any, kDegToRad);
  std::string file;
  bool file_present = false;
  const bool file_ok = g.string("file", file, &file_present);
  if (gait.type == GaitParams::Type::Reference) {
    if (!file_present) {
      g.fail("file", "required field missing (gait.type reference)");
    } else if (file_ok && file.empty()) {
      g.fail("file", "must not be empty");
    } else if (file_ok) {
      fs::path p(file);
      if (p.is_relative()) p = fs::path(base_dir.empty() ? "." : base_dir) / p;
      std::error_code ec;
      const fs::path abs = fs::absolute(p, ec);
      gait.file = (ec ? p : abs).lexically_normal().string();
      std::string message;
      if (!fs::is_regular_file(gait.file, ec))
        g.fail("file", "Unable to open file " + in_quotes(file));
      else if (!load_gait_table(gait.file, file, std::max(n - 1, 0), gait, message))
        g.fail("file", message);
    }
  } else if (file_present) {
    g.fail("file", "only for gait.type reference");
  }
  g.finish();
}

void read_scene(const json& root, const std::string& base_dir, Errors& err, Scene& scene) {
  Model& model = scene.model;
  Options& opt = scene.options;
  StartParams& start = scene.start;
  ObjectReader top(&root, "", err);

  // Optional free text describing the scene (beyond the contract; ignored).
  std::string description;
  top.string("description", description);

  // snake: geometry and inertia of the (uniform) links, and where it starts.
  bool geometry_ok = true;
  {
    ObjectReader s = top.object("snake", &geometry_ok);
    const bool links_ok = s.integer("links", model.n, 1, kMaxLinks);
    geometry_ok = links_ok && geometry_ok;
    // Each body key: a number (every link) or an array of n (per-link bodies, beyond the paper).
    std::vector<double> L, L_SC, L_GS, m, Theta1, Theta3;
    const int n = links_ok ? model.n : 0;
    geometry_ok =
        s.number_or_links("link_length", model.link.L, L, n, Bound::Positive) && geometry_ok;
    geometry_ok =
        s.number_or_links("radius", model.link.L_SC, L_SC, n, Bound::Positive) && geometry_ok;
    geometry_ok = s.number_or_links("half_length", model.link.L_GS, L_GS, n, Bound::NonNegative) &&
                  geometry_ok;
    geometry_ok = s.number_or_links("mass", model.link.m, m, n, Bound::Positive) && geometry_ok;
    s.number_or_links("inertia_transverse", model.link.Theta1, Theta1, n, Bound::Positive);
    s.number_or_links("inertia_axial", model.link.Theta3, Theta3, n, Bound::Positive);
    set_link_bodies(model, L, L_SC, L_GS, m, Theta1, Theta3);
    bool start_ok = true;
    ObjectReader st = s.object("start", &start_ok);
    geometry_ok = start_ok && geometry_ok;
    geometry_ok = st.vector<2>("position", start.position) && geometry_ok;
    geometry_ok = st.number("heading_deg", start.heading, Bound::Any, kDegToRad) && geometry_ok;
    geometry_ok = st.number("height", start.height, Bound::Any) && geometry_ok;
    st.vector<3>("velocity", start.velocity);
    st.finish();
    s.finish();
  }

  // control: PD gains of eqs. (61)-(62).
  {
    ObjectReader c = top.object("control");
    c.number("kp_h", model.control.K_hp, Bound::NonNegative);
    c.number("kd_h", model.control.K_hd, Bound::NonNegative);
    c.number("kp_v", model.control.K_vp, Bound::NonNegative);
    c.number("kd_v", model.control.K_vd, Bound::NonNegative);
    c.finish();
  }

  // gait: eq. (63) and the vertical wave, or a table (io/gait_table.hpp).
  {
    const json* gv = top.get("gait");
    read_gait(gv != nullptr && gv->is_object() ? gv : nullptr, base_dir, model.n, err, model.gait);
    if (gv != nullptr && !gv->is_object()) err.add("gait", "must be an object");
  }

  // ground (contract): absent, it is the paper's ground, the plane z = 0 with friction mu_T =
  // 0.05; an object gives its fields; null means no ground at all.
  {
    const json* gv = top.get("ground");
    model.has_ground = gv == nullptr || !gv->is_null();
    if (gv != nullptr && !gv->is_null() && !gv->is_object()) {
      err.add("ground", "must be an object or null");
      model.has_ground = false;
    } else if (model.has_ground) {
      ObjectReader g(gv, "ground", err);  // gv == nullptr: the defaults
      g.number("friction", model.mu_T, Bound::NonNegative);
      double slope = 0.0, downhill = 0.0;
      if (g.number("slope_deg", slope, Bound::NonNegative) && !(slope < 90.0)) {
        g.fail("slope_deg", "must be < 90");
        slope = 0.0;
      }
      g.number("downhill_deg", downhill, Bound::Any);
      set_ground_slope(model, slope * kDegToRad, downhill * kDegToRad);
      // Anisotropic friction: friction_along and friction_across, both or neither, not with
      // friction (the ellipse's semi-axes; each > 0).
      const bool along = g.get("friction_along") != nullptr,
                 across = g.get("friction_across") != nullptr;
      if (along || across) {
        const bool ok_a = g.number("friction_along", model.mu_along, Bound::Positive);
        const bool ok_c = g.number("friction_across", model.mu_across, Bound::Positive);
        if (!along)
          g.fail("friction_along", "must be given with ground.friction_across");
        else if (!across)
          g.fail("friction_across", "must be given with ground.friction_along");
        else if (g.get("friction") != nullptr)
          g.fail("friction", "not together with ground.friction_along and friction_across");
        else if (ok_a && ok_c)
          model.anisotropic = true;
      }
      g.finish();
    }
  }

  // simulation: time span, output rate, gravity and stepper extras.
  {
    ObjectReader s = top.object("simulation");
    const bool duration_ok = s.number("duration", opt.duration, Bound::Positive);
    const bool dt_ok = s.number("dt", opt.dt, Bound::Positive);
    if (duration_ok && dt_ok && opt.dt > opt.duration)
      s.fail("dt", "must be <= simulation.duration");
    s.number("sample_rate", opt.sample_rate, Bound::Positive);
    s.vector<3>("gravity", model.gravity);
    s.number("activation_tol", opt.activation_tol, Bound::NonNegative);
    s.boolean("predictive_contacts", opt.predictive_contacts);
    s.number("max_correction_speed", opt.max_correction_speed, Bound::Positive);
    s.number("contact_slop", opt.contact_slop, Bound::NonNegative);
    s.boolean("joint_projection", opt.joint_projection);
    s.integer("joint_projection_iterations", opt.joint_projection_iterations, 0);
    s.number("obstacle_margin", opt.obstacle_margin, Bound::NonNegative);
    s.number("terrain_margin", opt.terrain_margin, Bound::NonNegative);
    s.number("stick_velocity", opt.stick_velocity, Bound::Positive);
    s.number("impact_velocity", opt.impact_velocity, Bound::Positive);
    s.integer("stop_unconverged_steps", opt.stop_unconverged_steps, 1);
    s.number("stop_joint_gap", opt.stop_joint_gap, Bound::Positive);
    s.number("stop_penetration", opt.stop_penetration, Bound::Positive);
    s.finish();
  }

  // solver: prox parameters and iteration limits of section VI.
  {
    ObjectReader s = top.object("solver");
    s.number("r_N", opt.r_N, Bound::Positive);
    s.number("r_H", opt.r_H, Bound::Positive);
    s.number("r_T", opt.r_T, Bound::Positive);
    s.number("tolerance", opt.tolerance, Bound::Positive);
    s.integer("max_iterations", opt.max_iterations, 1);
    s.integer("max_fallback_iterations", opt.max_fallback_iterations, 0);
    std::string point;
    bool present = false;
    if (s.string("friction_point", point, &present) && present) {
      if (point == "sphere_centre") {
        opt.friction_point = FrictionPoint::SphereCentre;
      } else if (point == "contact_point") {
        opt.friction_point = FrictionPoint::ContactPoint;
      } else {
        s.fail("friction_point", "unknown friction point " + in_quotes(point) +
                                     " (expected sphere_centre, contact_point)");
      }
    }
    s.finish();
  }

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
    expand_obstacle_field(*fv, "obstacle_field", model, start, model.obstacles,
                          [&err](const std::string& f, const std::string& m) { err.add(f, m); });
    valid.resize(model.obstacles.size(), true);
  }
  // terrain: default none (io/scene_terrain.cpp).
  if (const json* tv = top.get("terrain"); tv != nullptr) {
    FieldErrors terrain_errors;
    read_terrain(*tv, base_dir, model.mu_T, model.terrain, terrain_errors);
    for (const auto& [f, message] : terrain_errors) err.add(f, message);
  }
  top.finish();

  if (geometry_ok && model.has_ground && start.height < 0.0)
    err.add("snake.start.height", "snake starts below the ground");
  // Issue 18: the limits that keep the scene runnable (io/scene_limits.hpp).
  const std::size_t before_limits = err.count();
  for (const auto& [field, message] : check_scene_limits(scene)) err.add(field, message);
  if (geometry_ok && err.count() == before_limits) check_start_overlap(model, start, valid, err);
}

// A parser callback that finds keys given twice in one object, as field paths
// ("snake.radius", "obstacles[2].center").
struct DuplicateKeys {
  struct Frame {
    bool object = true;
    std::set<std::string> keys;
    std::string key;  // objects: the key being read
    int index = -1;   // arrays: the element being read
  };
  std::vector<Frame> stack;
  std::vector<std::string> found;

  void element() {  // a value starts inside the innermost container
    if (!stack.empty() && !stack.back().object) ++stack.back().index;
  }
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        element();
        stack.push_back(Frame{});
        break;
      case json::parse_event_t::array_start:
        element();
        stack.push_back(Frame{false, {}, {}, -1});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!stack.empty()) stack.pop_back();
        break;
      case json::parse_event_t::key:
        if (!stack.empty() && parsed.is_string()) {
          stack.back().key = parsed.get<std::string>();
          if (!stack.back().keys.insert(stack.back().key).second) found.push_back(path_of_key());
        }
        break;
      case json::parse_event_t::value:
        element();
        break;
    }
    return true;
  }
  std::string path_of_key() const {
    const std::string key = stack.back().key;
    std::string p;
    for (size_t k = 1; k < stack.size(); ++k) {
      const Frame& parent = stack[k - 1];
      if (parent.object)
        p += (p.empty() ? "" : ".") + parent.key;
      else
        p += "[" + std::to_string(parent.index) + "]";
    }
    return p.empty() ? key : p + "." + key;
  }
};

// Warnings for a valid scene that is likely not what was meant (SceneLoad::warnings).
std::vector<std::string> scene_warnings_impl(const Scene& scene, const std::string& name) {
  std::vector<std::string> w;
  const Model& m = scene.model;
  const Options& o = scene.options;
  // A tilted gravity on a flat ground is a slope of tan(theta) = |g_xy| / |g_z|: with less
  // friction than that, nothing can stand still on it (the snake slides downhill).
  const double g_xy = m.gravity.head<2>().norm(), g_z = -m.gravity.z();
  if (m.has_ground && g_xy > 0.0 && g_z > 0.0 && m.mu_T < g_xy / g_z) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "ground.friction %.4g is below the slope of the tilted gravity "
                  "(|g_xy| / |g_z| = %.4g, %.3g deg): the snake slides downhill",
                  m.mu_T, g_xy / g_z, std::atan2(g_xy, g_z) / kDegToRad);
    w.push_back(name + ": simulation.gravity: " + buf);
  }
  const double limit = pd_stability_dt(m);
  if (o.dt > limit) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "dt = %.4g s is above the stability limit %.3g s of the PD joint control "
                  "(README, \"Time step\"): expect the run to blow up",
                  o.dt, limit);
    w.push_back(name + ": simulation.dt: " + buf);
  }
  return w;
}

// Line and column (1-based) of a 0-based byte offset into text.
std::string line_column(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  size_t line = 1, column = 1;
  for (size_t k = 0; k < offset; ++k) {
    if (text[k] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's message without its "[json.exception...] parse error at line L, column C: ".
std::string parse_message(const std::string& what) {
  size_t p = what.find("parse error");
  if (p != std::string::npos) {
    const size_t colon = what.find(": ", p);
    if (colon != std::string::npos) return what.substr(colon + 2);
  }
  p = what.find("] ");
  return p == std::string::npos ? what : what.substr(p + 2);
}

}  // namespace

double pd_stability_dt(const Model& m) {
  // The fastest mode of the chain: neighbouring links turning in opposite senses about their
  // own centres (the joints then do not move), inertia Theta_1 each. Each link sits between two
  // joints: stiffness w2 = 4 K_p / Theta_1; the damping of (61)-(62) acts on one link's own
  // rate, with the neighbour's in opposite sense: c = 2 K_d / Theta_1. The midpoint step with
  // the torques at (q_M, u_A) is stable for x'' = -c x' - w2 x while c dt + w2 dt^2 / 2 < 2.
  // Per-link bodies: the lightest link's Theta_1 (its mode is the fastest).
  double Theta1 = m.link.Theta1;
  if (!m.uniform()) {
    Theta1 = m.body(0).Theta1;
    for (int i = 1; i < m.n; ++i) Theta1 = std::min(Theta1, m.body(i).Theta1);
  }
  auto limit = [&](double kp, double kd) {
    const double c = 2.0 * kd / Theta1, w2 = 4.0 * kp / Theta1;
    if (w2 > 0.0) return (-c + std::sqrt(c * c + 4.0 * w2)) / w2;
    return c > 0.0 ? 2.0 / c : std::numeric_limits<double>::infinity();
  };
  return std::min(limit(m.control.K_hp, m.control.K_hd), limit(m.control.K_vp, m.control.K_vd));
}

std::vector<std::string> scene_warnings(const Scene& scene, const std::string& name) {
  return scene_warnings_impl(scene, name);
}

SceneLoad parse_scene(const std::string& text, const std::string& name,
                      const std::string& base_dir) {
  return parse_scene(text, name, base_dir, SceneEdit());
}

SceneLoad parse_scene(const std::string& text, const std::string& name, const std::string& base_dir,
                      const SceneEdit& edit) {
  SceneLoad result;
  Errors err(name, result.errors, &result.keys);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    err.add_file("empty file");
    return result;
  }
  json root;
  DuplicateKeys duplicates;
  try {
    root = json::parse(text, std::ref(duplicates));
  } catch (const json::parse_error& e) {
    // e.byte counts the characters read, the offending one included.
    err.add_file(line_column(text, e.byte > 0 ? e.byte - 1 : 0) +
                 ": invalid JSON: " + parse_message(e.what()));
    return result;
  } catch (const json::exception& e) {
    // Number overflow (e.g. 1e400): nlohmann quotes the literal; locate it for the user.
    std::string message = parse_message(e.what());
    const size_t q1 = message.find('\''), q2 = message.rfind('\'');
    size_t at = std::string::npos;
    if (q1 != std::string::npos && q2 > q1) at = text.find(message.substr(q1 + 1, q2 - q1 - 1));
    err.add_file((at == std::string::npos ? std::string() : line_column(text, at) + ": ") +
                 "invalid JSON: " + message);
    return result;
  }
  if (!root.is_object()) {
    err.add_file("the scene must be a JSON object");
    return result;
  }
  if (edit) edit(root, result.errors);
  result.scene.path = name;
  // nlohmann keeps the last of two equal keys; a key given twice is almost always a mistake.
  for (const std::string& d : duplicates.found)
    err.add(d, "given more than once in the same object (only one may stay)");
  read_scene(root, base_dir, err, result.scene);
  result.ok = result.errors.empty();
  if (result.ok) result.warnings = scene_warnings_impl(result.scene, name);
  return result;
}

SceneLoad load_scene(const std::string& path) { return load_scene(path, SceneEdit()); }

SceneLoad load_scene(const std::string& path, const SceneEdit& edit) {
  std::string text, error;
  if (!read_scene_file(path, text, error)) {  // at most 64 MB (io/scene_limits.hpp)
    SceneLoad result;
    result.errors.push_back(path + ": " + error);
    return result;
  }
  return parse_scene(text, path, fs::path(path).parent_path().string(), edit);
}

}  // namespace snake::io
