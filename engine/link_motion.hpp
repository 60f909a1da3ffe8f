// One link's displacement by a velocity-like 6-vector, inline: the body of displace()
// (engine/kinematics.hpp), which the joint projection (engine/joint_projection.cpp) applies link
// by link as it sums each link's displacement (issue 29). Inlined by force: as a call (GCC's
// choice in the projection) it cost more than the sweep it saved. The same expressions in both,
// so the same bytes.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "geometry/pose.hpp"

namespace snake {

/// Displaces one link's (r, p) (q_i: 7 doubles) by d (6 doubles): r += d_v, p rotated by
/// d_omega (exact exponential map), then p normalised.
EIGEN_ALWAYS_INLINE void displace_link(double* q_i, const double* d) {
  Eigen::Map<Vec3>(q_i) += Eigen::Map<const Vec3>(d);
  const Vec3 w = Eigen::Map<const Vec3>(d + 3);  // rotation vector in B_i
  const double a = w.norm();
  Vec4 dq;  // quaternion of the body-frame rotation exp(w~)
  if (a < 1e-3) {
    // Taylor series of cos(a/2) and sin(a/2)/a, exact to rounding below 1e-3 rad (the next
    // terms are below 1e-22): the projection's displacements are about 1e-7.
    const double a2 = a * a;
    dq << 1.0 - a2 / 8.0 + a2 * a2 / 384.0, (0.5 - a2 / 48.0 + a2 * a2 / 3840.0) * w;
  } else {
    dq << std::cos(0.5 * a), std::sin(0.5 * a) / a * w;
  }
  const Vec4 p = Eigen::Map<const Vec4>(q_i + 3);
  // p (x) dq: rotation R(p) R(dq), i.e. a rotation about body axes.
  Vec4 r;
  r(0) = p(0) * dq(0) - p.tail<3>().dot(dq.tail<3>());
  r.tail<3>() = p(0) * dq.tail<3>() + dq(0) * p.tail<3>() + p.tail<3>().cross(dq.tail<3>());
  Eigen::Map<Vec4>(q_i + 3) = r.normalized();
}

}  // namespace snake
