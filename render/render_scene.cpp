// (model, state, forces) -> RenderScene: primitives, ground, lights, camera, overlays.
#include "render/render_scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "engine/kinematics.hpp"
#include "render/text_overlay.hpp"

namespace snake::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Eigen::Matrix3d yaw_rotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

std::shared_ptr<const MeshData> convert_mesh(const Obstacle& o) {
  if (o.mesh_vertices.empty() || o.mesh_triangles.empty()) return nullptr;
  auto m = std::make_shared<MeshData>();
  m->vertices.reserve(o.mesh_vertices.size());
  for (const auto& v : o.mesh_vertices) m->vertices.push_back(v.cast<float>());
  m->triangles = o.mesh_triangles;
  return m;
}

// A terrain piece's triangles (already in I).
std::shared_ptr<const MeshData> convert_terrain(const TerrainPiece& t) {
  if (t.vertices.empty() || t.triangles.empty()) return nullptr;
  auto m = std::make_shared<MeshData>();
  m->vertices.reserve(t.vertices.size());
  for (const auto& v : t.vertices) m->vertices.push_back(v.cast<float>());
  m->triangles = t.triangles;
  return m;
}

// One colour of a checkerboard of square tiles (side `tile`) in the plane z = 0 of its frame,
// 2 x kTiles tiles a side around the origin; shared by every frame (the renderer caches meshes
// by address).
std::shared_ptr<const MeshData> checker_mesh(int parity, double tile) {
  constexpr int kTiles = 24;
  static std::shared_ptr<const MeshData> cache[2];
  static double cached_tile[2] = {0.0, 0.0};
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache[parity] && cached_tile[parity] == tile) return cache[parity];
  auto m = std::make_shared<MeshData>();
  for (int a = -kTiles; a < kTiles; ++a)
    for (int b = -kTiles; b < kTiles; ++b) {
      if (((a + b) & 1) != parity) continue;
      const int k = static_cast<int>(m->vertices.size());
      const float x0 = float(a * tile), x1 = float((a + 1) * tile);
      const float y0 = float(b * tile), y1 = float((b + 1) * tile);
      m->vertices.emplace_back(x0, y0, 0.0f);
      m->vertices.emplace_back(x1, y0, 0.0f);
      m->vertices.emplace_back(x1, y1, 0.0f);
      m->vertices.emplace_back(x0, y1, 0.0f);
      m->triangles.emplace_back(k, k + 1, k + 2);
      m->triangles.emplace_back(k, k + 2, k + 3);
    }
  cache[parity] = m;
  cached_tile[parity] = tile;
  return m;
}

}  // namespace

bool camera_from_name(const std::string& name, CameraPreset& out) {
  if (name == "follow") {
    out = CameraPreset::Follow;
  } else if (name == "top") {
    out = CameraPreset::Top;
  } else if (name == "side") {
    out = CameraPreset::Side;
  } else if (name == "fixed") {
    out = CameraPreset::Fixed;
  } else {
    return false;
  }
  return true;
}

const char* camera_name(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::Follow:
      return "follow";
    case CameraPreset::Top:
      return "top";
    case CameraPreset::Side:
      return "side";
    case CameraPreset::Fixed:
      return "fixed";
  }
  return "follow";
}

const Palette& palette() {
  static const Palette p;
  return p;
}

std::string format_timestamp(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "t = %.2f s", t);
  return buf;
}

