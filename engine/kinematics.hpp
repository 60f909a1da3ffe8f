// Kinematics with Euler parameters (section II-A): R = H Hbar^T (eq. 3), pdot = 1/2 Hbar^T omega_B,
// and the map qdot = F(q) u.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "engine/model.hpp"
#include "geometry/pose.hpp"

namespace snake {

/// Skew-symmetric matrix a~ with a~ b = a x b.
Mat3 skew(const Vec3& a);

/// H(p) = [-e, e~ + e0 I] (eq. 3), 3x4.
Eigen::Matrix<double, 3, 4> H_of(const Vec4& p);
/// Hbar(p) = [-e, -e~ + e0 I] (eq. 3), 3x4.
Eigen::Matrix<double, 3, 4> Hbar_of(const Vec4& p);
/// R_IB = H Hbar^T (eq. 3; the OCR dropped the transpose). Exact rotation for |p| = 1.
Mat3 rotation(const Vec4& p);
/// pdot = 1/2 Hbar^T omega_B.
Vec4 p_dot(const Vec4& p, const Vec3& omega_B);
/// Euler parameters of a rotation matrix (e0 >= 0).
Vec4 euler_parameters(const Mat3& R);

/// Pose of link i as read from q (p normalised); LinkPose is geometry/pose.hpp's.
LinkPose link_pose(const Eigen::VectorXd& q, int i);
/// All link poses at once; out must have size n.
void link_poses(const Model& model, const Eigen::VectorXd& q, LinkPose* out);

/// qdot = F(q) u for every link: rdot = v, pdot = 1/2 Hbar^T omega_B.
void q_dot(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& u,
           Eigen::VectorXd& qdot);
/// q_out = q + h F(q) u (a half step of the Moreau scheme when h = dt/2). q_out may alias q.
void advance(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& u, double h,
             Eigen::VectorXd& q_out);
/// Displace q by a velocity-like 6n vector delta: r += delta_v, p rotated by delta_omega (exact
/// exponential map), then p normalised. Used by the joint projection.
void displace(const Model& model, Eigen::VectorXd& q, const Eigen::VectorXd& delta);
/// Normalise every p_i in q.
void normalize_quaternions(const Model& model, Eigen::VectorXd& q);

/// Centre of gravity of the whole snake: sum m_i r_Gi / sum m_i (uniform links: the mean of
/// r_Gi, summed in that form) [m].
Vec3 center_of_gravity(const Model& model, const Eigen::VectorXd& q);

/// Where the straight start puts each G_i: its signed distance s_i from the snake's centre of
/// gravity along the heading (link n, the head, in front). Uniform links: s_i = (i - (n-1)/2) L.
/// Per-link bodies: G_(i+1) is L_i/2 + L_(i+1)/2 ahead of G_i (every joint closed) and the
/// mass-weighted mean of the s_i is 0.
std::vector<double> start_offsets(const Model& model);

/// The straight start of the contract: links along the heading, link n the head, the links'
/// axes on one line at z = height + max_i L_SC,i (uniform links: lowest points at `height`), CG
/// at position, every link with the given translational velocity.
struct State;
State initial_state(const Model& model, const StartParams& start);

}  // namespace snake
