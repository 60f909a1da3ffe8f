#include "io/scene_json.hpp"

namespace snake::io {

namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
using json = nlohmann::json;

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
      o["yaw_deg"] = ob.yaw * kRadToDeg;
      break;
    case Obstacle::Shape::Mesh:
      o["file"] = ob.mesh;  // absolute (the loader resolves it against the scene's folder)
      o["yaw_deg"] = ob.yaw * kRadToDeg;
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
      o["yaw_deg"] = t.yaw * kRadToDeg;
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
      o["yaw_deg"] = t.yaw * kRadToDeg;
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
                  {"heading_deg", s.heading * kRadToDeg},
                  {"height", s.height},
                  {"velocity", array_of(s.velocity)}}}};
  j["control"] = {
      {"kp_h", m.control.K_hp},
      {"kd_h", m.control.K_hd},
      {"kp_v", m.control.K_vp},
      {"kd_v", m.control.K_vd},
      {"damping", m.control.damping == ControlParams::Damping::Joint ? "joint" : "body"},
      {"implicit_damping", m.control.implicit_damping}};
  j["gait"] = {{"type", m.gait.type == GaitParams::Type::None ? "none" : "lateral_undulation"},
               {"amplitude_deg", m.gait.A_h * kRadToDeg},
               {"frequency_deg_per_s", m.gait.omega_h * kRadToDeg},
               {"phase_offset_deg", m.gait.delta_h * kRadToDeg},
               {"direction_deg", m.gait.psi_h * kRadToDeg},
               {"ramp_time", m.gait.ramp_time}};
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
    g["slope_deg"] = m.ground_slope * kRadToDeg;
    g["downhill_deg"] = m.ground_downhill * kRadToDeg;
    j["ground"] = g;
  } else {
    j["ground"] = nullptr;
  }
  j["obstacles"] = json::array();
  for (const Obstacle& ob : m.obstacles) j["obstacles"].push_back(obstacle_json(ob));
  j["terrain"] = json::array();
  for (const TerrainPiece& t : m.terrain) j["terrain"].push_back(terrain_json(t));
  j["simulation"] = {{"duration", o.duration},
                     {"dt", o.dt},
                     {"sample_rate", o.sample_rate},
                     {"gravity", array_of(m.gravity)},
                     {"activation_tol", o.activation_tol},
                     {"predictive_contacts", o.predictive_contacts},
                     {"max_correction_speed", o.max_correction_speed},
                     {"contact_slop", o.contact_slop},
                     {"joint_projection", o.joint_projection},
                     {"joint_projection_iterations", o.joint_projection_iterations},
                     {"obstacle_margin", o.obstacle_margin},
                     {"terrain_margin", o.terrain_margin},
                     {"stick_velocity", o.stick_velocity},
                     {"impact_velocity", o.impact_velocity},
                     {"stop_unconverged_steps", o.stop_unconverged_steps},
                     {"stop_joint_gap", o.stop_joint_gap},
                     {"stop_penetration", o.stop_penetration}};
  j["solver"] = {
      {"r_N", o.r_N},
      {"r_H", o.r_H},
      {"r_T", o.r_T},
      {"tolerance", o.tolerance},
      {"max_iterations", o.max_iterations},
      {"max_fallback_iterations", o.max_fallback_iterations},
      {"friction_point",
       o.friction_point == FrictionPoint::ContactPoint ? "contact_point" : "sphere_centre"}};
  return j;
}

}  // namespace snake::io