// The top view's axis ticks in metres along the bottom and left edges, with labels, and a
// scale bar in the bottom-right corner: the orthographic camera maps metres to pixels linearly.
void add_scale_overlay(const Camera& c, int width, int height, RenderScene& s) {
  if (!c.orthographic || width <= 0 || height <= 0) return;
  const double mpp = 2.0 * c.ortho_half_height / height;  // metres per pixel
  const int ts = std::max(1, height / 240);               // text scale
  double step = 0.1;                                      // tick spacing [m], >= 10 glyphs
  for (double cand : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    step = cand;
    if (cand / mpp >= 60.0 * ts) break;
  }
  const Color ink(1.0f, 1.0f, 1.0f), dark(0.0f, 0.0f, 0.0f);
  const int len = 6 * ts, thick = std::max(1, ts);
  auto label = [&](const std::string& text, int x, int y) {
    TextOverlay t;
    t.text = text;
    t.scale = ts;
    t.x = x;
    t.y = y;
    t.backdrop = 0.35f;
    s.labels.push_back(t);
  };
  auto fmt = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
    return std::string(b);
  };
  const double x_lo = c.target.x() - 0.5 * width * mpp, x_hi = c.target.x() + 0.5 * width * mpp;
  const double y_lo = c.target.y() - 0.5 * height * mpp, y_hi = c.target.y() + 0.5 * height * mpp;
  for (double k = std::ceil(x_lo / step); k * step <= x_hi; k += 1.0) {  // bottom edge: x
    const int px = int(std::lround((k * step - x_lo) / mpp));
    if (px < 8 * ts || px > width - 30 * ts) continue;
    s.overlay_rects.push_back({px - thick / 2, height - len, thick, len, ink});
    const std::string t = fmt(k * step);
    label(t, px - text_width(t, ts) / 2, height - len - 10 * ts);
  }
  for (double k = std::ceil(y_lo / step); k * step <= y_hi; k += 1.0) {  // left edge: y
    const int py = int(std::lround((y_hi - k * step) / mpp));
    if (py < 12 * ts || py > height - 20 * ts) continue;
    s.overlay_rects.push_back({0, py - thick / 2, len, thick, ink});
    label(fmt(k * step), len + 3 * ts, py - 3 * ts);
  }
  label("x [m]", width - text_width("x [m]", ts) - 4 * ts, height - len - 10 * ts);
  label("y [m]", len + 3 * ts, 16 * std::max(1, height / 180));  // below the time stamp
  // Scale bar: `step` metres, black under white, above the x label.
  const int bar = int(std::lround(step / mpp));
  const int bx = width - bar - 8 * ts, by = height - len - 22 * ts;
  s.overlay_rects.push_back({bx - ts, by - ts, bar + 2 * ts, 3 * ts + 2 * ts, dark});
  s.overlay_rects.push_back({bx, by, bar, 3 * ts, ink});
  const std::string t = fmt(step) + " m";
  label(t, bx + (bar - text_width(t, ts)) / 2, by - 10 * ts);
}

// The force arrows' key in the top-right corner: a swatch per colour and the scale.
static void add_force_key(const RenderOptions& options, RenderScene& s) {
  const Palette& pal = palette();
  const int ts = std::max(1, options.height / 240);
  char scale[64];
  std::snprintf(scale, sizeof scale, "arrows: %g N per m", 1.0 / options.force_scale);
  const std::string lines[3] = {"ground", "obstacle", scale};
  const Color swatch[2] = {pal.force_ground, pal.force_normal};
  int w = 0;
  for (const std::string& l : lines) w = std::max(w, text_width(l, ts));
  const int line_h = 10 * ts, x0 = options.width - w - 16 * ts, y0 = 4 * ts;
  s.overlay_rects.push_back(
      {x0 - 3 * ts, y0 - 2 * ts, w + 15 * ts, 3 * line_h + 3 * ts, Color(0.12f, 0.12f, 0.14f)});
  for (int k = 0; k < 3; ++k) {
    TextOverlay t;
    t.text = lines[k];
    t.scale = ts;
    t.backdrop = 0.0f;
    t.x = x0 + (k < 2 ? 9 * ts : 0);
    t.y = y0 + k * line_h;
    if (k < 2) s.overlay_rects.push_back({x0, t.y, 6 * ts, 7 * ts, swatch[k]});
    s.labels.push_back(t);
  }
}

