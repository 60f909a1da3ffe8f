#include "scene/scene_json.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "scene/scene_reader.hpp"

namespace snake::io {

namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
using json = nlohmann::json;

// The degrees the loader turns back into exactly `rad` (it multiplies by kDegToRad): rad *
// kRadToDeg, or a neighbour of it a few ulps away when that rounds to another double, so that a
// run folder's scene.json repeats the run bit for bit.
double deg(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", rad * kRadToDeg);  // 60, not 59.99999999999999
  const double d15 = std::strtod(buf, nullptr);
  if (d15 * kDegToRad == rad) return d15;
  const double d0 = rad * kRadToDeg;
  if (d0 * kDegToRad == rad) return d0;
  double up = d0, down = d0;
  for (int k = 0; k < 8; ++k) {
    up = std::nextafter(up, INFINITY);
    down = std::nextafter(down, -INFINITY);
    if (up * kDegToRad == rad) return up;
    if (down * kDegToRad == rad) return down;
  }
  return d0;
}

const char* gait_name(GaitParams::Type t) {
  switch (t) {
    case GaitParams::Type::LateralUndulation:
      return "lateral_undulation";
    case GaitParams::Type::Sidewinding:
      return "sidewinding";
    case GaitParams::Type::Rolling:
      return "rolling";
    case GaitParams::Type::None:
      return "none";
    case GaitParams::Type::Reference:
      return "reference";
  }
  return "lateral_undulation";
}

// Every gait field the loader reads, resolved (the type's defaults applied, the vertical wave's
// frequency and phase offset as used), and the table's file for the reference gait (absolute:
// it resolves from the run folder as from anywhere).
json gait_json(const GaitParams& g) {
  json j = {{"type", gait_name(g.type)},
            {"amplitude_deg", deg(g.A_h)},
            {"frequency_deg_per_s", deg(g.omega_h)},
            {"phase_offset_deg", deg(g.delta_h)},
            {"direction_deg", deg(g.psi_h)},
            {"ramp_time", g.ramp_time},
            {"vertical_amplitude_deg", deg(g.A_v)},
            {"vertical_frequency_deg_per_s", deg(g.omega_v)},
            {"vertical_phase_offset_deg", deg(g.delta_v)},
            {"vertical_direction_deg", deg(g.psi_v)},
            {"vertical_phase_deg", deg(g.phi_v)}};
  if (g.type == GaitParams::Type::Reference) j["file"] = g.file;
  return j;
}

template <class V>
json array_of(const V& v) {
  json a = json::array();
  for (int k = 0; k < v.size(); ++k) a.push_back(v[k]);
  return a;
}

const char* shape_name(Obstacle::Shape s) {
  switch (s) {
    case Obstacle::Shape::Cylinder:
      return "cylinder";
    case Obstacle::Shape::Box:
      return "box";
    case Obstacle::Shape::Mesh:
      return "mesh";
  }
  return "cylinder";
}

// A body key of snake: one number for uniform links, else the array of the n links' values
// (one number when every link has the same value).
json link_values(const Model& m, double uniform, double LinkBody::*field) {
  if (m.uniform()) return uniform;
  json a = json::array();
  bool same = true;
  for (int i = 0; i < m.n; ++i) {
    const double v = m.body(i).*field;
    same = same && v == m.body(0).*field;
    a.push_back(v);
  }
  return same && m.n > 0 ? json(m.body(0).*field) : a;
}

json obstacle_json(const Obstacle& ob) {
  json o;
  o["shape"] = shape_name(ob.shape);
  o["center"] = array_of(ob.center);
  o["friction"] = ob.friction;
  switch (ob.shape) {
    case Obstacle::Shape::Cylinder:
      o["radius"] = ob.radius;
      break;
    case Obstacle::Shape::Box:
      o["size"] = array_of(ob.size);
      o["yaw_deg"] = deg(ob.yaw);
      break;
    case Obstacle::Shape::Mesh:
      o["file"] = ob.mesh;  // absolute (the loader resolves it against the scene's folder)
      o["yaw_deg"] = deg(ob.yaw);
      o["scale"] = ob.scale;
      break;
  }
  return o;
}
json terrain_json(const TerrainPiece& t) {
  json o;
  switch (t.type) {
    case TerrainPiece::Type::Box:
      o["type"] = "box";
      o["center"] = array_of(t.center);
      o["size"] = array_of(t.size);
      o["yaw_deg"] = deg(t.yaw);
      break;
    case TerrainPiece::Type::Heightfield:
      o["type"] = "heightfield";
      o["file"] = t.file;  // absolute (the loader resolves it against the scene's folder)
      o["origin"] = array_of(t.origin);
      o["cell"] = t.cell;
      break;
    case TerrainPiece::Type::Mesh:
      o["type"] = "mesh";
      o["file"] = t.file;
      o["position"] = array_of(t.position);
      o["yaw_deg"] = deg(t.yaw);
      o["scale"] = t.scale;
      break;
  }
  o["friction"] = t.friction;
  return o;
}
}  // namespace

