// The pose of a link as geometry sees it: centre of gravity, Euler parameters, rotation and
// axis (section II-A of the paper). The engine computes poses from q (engine/kinematics.hpp);
// geometry only reads them.
#pragma once

#include <Eigen/Core>

namespace snake {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Pose of link i as read from q (p normalised).
struct LinkPose {
  Vec3 r_G;  // centre of gravity in I [m]
  Vec4 p;    // Euler parameters [-]
  Mat3 R;    // R_IB_i [-]
  Vec3 e_z;  // e_z^B_i in I: the link axis, rear to front [-]
};

/// Sphere centres S_F = r_G + L_GS e_z^B, S_R = r_G - L_GS e_z^B (eq. 13).
inline Vec3 S_F(const LinkPose& P, double L_GS) { return P.r_G + L_GS * P.e_z; }
inline Vec3 S_R(const LinkPose& P, double L_GS) { return P.r_G - L_GS * P.e_z; }

}  // namespace snake
