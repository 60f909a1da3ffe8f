// Reference joint angles (section V-B).
#pragma once

#include "engine/model.hpp"

namespace snake {

/// alpha_h_i,r (eq. 63) for joint i (0-based, so (i-1) of the paper is `i` here):
///   A_h sin(omega_h t + i delta_h) + psi_h, with the amplitude ramped over ramp_time if set;
/// zero for the `none` gait.
double alpha_h_ref(const GaitParams& gait, int i, double t);
/// alpha_v_i,r = 0 for lateral undulation and for `none`.
inline double alpha_v_ref(const GaitParams&, int, double) { return 0.0; }

}  // namespace snake
