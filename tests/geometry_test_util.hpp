// Helpers shared by the geometry tests: random link states, finite differences along qdot = F(q) u.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "engine/kinematics.hpp"
#include "engine/model.hpp"
#include "tests/support/scenes.hpp"

namespace snake::geometry::testing {

/// The paper's link capsule: sphere centres L_GS = 0.1016 m from G, radius L_SC = 0.0795 m.
inline const LinkShape kLink{0.1016, 0.0795};

/// A box obstacle centred at (x, y) on the ground, of size (sx, sy, sz), turned by yaw [rad].
inline Obstacle make_box(double x, double y, double sx, double sy, double sz, double yaw) {
  return scenes::box(x, y, Vec3(sx, sy, sz), yaw);
}

/// A one-link model, for kinematics of a single link (q: 7, u: 6).
inline Model one_link_model() {
  Model m;
  m.n = 1;
  return m;
}

inline Vec4 random_quaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Vec4 p(N(rng), N(rng), N(rng), N(rng));
  p.normalize();
  if (p(0) < 0.0) p = -p;
  return p;
}

inline Vec4 quaternion_of(const Mat3& R) { return euler_parameters(R); }

inline Eigen::VectorXd q_of(const Vec3& r_G, const Vec4& p) {
  Eigen::VectorXd q(7);
  q << r_G, p;
  return q;
}

inline LinkPose pose_of(const Vec3& r_G, const Vec4& p) { return link_pose(q_of(r_G, p), 0); }

/// Pose with link axis e_z^B = axis (unit) and a random spin about it.
inline LinkPose pose_with_axis(const Vec3& r_G, const Vec3& axis, double spin) {
  const Eigen::Quaterniond qa = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis);
  const Mat3 R = qa.toRotationMatrix() * Eigen::AngleAxisd(spin, Vec3::UnitZ()).toRotationMatrix();
  return pose_of(r_G, euler_parameters(R));
}

inline Vec6 random_u(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Vec6 u;
  for (int k = 0; k < 6; ++k) u(k) = N(rng);
  return u;
}

/// Poses at q -/+ h F(q) u (snake::advance), for central differences.
inline void stencil(const LinkPose& P, const Vec6& u, double h, LinkPose& minus, LinkPose& plus) {
  const Model m = one_link_model();
  const Eigen::VectorXd q = q_of(P.r_G, P.p);
  Eigen::VectorXd uu = u, qm(7), qp(7);
  advance(m, q, uu, -h, qm);
  advance(m, q, uu, h, qp);
  minus = link_pose(qm, 0);
  plus = link_pose(qp, 0);
}

/// Central difference of f(pose) along u.
template <class F>
double directional_fd(const LinkPose& P, const Vec6& u, double h, F f) {
  LinkPose m, p;
  stencil(P, u, h, m, p);
  return (f(p) - f(m)) / (2.0 * h);
}

/// Central difference of dir . x(t) for the material point that is at `point` (in I) at P.
inline double point_velocity_fd(const LinkPose& P, const Vec3& point, const Vec3& dir,
                                const Vec6& u, double h) {
  const Vec3 b = P.R.transpose() * (point - P.r_G);  // body coordinates of the material point
  return directional_fd(P, u, h, [&](const LinkPose& Q) { return dir.dot(Q.r_G + Q.R * b); });
}

/// Tiny OBJ reader (v and f lines, triangles only, 1-based indices).
inline bool read_obj(const std::string& path, std::vector<Eigen::Vector3d>& v,
                     std::vector<Eigen::Vector3i>& f) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Eigen::Vector3d p;
      s >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (tag == "f") {
      Eigen::Vector3i t;
      s >> t.x() >> t.y() >> t.z();
      f.push_back(t - Eigen::Vector3i::Ones());
    }
  }
  return !v.empty() && !f.empty();
}

/// Whether two contacts are the same bytes (every field a detector sets).
inline bool same_contact_bytes(const ContactPoint& a, const ContactPoint& b) {
  return a.link == b.link && a.target == b.target && a.feature == b.feature &&
         a.element == b.element && std::memcmp(&a.g, &b.g, sizeof a.g) == 0 && a.point == b.point &&
         a.normal == b.normal && a.t1 == b.t1 && a.t2 == b.t2 && a.axis_point == b.axis_point &&
         std::memcmp(&a.axis_s, &b.axis_s, sizeof a.axis_s) == 0 && a.normal_form == b.normal_form;
}

/// A link lying near the horizontal: its axis at heading yaw, tilted down by pitch [rad].
inline LinkPose lying_pose(const Vec3& r, double yaw, double pitch) {
  LinkPose P;
  const Eigen::Quaterniond q =
      Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(M_PI / 2 + pitch, Vec3::UnitY());
  P.r_G = r;
  P.p = Vec4(q.w(), q.x(), q.y(), q.z());
  P.R = q.toRotationMatrix();
  P.e_z = P.R.col(2);
  return P;
}

}  // namespace snake::geometry::testing