Camera make_camera(const RenderOptions& options, const Eigen::Vector3d& cg) {
  Camera c;
  const double aspect = double(std::max(options.width, 1)) / double(std::max(options.height, 1));
  switch (options.camera) {
    case CameraPreset::Follow: {
      // Three-quarter view from the front right, 28 degrees above the horizon; fixed azimuth
      // so the picture does not swing with the gait.
      const double az = options.follow_azimuth_deg * kDeg, el = options.follow_elevation_deg * kDeg;
      const double d = options.follow_distance;
      c.target = cg;
      c.eye = cg + d * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                       std::sin(el));
      c.up = Eigen::Vector3d::UnitZ();
      c.fov_y_deg = 40.0;
      break;
    }
    case CameraPreset::Side: {
      const double el = 8.0 * kDeg, d = options.follow_distance;
      c.target = cg;
      c.eye = cg + d * Eigen::Vector3d(0.0, -std::cos(el), std::sin(el));
      c.up = Eigen::Vector3d::UnitZ();
      c.fov_y_deg = 40.0;
      break;
    }
    case CameraPreset::Fixed: {
      c.eye = options.fixed_eye;
      c.target = options.fixed_target;
      // Looking straight down: any horizontal up vector will do.
      const Eigen::Vector3d f = c.target - c.eye;
      c.up = f.head<2>().norm() > 1e-9 * f.norm() ? Eigen::Vector3d::UnitZ()
                                                  : Eigen::Vector3d::UnitY();
      c.fov_y_deg = 40.0;
      break;
    }
    case CameraPreset::Top: {
      Eigen::Vector3d centre(cg.x(), cg.y(), 0.0);
      double half_h = options.top_half_height;
      if (options.top_view) {
        const ViewRect& r = *options.top_view;
        centre = Eigen::Vector3d(0.5 * (r.x_min + r.x_max), 0.5 * (r.y_min + r.y_max), 0.0);
        half_h =
            std::max(0.5 * std::abs(r.y_max - r.y_min), 0.5 * std::abs(r.x_max - r.x_min) / aspect);
      }
      c.orthographic = true;
      c.ortho_half_height = half_h;
      c.target = centre;
      c.eye = centre + Eigen::Vector3d(0.0, 0.0, 20.0);
      c.up = Eigen::Vector3d::UnitY();
      c.near_plane = 1.0;
      c.far_plane = 60.0;
      break;
    }
  }
  return c;
}

Eigen::Matrix4d view_matrix(const Camera& camera) {
  const Eigen::Vector3d f = (camera.target - camera.eye).normalized();
  Eigen::Vector3d s = f.cross(camera.up);
  if (s.norm() < 1e-12) s = f.cross(Eigen::Vector3d::UnitY());
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(camera.eye);
  m(1, 3) = -u.dot(camera.eye);
  m(2, 3) = f.dot(camera.eye);
  return m;
}

Eigen::Matrix4d projection_matrix(const Camera& camera, double aspect) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  const double n = camera.near_plane, f = camera.far_plane;
  if (camera.orthographic) {
    const double t = camera.ortho_half_height, r = t * aspect;
    p(0, 0) = 1.0 / r;
    p(1, 1) = 1.0 / t;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  } else {
    const double t = 1.0 / std::tan(0.5 * camera.fov_y_deg * kDeg);
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  }
  return p;
}

bool project_to_pixel(const Camera& camera, int width, int height, const Eigen::Vector3d& p,
                      double& px, double& py) {
  const Eigen::Matrix4d m =
      projection_matrix(camera, double(width) / double(height)) * view_matrix(camera);
  const Eigen::Vector4d c = m * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  if (c.w() <= 0.0) return false;
  const double x = c.x() / c.w(), y = c.y() / c.w();
  px = 0.5 * (x + 1.0) * width;
  py = 0.5 * (1.0 - y) * height;
  return true;
}

SceneResources make_scene_resources(const Model& model, std::shared_ptr<const MeshData> link_mesh) {
  SceneResources r;
  r.link_mesh = std::move(link_mesh);
  r.obstacle_meshes.reserve(model.obstacles.size());
  for (const auto& o : model.obstacles)
    r.obstacle_meshes.push_back(o.shape == Obstacle::Shape::Mesh ? convert_mesh(o) : nullptr);
  for (const auto& t : model.terrain) r.terrain_meshes.push_back(convert_terrain(t));
  return r;
}

