#include "engine/gait.hpp"

#include <algorithm>
#include <cmath>

namespace snake {

namespace {

double ramp_of(const GaitParams& gait, double t) {
  return gait.ramp_time > 0.0 ? std::clamp(t / gait.ramp_time, 0.0, 1.0) : 1.0;
}

}  // namespace

double alpha_h_ref(const GaitParams& gait, int i, double t) {
  if (gait.type == GaitParams::Type::None || gait.type == GaitParams::Type::Reference) return 0.0;
  const double ramp = ramp_of(gait, t);
  return ramp * gait.A_h * std::sin(gait.omega_h * t + i * gait.delta_h) + gait.psi_h;  // (63)
}

double alpha_v_ref(const GaitParams& gait, int i, double t) {
  if (gait.type != GaitParams::Type::Sidewinding && gait.type != GaitParams::Type::Rolling)
    return 0.0;
  if (gait.A_v == 0.0) return gait.psi_v;
  const double ramp = ramp_of(gait, t);
  return ramp * gait.A_v * std::sin(gait.omega_v * t + i * gait.delta_v + gait.phi_v) + gait.psi_v;
}

TableSpan table_span(const GaitParams& gait, int n_joints, double t) {
  const std::vector<double>& T = gait.table_t;
  const std::size_t width = 2 * static_cast<std::size_t>(n_joints);
  TableSpan s;
  if (T.empty() || gait.table_values.size() != T.size() * width) return s;
  const std::size_t hi =
      static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
  if (hi == 0) {
    s.a = s.b = gait.table_values.data();
  } else if (hi == T.size()) {
    s.a = s.b = gait.table_values.data() + (T.size() - 1) * width;
  } else {
    s.a = gait.table_values.data() + (hi - 1) * width;
    s.b = s.a + width;
    s.w = (t - T[hi - 1]) / (T[hi] - T[hi - 1]);
  }
  return s;
}

JointReference gait_reference(const GaitParams& gait, int n_joints, int j, double t) {
  if (gait.type != GaitParams::Type::Reference)
    return {alpha_h_ref(gait, j, t), alpha_v_ref(gait, j, t)};
  const TableSpan s = table_span(gait, n_joints, t);
  return {s.value(j), s.value(n_joints + j)};
}

}  // namespace snake
