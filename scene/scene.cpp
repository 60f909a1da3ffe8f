// Scene files (README.md, "Scene files") read with nlohmann::json into Model, Options, StartParams.
//
// Every problem becomes one line "<file>: <field>: <message>" and reading goes on, so one run
// reports all of them. File-level problems have no field: "<file>: cannot open file",
// "<file>: empty file", "<file>: line L, column C: invalid JSON: ...". The sections are read
// by scene/scene_sections.hpp's functions, each in its own file, with scene/scene_reader.hpp's
// reader.
#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>

#include "scene/scene_limits.hpp"
#include "scene/scene_reader.hpp"
#include "scene/scene_sections.hpp"

namespace snake::io {
namespace {

namespace fs = std::filesystem;

// The scene's sections in the file's order; then the checks that need all of them.
void read_scene(const json& root, const std::string& base_dir, Errors& err, Scene& scene) {
  Model& model = scene.model;
  Options& opt = scene.options;
  StartParams& start = scene.start;
  ObjectReader top(&root, "", err);

  // Optional free text describing the scene (beyond the contract; ignored).
  std::string description;
  top.string("description", description);
  // Written into a run folder's scene.json by snakesim.run with a controller (sim/run_dir.cpp).
  if (top.get("external_controller") != nullptr) {
    ObjectReader ec = top.object("external_controller");
    std::string kind, note;
    ec.string("kind", kind);
    ec.string("name", scene.external_controller);
    ec.string("note", note);
    ec.finish();
    if (scene.external_controller.empty()) scene.external_controller = "unnamed";
  }

  const bool geometry_ok = read_snake(top, model, start);
  read_control(top, model.control);
  read_gait(top, base_dir, model.n, err, model.gait);
  read_ground(top, err, model);
  read_simulation(top, opt, model);
  read_solver(top, opt.step);
  const std::vector<bool> valid = read_obstacles(top, base_dir, geometry_ok, start, err, model);
  read_terrain_section(top, base_dir, err, model);
  top.finish();

  if (geometry_ok && model.has_ground && start.height < 0.0)
    err.add("snake.start.height", "snake starts below the ground");
  // Issue 18: the limits that keep the scene runnable (scene/scene_limits.hpp).
  const std::size_t before_limits = err.count();
  for (const auto& [field, message] : check_scene_limits(scene)) err.add(field, message);
  if (geometry_ok && err.count() == before_limits) check_start_overlap(model, start, valid, err);
}

// A SAX handler that finds keys given twice in one object, as field paths ("snake.radius",
// "obstacles[2].center"), in one linear pass over a text already known to be valid JSON. (The
// parser callback of nlohmann 3.11 would do it while parsing, but its DOM builder then scans the
// whole parent array after every object: 72000 obstacles took a second, 50 s under ASan.)
struct DuplicateKeys : nlohmann::json_sax<json> {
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
  bool scalar() {
    element();
    return true;
  }
  bool null() override { return scalar(); }
  bool boolean(bool) override { return scalar(); }
  bool number_integer(number_integer_t) override { return scalar(); }
  bool number_unsigned(number_unsigned_t) override { return scalar(); }
  bool number_float(number_float_t, const string_t&) override { return scalar(); }
  bool string(string_t&) override { return scalar(); }
  bool binary(binary_t&) override { return scalar(); }
  bool start_object(std::size_t) override {
    element();
    stack.push_back(Frame{});
    return true;
  }
  bool key(string_t& k) override {
    if (stack.empty()) return true;
    stack.back().key = k;
    if (!stack.back().keys.insert(k).second) found.push_back(path_of_key());
    return true;
  }
  bool end_object() override {
    if (!stack.empty()) stack.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    element();
    stack.push_back(Frame{false, {}, {}, -1});
    return true;
  }
  bool end_array() override {
    if (!stack.empty()) stack.pop_back();
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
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
  if (!scene.external_controller.empty())
    w.push_back(name +
                ": external_controller: this scene comes from a run whose joints an "
                "external controller (" +
                scene.external_controller + ") drove; running it uses the scene's gait instead");
  const Model& m = scene.model;
  const Options& o = scene.options;
  // The slope the snake lies on: the angle between gravity and the ground's normal n (a tilted
  // gravity on the flat ground, an inclined plane, or both), tan(theta) = |g_t| / g_n. With a
  // ground law whose largest coefficient is below it, nothing can stand still on it (the snake
  // slides downhill). The warning names the keys in force: the field that makes the slope and
  // the friction keys of the law.
  const Vec3 n = m.ground_frame.col(2);
  const double g_n = -m.gravity.dot(n), g_t = (m.gravity + g_n * n).norm();
  const FrictionLaw& law = m.ground_friction;
  if (m.has_ground && g_t > 0.0 && g_n > 0.0 && law.max_mu() < g_t / g_n) {
    const bool plane = m.ground_slope != 0.0, tilted = m.gravity.head<2>().norm() > 0.0;
    char friction[200];
    if (law.scales())
      std::snprintf(friction, sizeof friction,
                    "ground.friction_forward %.4g, ground.friction_backward %.4g and "
                    "ground.friction_across %.4g are",
                    law.mu_along, law.mu_backward, law.mu_across);
    else if (law.anisotropic())
      std::snprintf(friction, sizeof friction,
                    "ground.friction_along %.4g and ground.friction_across %.4g are", law.mu_along,
                    law.mu_across);
    else
      std::snprintf(friction, sizeof friction, "ground.friction %.4g is", law.mu_T);
    const char* what = plane && tilted ? "the inclined plane under the tilted gravity"
                       : plane         ? "the inclined plane"
                                       : "the tilted gravity";
    char buf[448];
    std::snprintf(buf, sizeof buf,
                  "%s below the slope of %s (|g_t| / g_n = %.4g, %.3g deg): the snake slides "
                  "downhill",
                  friction, what, g_t / g_n, std::atan2(g_t, g_n) / kDegToRad);
    w.push_back(name + (plane ? ": ground.slope_deg: " : ": simulation.gravity: ") + buf);
  }
  const double limit = pd_stability_dt(m);
  if (m.n > 1 && o.step.dt > limit) {  // no joint, no PD control to destabilise
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "dt = %.4g s is above the stability limit %.3g s of the PD joint control "
                  "(README, \"Time step\"): expect the run to blow up",
                  o.step.dt, limit);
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
  // With control.implicit_damping the damping is taken at the step's end velocity
  // (engine/joint_damping.hpp) and only the stiffness stays explicit: the same step is then
  // stable while w2 dt^2 / 2 - c dt < 2 (the Jury conditions of its 2x2 map), dt < (c +
  // sqrt(c^2 + 4 w2)) / w2; c = 2 K_d / Theta_1 is the smaller damping of the two modes of
  // `body` and `joint`, so the limit holds for both.
  // Per-link bodies: the lightest link's Theta_1 (its mode is the fastest).
  double Theta1 = m.link.Theta1;
  if (!m.uniform()) {
    Theta1 = m.body(0).Theta1;
    for (int i = 1; i < m.n; ++i) Theta1 = std::min(Theta1, m.body(i).Theta1);
  }
  auto limit = [&](double kp, double kd) {
    const double c = 2.0 * kd / Theta1, w2 = 4.0 * kp / Theta1;
    if (m.control.implicit_damping)
      return w2 > 0.0 ? (c + std::sqrt(c * c + 4.0 * w2)) / w2
                      : std::numeric_limits<double>::infinity();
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
  try {
    root = json::parse(text);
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
  // nlohmann keeps the last of two equal keys; a key given twice is almost always a mistake.
  // Read before the edit, as the file has them.
  DuplicateKeys duplicates;
  json::sax_parse(text, &duplicates);
  if (edit) edit(root, result.errors);
  result.scene.path = name;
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
  if (!read_scene_file(path, text, error)) {  // at most 64 MB (scene/scene_limits.hpp)
    SceneLoad result;
    result.errors.push_back(path + ": " + error);
    return result;
  }
  return parse_scene(text, path, fs::path(path).parent_path().string(), edit);
}

}  // namespace snake::io