RenderScene build_render_scene(const Model& model, const State& state,
                               const std::vector<ContactForce>& forces,
                               const RenderOptions& options, const SceneResources* resources) {
  const Palette& pal = palette();
  RenderScene s;
  s.width = options.width;
  s.height = options.height;

  const int n = model.n;
  std::vector<LinkPose> poses(static_cast<std::size_t>(n));
  if (n > 0) link_poses(model, state.q, poses.data());
  const Eigen::Vector3d cg = n > 0 ? center_of_gravity(model, state.q) : Eigen::Vector3d::Zero();

  // Links: capsules S_R -> S_F, alternating colours, the head (link n) distinct.
  const bool use_link_mesh = resources && resources->link_mesh;
  for (int i = 0; i < n; ++i) {
    const LinkPose& P = poses[std::size_t(i)];
    const Color col = (i == n - 1) ? pal.head : (i % 2 == 0 ? pal.link_a : pal.link_b);
    const LinkBody body = model.body(i);
    Capsule c;
    c.a = S_R(P, body.L_GS);
    c.b = S_F(P, body.L_GS);
    c.radius = body.L_SC;
    c.color = col;
    c.link = i;
    if (use_link_mesh) {
      MeshInstance m;
      m.mesh = resources->link_mesh;
      m.position = P.r_G;
      m.rotation = P.R;
      m.color = col;
      m.link = i;
      s.meshes.push_back(std::move(m));
    } else {
      s.capsules.push_back(c);
    }
  }
  // Joints: small dark spheres where link i meets link i+1 (slightly proud of the surface,
  // so they read as rings between the links).
  for (int i = 0; i + 1 < n; ++i) {
    const LinkPose& A = poses[std::size_t(i)];
    const LinkPose& B = poses[std::size_t(i + 1)];
    Sphere j;
    const LinkBody a = model.body(i), b = model.body(i + 1);
    j.center = 0.5 * ((A.r_G + 0.5 * a.L * A.e_z) + (B.r_G - 0.5 * b.L * B.e_z));
    j.radius = 1.03 * std::min(a.L_SC, b.L_SC);
    j.color = pal.joint;
    s.spheres.push_back(j);
  }

  // Obstacles, tinted while a link touches them.
  std::vector<char> touched(model.obstacles.size(), 0);
  if (options.tint_touched)
    for (const auto& f : forces)
      if (f.target >= 0 && std::size_t(f.target) < touched.size())
        touched[std::size_t(f.target)] = 1;
  double base_z = model.has_ground ? 0.0 : cg.z() - 0.5 * kObstacleDisplayHeight;
  if (model.has_ground && model.ground_slope != 0.0) {
    // On an inclined plane the obstacles stand from below its lowest point near the snake.
    const Eigen::Vector3d nrm = model.ground_frame.col(2);
    base_z = -(nrm.x() * cg.x() + nrm.y() * cg.y()) / nrm.z() - 3.0 * std::tan(model.ground_slope);
  }
  for (std::size_t j = 0; j < model.obstacles.size(); ++j) {
    const Obstacle& o = model.obstacles[j];
    const Color col = touched[j] ? pal.obstacle_touched : pal.obstacle;
    switch (o.shape) {
      case Obstacle::Shape::Cylinder: {
        Cylinder c;
        c.base = Eigen::Vector3d(o.center.x(), o.center.y(), base_z);
        c.radius = o.radius;
        c.height = kObstacleDisplayHeight;
        c.color = col;
        c.obstacle = int(j);
        s.cylinders.push_back(c);
        break;
      }
      case Obstacle::Shape::Box: {
        Box b;
        b.center = Eigen::Vector3d(o.center.x(), o.center.y(), base_z + 0.5 * o.size.z());
        b.size = o.size;
        b.yaw = o.yaw;
        b.color = col;
        b.obstacle = int(j);
        s.boxes.push_back(b);
        break;
      }
      case Obstacle::Shape::Mesh: {
        MeshInstance m;
        if (resources && j < resources->obstacle_meshes.size())
          m.mesh = resources->obstacle_meshes[j];
        else
          m.mesh = convert_mesh(o);
        if (!m.mesh) break;
        m.position = Eigen::Vector3d(o.center.x(), o.center.y(), model.has_ground ? 0.0 : base_z);
        m.rotation = yaw_rotation(o.yaw);
        m.color = col;
        m.obstacle = int(j);
        s.meshes.push_back(std::move(m));
        break;
      }
    }
  }

  // Terrain pieces: static triangle meshes in I, shaded and shadowed like the obstacles.
  for (std::size_t k = 0; k < model.terrain.size(); ++k) {
    MeshInstance m;
    if (resources && k < resources->terrain_meshes.size())
      m.mesh = resources->terrain_meshes[k];
    else
      m.mesh = convert_terrain(model.terrain[k]);
    if (!m.mesh) continue;
    m.color = pal.terrain;
    m.terrain = int(k);
    s.meshes.push_back(std::move(m));
  }

  // Contact forces: an arrow from the contact point along the force, its length proportional
  // to the force (clamped at max_arrow_length); the renderer draws the arrows over everything,
  // so one that starts inside a link or points into an obstacle is still seen.
  if (options.show_forces) {
    for (const auto& f : forces) {
      const Eigen::Vector3d F = f.normal_force + f.friction_force;
      const double mag = F.norm();
      if (!(mag > 1e-6)) continue;
      const double L_SC = f.link >= 0 && f.link < n ? model.body(f.link).L_SC : model.max_radius();
      const double len = std::min(options.force_scale * mag, options.max_arrow_length);
      Arrow a;
      a.tail = f.point;
      a.head = f.point + (len / mag) * F;
      a.radius = 0.12 * L_SC;
      a.color = f.target >= 0 ? pal.force_normal : pal.force_ground;
      s.arrows.push_back(a);
    }
  }

  s.ground.enabled = model.has_ground;
  s.ground.center = Eigen::Vector2d(cg.x(), cg.y());
  if (model.has_ground && model.ground_slope != 0.0) {
    // The inclined plane: a checkerboard of two meshes in the plane's frame, moved with the
    // CG by whole tiles (the flat ground's shader grid only draws z = const).
    s.ground.enabled = false;
    const Eigen::Matrix3d& F = model.ground_frame;
    const double tile = s.ground.grid_spacing;
    const Eigen::Vector3d local = F.transpose() * cg;  // CG in the plane's frame
    const Eigen::Vector3d origin =
        F * Eigen::Vector3d(2.0 * tile * std::floor(local.x() / (2.0 * tile)),
                            2.0 * tile * std::floor(local.y() / (2.0 * tile)), 0.0);
    for (int parity = 0; parity < 2; ++parity) {
      MeshInstance m;
      m.mesh = checker_mesh(parity, tile);
      m.position = origin;
      m.rotation = F;
      m.color = parity == 0 ? s.ground.color : s.ground.line_color;
      s.meshes.push_back(std::move(m));
    }
  }
  s.camera = make_camera(options, cg);
  // From above, no shadows: long oblique ones read as extra obstacles in a plan view (Fig. 6).
  if (options.camera == CameraPreset::Top) {
    s.lights.sun_direction = Eigen::Vector3d(-0.22, -0.30, 0.93).normalized();
    s.lights.shadows = false;
  }

  if (options.camera == CameraPreset::Top && options.show_scale)
    add_scale_overlay(s.camera, options.width, options.height, s);
  if (options.show_forces) add_force_key(options, s);

  if (options.show_timestamp) {
    TextOverlay t;
    t.text = format_timestamp(state.t);
    t.scale = std::max(1, options.height / 180);
    t.x = 4 * t.scale;
    t.y = 4 * t.scale;
    s.text = t;
  }
  return s;
}

}  // namespace snake::render
