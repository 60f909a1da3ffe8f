// A run folder -> the replay page's data object (render/replay.hpp has the layout).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "figures/plot_data.hpp"
#include "render/render_scene.hpp"
#include "render/replay.hpp"
#include "render/replay_internal.hpp"
#include "scene/scene.hpp"

namespace snake::render {
namespace {

using nlohmann::json;

template <class T>
std::string b64(const std::vector<T>& v) {
  return base64(v.data(), v.size() * sizeof(T));
}

json rgb(const Color& c) { return json::array({c.x(), c.y(), c.z()}); }
json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// The trajectory's rows as states (q only) and times.
bool read_states(const std::string& path, int n, std::vector<State>& states, std::string& error) {
  io::CsvTable tab;
  if (!io::read_csv_table(path, tab, error)) return false;
  const int it = tab.column("t");
  if (it < 0) {
    error = path + ": no column t";
    return false;
  }
  std::vector<int> cols;  // x_i, y_i, z_i, e0_i .. e3_i for i = 1..n
  for (int i = 1; i <= n; ++i)
    for (const char* c : {"x_", "y_", "z_", "e0_", "e1_", "e2_", "e3_"}) {
      const int k = tab.column(c + std::to_string(i));
      if (k < 0) {
        error = path + ": no column " + c + std::to_string(i) + " (the scene has " +
                std::to_string(n) + " links)";
        return false;
      }
      cols.push_back(k);
    }
  if (tab.column("x_" + std::to_string(n + 1)) >= 0) {
    error = path + ": more links than the scene's " + std::to_string(n);
    return false;
  }
  if (tab.rows.empty()) {
    error = path + ": no rows";
    return false;
  }
  states.resize(tab.rows.size());
  for (std::size_t r = 0; r < tab.rows.size(); ++r) {
    State& s = states[r];
    s.q.resize(7 * n);
    bool ok = io::csv_number(tab.rows[r], it, s.t);
    for (int k = 0; k < 7 * n && ok; ++k) ok = io::csv_number(tab.rows[r], cols[k], s.q[k]);
    if (!ok || !std::isfinite(s.t) || !s.q.allFinite()) {
      error = path + ": line " + std::to_string(r + 2) + ": not a finite number";
      return false;
    }
  }
  return true;
}

// contacts.csv grouped by the trajectory sample of the same (nearest) time.
bool read_contacts(const std::string& path, const std::vector<float>& t, json& out, long& count,
                   std::string& error) {
  io::CsvTable tab;
  if (!io::read_csv_table(path, tab, error)) return false;
  const char* names[] = {"t",  "target", "x",  "y",    "z",    "nx",
                         "ny", "nz",     "fn", "ft_x", "ft_y", "ft_z"};
  int c[12];
  for (int k = 0; k < 12; ++k)
    if ((c[k] = tab.column(names[k])) < 0) {
      error = path + ": no column " + names[k];
      return false;
    }
  const int imode = tab.column("mode");
  struct Row {
    std::uint32_t sample;
    float p[3], f[3];
    std::uint8_t kind;
  };
  std::vector<Row> rows;
  rows.reserve(tab.rows.size());
  for (std::size_t r = 0; r < tab.rows.size(); ++r) {
    const auto& row = tab.rows[r];
    if (imode >= 0 && row[std::size_t(imode)] == "open") continue;  // no force to draw
    double v[12] = {};
    for (int k = 0; k < 12; ++k)
      if (k != 1 && !io::csv_number(row, c[k], v[k])) {
        error =
            path + ": line " + std::to_string(r + 2) + ": column " + names[k] + ": not a number";
        return false;
      }
    const std::string& target = row[std::size_t(c[1])];
    Row x;
    x.kind = target.rfind("obstacle_", 0) == 0 ? 1 : target.rfind("terrain_", 0) == 0 ? 2 : 0;
    const auto it = std::lower_bound(t.begin(), t.end(), float(v[0]) - 1e-6f);
    x.sample =
        std::uint32_t(std::min<std::ptrdiff_t>(it - t.begin(), std::ptrdiff_t(t.size()) - 1));
    for (int k = 0; k < 3; ++k) {
      x.p[k] = float(v[2 + k]);
      x.f[k] = float(v[8] * v[5 + k] + v[9 + k]);  // F = fn n + ft
    }
    rows.push_back(x);
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Row& a, const Row& b) { return a.sample < b.sample; });
  std::vector<std::uint32_t> offsets(t.size() + 1, 0);
  std::vector<float> p, f;
  std::vector<std::uint8_t> kind;
  for (const Row& x : rows) {
    ++offsets[x.sample + 1];
    p.insert(p.end(), x.p, x.p + 3);
    f.insert(f.end(), x.f, x.f + 3);
    kind.push_back(x.kind);
  }
  for (std::size_t k = 1; k < offsets.size(); ++k) offsets[k] += offsets[k - 1];
  out = {{"offsets", b64(offsets)}, {"p", b64(p)}, {"f", b64(f)}, {"kind", b64(kind)}};
  count = long(rows.size());
  return true;
}

json mesh_json(const MeshInstance& m, const char* kind) {
  std::vector<float> v;
  std::vector<std::uint32_t> idx;
  for (const auto& p : m.mesh->vertices) v.insert(v.end(), {p.x(), p.y(), p.z()});
  for (const auto& tr : m.mesh->triangles)
    idx.insert(idx.end(), {std::uint32_t(tr.x()), std::uint32_t(tr.y()), std::uint32_t(tr.z())});
  json rot = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rot.push_back(m.rotation(r, c));  // row-major
  return {{"v", b64(v)},     {"i", b64(idx)},    {"position", vec3(m.position)},
          {"rotation", rot}, {"scale", m.scale}, {"color", rgb(m.color)},
          {"kind", kind}};
}

}  // namespace

