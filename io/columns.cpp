#include "io/columns.hpp"

#include <string>

namespace snake::io {

namespace {
using json = nlohmann::json;

void col(json& list, const std::string& name, const std::string& unit, const std::string& meaning) {
  list.push_back({{"name", name}, {"unit", unit}, {"meaning", meaning}});
}
}  // namespace

json columns_json(const Model& model, const OutputSelection& outputs, bool velocities) {
  json j = json::object();
  const int n = model.n;
  if (outputs.trajectory) {
    json c = json::array();
    col(c, "t", "s", "time of the sample");
    col(c, "x_cg", "m", "x of the snake's centre of gravity, in I");
    col(c, "y_cg", "m", "y of the snake's centre of gravity, in I");
    col(c, "z_cg", "m", "z of the snake's centre of gravity, in I");
    for (int i = 1; i <= n; ++i) {
      const std::string k = std::to_string(i), l = " of link " + k + " (1 = tail)";
      col(c, "x_" + k, "m", "x of the centre of gravity" + l + ", in I");
      col(c, "y_" + k, "m", "y of the centre of gravity" + l + ", in I");
      col(c, "z_" + k, "m", "z of the centre of gravity" + l + ", in I");
      for (int e = 0; e < 4; ++e)
        col(c, "e" + std::to_string(e) + "_" + k, "1",
            "Euler parameter e" + std::to_string(e) + l + " (R_IB = H Hbar^T, eq. 3)");
    }
    for (int i = 1; velocities && i <= n; ++i) {
      const std::string k = std::to_string(i), l = " of link " + k;
      col(c, "vx_" + k, "m/s", "x velocity of the centre of gravity" + l + ", in I");
      col(c, "vy_" + k, "m/s", "y velocity of the centre of gravity" + l + ", in I");
      col(c, "vz_" + k, "m/s", "z velocity of the centre of gravity" + l + ", in I");
      for (int e = 1; e <= 3; ++e)
        col(c, "omega" + std::to_string(e) + "_" + k, "rad/s",
            "angular velocity" + l + " about e_" + std::to_string(e) + " of its body frame B");
    }
    j["trajectory.csv"] = c;
  }
  if (outputs.events) {
    json c = json::array();
    col(c, "t", "s", "end of the step in which the event was detected");
    col(c, "kind", "", "contact_close, contact_open, stick, slip or impact");
    col(c, "link", "", "link, 1-based (1 = tail)");
    col(c, "target", "", "ground_front, ground_rear or obstacle_J (1-based)");
    j["events.csv"] = c;
  }
  if (outputs.joints) {
    json c = json::array();
    col(c, "t", "s", "time of the sample");
    for (int jn = 1; jn < n; ++jn) {
      const std::string k = std::to_string(jn), l = " of joint " + k + " (between links " + k +
                                                    " and " + std::to_string(jn + 1) + ")";
      col(c, "alpha_h_" + k, "rad", "measured horizontal cardan angle" + l + " (eq. 53)");
      col(c, "alpha_v_" + k, "rad", "measured vertical cardan angle" + l + " (eq. 53)");
      col(c, "alpha_h_ref_" + k, "rad", "the gait's horizontal reference" + l + " at t (eq. 63)");
      col(c, "alpha_v_ref_" + k, "rad", "the gait's vertical reference" + l + " at t");
      col(c, "tau_h_" + k, "N m", "PD torque about e_y of the rear link" + l + " (eq. 61)");
      col(c, "tau_v_" + k, "N m", "PD torque about e_x of the front link" + l + " (eq. 62)");
    }
    j["joints.csv"] = c;
  }
  if (outputs.contacts) {
    json c = json::array();
    col(c, "t", "s", "end of the sample interval (the previous sample's t to t)");
    col(c, "link", "", "link, 1-based (1 = tail)");
    col(c, "target", "", "ground_front, ground_rear or obstacle_J (1-based)");
    for (const char* a : {"x", "y", "z"})
      col(c, a, "m",
          std::string(a) + " of the contact point in I (the contact's last step in the interval)");
    for (const char* a : {"nx", "ny", "nz"})
      col(c, a, "1",
          std::string(
              "component of the unit normal (towards the link) of the summed normal impulse"));
    col(c, "fn", "N", "normal impulse summed over the interval, divided by its length");
    for (const char* a : {"ft_x", "ft_y", "ft_z"})
      col(c, a, "N",
          std::string("friction impulse summed over the interval, divided by its length, in I"));
    col(c, "gap", "m", "gap g(q_M) of the contact's last step in the interval");
    col(c, "mode", "", "stick, slip or open (no normal impulse) in the contact's last step");
    j["contacts.csv"] = c;
  }
  if (outputs.energy) {
    json c = json::array();
    col(c, "t", "s", "time of the sample");
    col(c, "kinetic", "J", "kinetic energy 1/2 u^T M u");
    col(c, "potential", "J", "potential energy of gravity -sum_i m_i g . r_Gi");
    col(c, "actuator_work", "J", "net work of the joint torques from t = 0: sum dt u_mid^T tau_C");
    col(c, "actuator_energy", "J",
        "sum dt sum_j |tau_j rate_j| from t = 0 (both axes of every joint)");
    col(c, "friction_loss", "J", "-sum Lambda_T . gamma_T,mid from t = 0 (contact friction)");
    col(c, "impact_loss", "J", "-sum Lambda_N gamma_N,mid from t = 0 (normal impulses)");
    col(c, "balance_error", "J",
        "kinetic + potential - (kinetic + potential at t = 0) - actuator_work + friction_loss + "
        "impact_loss");
    j["energy.csv"] = c;
  }
  return j;
}

}  // namespace snake::io
