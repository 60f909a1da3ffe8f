#include "engine/kinematics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "engine/link_motion.hpp"
#include "engine/state.hpp"

namespace snake {

Mat3 skew(const Vec3& a) {
  Mat3 S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

Eigen::Matrix<double, 3, 4> H_of(const Vec4& p) {
  const Vec3 e = p.tail<3>();
  Eigen::Matrix<double, 3, 4> H;
  H.col(0) = -e;
  H.rightCols<3>() = skew(e) + p(0) * Mat3::Identity();
  return H;
}

namespace {
// The bodies of Hbar_of(), rotation() and p_dot(), inline here for link_poses and advance
// (issue 29: the calls were a fifth of those loops); the same expressions, so the same bytes.
inline Eigen::Matrix<double, 3, 4> hbar_of(const Vec4& p) {
  const Vec3 e = p.tail<3>();
  Eigen::Matrix<double, 3, 4> Hb;
  Hb.col(0) = -e;
  Hb.rightCols<3>() = -skew(e) + p(0) * Mat3::Identity();
  return Hb;
}

inline Mat3 rotation_of(const Vec4& p) {
  // H Hbar^T expanded: 2 e e^T + (e0^2 - e.e) I + 2 e0 e~.
  const double e0 = p(0);
  const Vec3 e = p.tail<3>();
  return 2.0 * e * e.transpose() + (e0 * e0 - e.squaredNorm()) * Mat3::Identity() +
         2.0 * e0 * skew(e);
}

inline Vec4 p_dot_of(const Vec4& p, const Vec3& omega_B) {
  return 0.5 * hbar_of(p).transpose() * omega_B;
}
}  // namespace

Eigen::Matrix<double, 3, 4> Hbar_of(const Vec4& p) { return hbar_of(p); }

Mat3 rotation(const Vec4& p) { return rotation_of(p); }

Vec4 p_dot(const Vec4& p, const Vec3& omega_B) { return p_dot_of(p, omega_B); }

Vec4 euler_parameters(const Mat3& R) {
  // Shepperd's method: pick the largest of the four squared parameters for stability.
  const double tr = R.trace();
  const double c[4] = {1.0 + tr, 1.0 + 2.0 * R(0, 0) - tr, 1.0 + 2.0 * R(1, 1) - tr,
                       1.0 + 2.0 * R(2, 2) - tr};
  int k = 0;
  for (int j = 1; j < 4; ++j)
    if (c[j] > c[k]) k = j;
  const double s = 2.0 * std::sqrt(c[k]);
  Vec4 p;
  switch (k) {
    case 0:
      p << 0.25 * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s;
      break;
    case 1:
      p << (R(2, 1) - R(1, 2)) / s, 0.25 * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s;
      break;
    case 2:
      p << (R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, 0.25 * s, (R(1, 2) + R(2, 1)) / s;
      break;
    default:
      p << (R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, 0.25 * s;
      break;
  }
  if (p(0) < 0.0) p = -p;
  return p.normalized();
}

namespace {
// Pose of link i written in place (link_poses: no copy of a returned pose). The loops here read
// q and u through local pointers and counts: Eigen's packet stores may alias anything, so the
// vectors' data pointers and model.n would be reloaded after every store.
inline void pose_into(const double* q, int i, LinkPose& P) {
  P.r_G = Eigen::Map<const Vec3>(q + 7 * i);
  P.p = Eigen::Map<const Vec4>(q + 7 * i + 3).normalized();
  P.R = rotation_of(P.p);
  P.e_z = P.R.col(2);
}
}  // namespace

LinkPose link_pose(const Eigen::VectorXd& q, int i) {
  LinkPose P;
  pose_into(q.data(), i, P);
  return P;
}

void link_poses(const Model& model, const Eigen::VectorXd& q, LinkPose* out) {
  assert(q.size() >= 7 * model.n && (out != nullptr || model.n == 0));
  const double* qd = q.data();
  const int n = model.n;
  for (int i = 0; i < n; ++i) pose_into(qd, i, out[i]);
}

void q_dot(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& u,
           Eigen::VectorXd& qdot) {
  for (int i = 0; i < model.n; ++i) {
    qdot.segment<3>(7 * i) = u.segment<3>(6 * i);
    qdot.segment<4>(7 * i + 3) = p_dot_of(q.segment<4>(7 * i + 3), u.segment<3>(6 * i + 3));
  }
}

void advance(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& u, double h,
             Eigen::VectorXd& q_out) {
  using CMap3 = Eigen::Map<const Vec3>;
  const double* qd = q.data();  // q_out may alias q: link i is read before it is written
  const double* ud = u.data();
  double* qo = q_out.data();
  const int n = model.n;
  for (int i = 0; i < n; ++i) {
    const Vec4 p = Eigen::Map<const Vec4>(qd + 7 * i + 3);
    const Vec4 pd = p_dot_of(p, CMap3(ud + 6 * i + 3));
    Eigen::Map<Vec3>(qo + 7 * i) = CMap3(qd + 7 * i) + h * CMap3(ud + 6 * i);
    Eigen::Map<Vec4>(qo + 7 * i + 3) = p + h * pd;
  }
}

void displace(const Model& model, Eigen::VectorXd& q, const Eigen::VectorXd& delta) {
  double* qd = q.data();  // local pointers, as link_poses
  const double* dd = delta.data();
  const int n = model.n;
  for (int i = 0; i < n; ++i) displace_link(qd + 7 * i, dd + 6 * i);
}

void normalize_quaternions(const Model& model, Eigen::VectorXd& q) {
  double* qd = q.data();
  const int n = model.n;
  for (int i = 0; i < n; ++i) Eigen::Map<Vec4>(qd + 7 * i + 3).normalize();
}

Vec3 center_of_gravity(const Model& model, const Eigen::VectorXd& q) {
  Vec3 c = Vec3::Zero();
  if (model.uniform()) {
    for (int i = 0; i < model.n; ++i) c += q.segment<3>(7 * i);
    return c / model.n;
  }
  for (int i = 0; i < model.n; ++i) c += model.body(i).m * q.segment<3>(7 * i);
  return c / model.total_mass();
}

std::vector<double> start_offsets(const Model& model) {
  std::vector<double> s(static_cast<std::size_t>(std::max(model.n, 0)), 0.0);
  if (model.uniform()) {
    for (int i = 0; i < model.n; ++i)
      s[static_cast<std::size_t>(i)] = (i - 0.5 * (model.n - 1)) * model.link.L;
    return s;
  }
  double moment = 0.0;
  for (int i = 1; i < model.n; ++i)
    s[static_cast<std::size_t>(i)] =
        s[static_cast<std::size_t>(i) - 1] + 0.5 * (model.body(i - 1).L + model.body(i).L);
  for (int i = 0; i < model.n; ++i) moment += model.body(i).m * s[static_cast<std::size_t>(i)];
  const double offset = moment / model.total_mass();
  for (double& v : s) v -= offset;
  return s;
}

State initial_state(const Model& model, const StartParams& start) {
  State s;
  s.t = 0.0;
  s.q.resize(7 * model.n);
  s.u.setZero(6 * model.n);
  Vec3 h(std::cos(start.heading), std::sin(start.heading), 0.0);  // e_z^B: the heading
  Vec3 up = Vec3::UnitZ();
  // The links' axes on one line at height + the largest radius: only the thickest links touch.
  const double r_max = model.max_radius();
  Vec3 c(start.position.x(), start.position.y(), start.height + r_max);
  if (model.has_ground && model.ground_slope != 0.0) {
    // On the inclined plane: the heading projected onto it, e_y^B along its normal n, the CG
    // height + max L_SC along n from the plane's point below (x, y).
    up = model.ground_frame.col(2);
    h = (h - h.dot(up) * up).normalized();
    const double z_plane = -(up.x() * start.position.x() + up.y() * start.position.y()) / up.z();
    c = Vec3(start.position.x(), start.position.y(), z_plane) + (start.height + r_max) * up;
  }
  Mat3 R;
  R.col(2) = h;
  R.col(1) = up;                        // e_y^B normal to the ground: a flat snake
  R.col(0) = R.col(1).cross(R.col(2));  // right-handed
  const Vec4 p = euler_parameters(R);
  const std::vector<double> s_link = start_offsets(model);
  for (int i = 0; i < model.n; ++i) {
    const double s_i = s_link[static_cast<std::size_t>(i)];
    s.q.segment<3>(7 * i) = c + s_i * h;
    s.q.segment<4>(7 * i + 3) = p;
    s.u.segment<3>(6 * i) = start.velocity;
  }
  return s;
}

}  // namespace snake