bool replay_data(const std::string& dir, nlohmann::json& data, ReplayResult& result,
                 std::string& error) {
  namespace fs = std::filesystem;
  const std::string scene_path = (fs::path(dir) / "scene.json").string();
  if (!fs::exists(scene_path)) {
    error = scene_path + ": no such file (a run folder of snakesim run or sweep --keep-runs)";
    return false;
  }
  io::SceneLoad load = io::load_scene(scene_path);
  if (!load.ok) {
    error = load.errors.empty() ? scene_path + ": cannot load" : load.errors.front();
    return false;
  }
  const Model& model = load.scene.model;
  const int n = model.n;
  std::vector<State> states;
  if (!read_states((fs::path(dir) / "trajectory.csv").string(), n, states, error)) return false;

  RenderOptions ro;  // the frames' follow view (the --camera follow defaults)
  ro.camera = CameraPreset::Follow;
  ro.tint_touched = false;
  ro.show_timestamp = false;
  const SceneResources res = make_scene_resources(model);
  const std::size_t N = states.size();
  std::vector<float> t(N), cg(3 * N), caps(6 * std::size_t(n) * N);
  RenderScene first;
  for (std::size_t k = 0; k < N; ++k) {
    const RenderScene s = build_render_scene(model, states[k], {}, ro, &res);
    t[k] = float(states[k].t);
    const Eigen::Vector3d c = s.camera.target;  // the follow camera looks at the CG
    for (int a = 0; a < 3; ++a) cg[3 * k + std::size_t(a)] = float(c[a]);
    for (int i = 0; i < n && std::size_t(i) < s.capsules.size(); ++i) {
      float* out = &caps[6 * (k * std::size_t(n) + std::size_t(i))];
      for (int a = 0; a < 3; ++a) {
        out[a] = float(s.capsules[std::size_t(i)].a[a]);
        out[3 + a] = float(s.capsules[std::size_t(i)].b[a]);
      }
    }
    if (k == 0) first = s;
  }
  if (first.capsules.size() != std::size_t(n)) {
    error = scene_path + ": the replay draws links as capsules (no link mesh)";
    return false;
  }

  json links = json::array();
  for (const Capsule& c : first.capsules)
    links.push_back({{"radius", c.radius}, {"color", rgb(c.color)}});
  json cylinders = json::array(), boxes = json::array(), meshes = json::array();
  for (const Cylinder& c : first.cylinders)
    cylinders.push_back({{"base", vec3(c.base)},
                         {"radius", c.radius},
                         {"height", c.height},
                         {"color", rgb(c.color)}});
  for (const Box& b : first.boxes)
    boxes.push_back({{"center", vec3(b.center)},
                     {"size", vec3(b.size)},
                     {"yaw", b.yaw},
                     {"color", rgb(b.color)}});
  for (const MeshInstance& m : first.meshes) {
    if (!m.mesh) continue;
    if (m.obstacle >= 0) meshes.push_back(mesh_json(m, "obstacle"));
    if (m.terrain >= 0) meshes.push_back(mesh_json(m, "terrain"));
    // (the sloped ground's checker meshes: the page draws the plane itself)
  }
  json frame = json::array();
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) frame.push_back(model.ground_frame(r, c));  // columns e_x, e_y, n
  const Camera& cam = first.camera;
  data = {
      {"scene", load.scene.path},
      {"n", n},
      {"samples", N},
      {"t", b64(t)},
      {"cg", b64(cg)},
      {"caps", b64(caps)},
      {"links", links},
      {"ground",
       {{"enabled", model.has_ground},
        {"z", first.ground.z},
        {"frame", frame},
        {"grid", first.ground.grid_spacing},
        {"color", rgb(first.ground.color)},
        {"line_color", rgb(first.ground.line_color)}}},
      {"cylinders", cylinders},
      {"boxes", boxes},
      {"meshes", meshes},
      {"force_scale", ro.force_scale},
      {"colors",
       {{"ground", rgb(palette().force_ground)}, {"obstacle", rgb(palette().force_normal)}}},
      {"camera",
       {{"offset", vec3(cam.eye - cam.target)},
        {"fov", cam.fov_y_deg},
        {"near", cam.near_plane},
        {"far", cam.far_plane},
        {"top_half_height", ro.top_half_height}}},
      {"background", {rgb(first.background_top), rgb(first.background_bottom)}},
      {"contacts", nullptr},
  };
  result.samples = int(N);
  const std::string contacts_path = (fs::path(dir) / "contacts.csv").string();
  if (fs::exists(contacts_path)) {
    json c;
    if (!read_contacts(contacts_path, t, c, result.contacts, error)) return false;
    data["contacts"] = c;
  }
  return true;
}

}  // namespace snake::render