json scene_to_json(const Scene& scene) {
  const Model& m = scene.model;
  const Options& o = scene.options;
  const StartParams& s = scene.start;
  json j;
  j["snake"] = {{"links", m.n},
                {"link_length", link_values(m, m.link.L, &LinkBody::L)},
                {"radius", link_values(m, m.link.L_SC, &LinkBody::L_SC)},
                {"half_length", link_values(m, m.link.L_GS, &LinkBody::L_GS)},
                {"mass", link_values(m, m.link.m, &LinkBody::m)},
                {"inertia_transverse", link_values(m, m.link.Theta1, &LinkBody::Theta1)},
                {"inertia_axial", link_values(m, m.link.Theta3, &LinkBody::Theta3)},
                {"start",
                 {{"position", array_of(s.position)},
                  {"heading_deg", deg(s.heading)},
                  {"height", s.height},
                  {"velocity", array_of(s.velocity)}}}};
  j["control"] = {
      {"kp_h", m.control.K_hp},
      {"kd_h", m.control.K_hd},
      {"kp_v", m.control.K_vp},
      {"kd_v", m.control.K_vd},
      {"damping", m.control.damping == ControlParams::Damping::Joint ? "joint" : "body"},
      {"implicit_damping", m.control.implicit_damping}};
  j["gait"] = gait_json(m.gait);
  if (m.has_ground) {
    // The loader's keys: friction, or friction_along and friction_across (not both); the
    // inclined plane's slope_deg and downhill_deg.
    const FrictionLaw& law = m.ground_friction;
    json g = law.scales() ? json{{"friction_forward", law.mu_along},
                                 {"friction_backward", law.mu_backward},
                                 {"friction_across", law.mu_across}}
             : law.anisotropic()
                 ? json{{"friction_along", law.mu_along}, {"friction_across", law.mu_across}}
                 : json{{"friction", law.mu_T}};
    g["slope_deg"] = deg(m.ground_slope);
    g["downhill_deg"] = deg(m.ground_downhill);
    j["ground"] = g;
  } else {
    j["ground"] = nullptr;
  }
  j["obstacles"] = json::array();
  for (const Obstacle& ob : m.obstacles) j["obstacles"].push_back(obstacle_json(ob));
  j["terrain"] = json::array();
  for (const TerrainPiece& t : m.terrain) j["terrain"].push_back(terrain_json(t));
  j["simulation"] = {{"duration", o.run.duration},
                     {"dt", o.step.dt},
                     {"sample_rate", o.run.sample_rate},
                     {"gravity", array_of(m.gravity)},
                     {"activation_tol", o.step.activation_tol},
                     {"predictive_contacts", o.step.predictive_contacts},
                     {"max_correction_speed", o.step.max_correction_speed},
                     {"contact_slop", o.step.contact_slop},
                     {"joint_projection", o.step.joint_projection},
                     {"joint_projection_iterations", o.step.joint_projection_iterations},
                     {"obstacle_margin", o.step.obstacle_margin},
                     {"terrain_margin", o.step.terrain_margin},
                     {"stick_velocity", o.run.stick_velocity},
                     {"impact_velocity", o.run.impact_velocity},
                     {"stop_unconverged_steps", o.run.stop_unconverged_steps},
                     {"stop_joint_gap", o.run.stop_joint_gap},
                     {"stop_penetration", o.run.stop_penetration}};
  j["solver"] = {
      {"r_N", o.step.r_N},
      {"r_H", o.step.r_H},
      {"r_T", o.step.r_T},
      {"tolerance", o.step.tolerance},
      {"max_iterations", o.step.max_iterations},
      {"max_fallback_iterations", o.step.max_fallback_iterations},
      {"friction_point",
       o.step.friction_point == FrictionPoint::ContactPoint ? "contact_point" : "sphere_centre"}};
  return j;
}

}  // namespace snake::io
