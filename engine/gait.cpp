#include "engine/gait.hpp"

#include <algorithm>
#include <cmath>

namespace snake {

double alpha_h_ref(const GaitParams& gait, int i, double t) {
  if (gait.type == GaitParams::Type::None) return 0.0;
  const double ramp = gait.ramp_time > 0.0 ? std::clamp(t / gait.ramp_time, 0.0, 1.0) : 1.0;
  return ramp * gait.A_h * std::sin(gait.omega_h * t + i * gait.delta_h) + gait.psi_h;  // (63)
}

}  // namespace snake
