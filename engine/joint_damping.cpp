#include "engine/joint_damping.hpp"

#include <Eigen/LU>
#include <algorithm>

namespace snake {

void JointDamping::resize(const Model& model) {
  nj_ = std::max(model.n - 1, 0);
  const auto n = static_cast<std::size_t>(nj_);
  left_.resize(n);
  right_.resize(n);
  Minv_.resize(static_cast<std::size_t>(std::max(model.n, 0)));
  thomas_.resize(nj_);
  x_.resize(6 * nj_);
}

void JointDamping::factor(const Model& model, double dt, const LinkPose* P,
                          const JointSystem& joints) {
  joints_ = &joints;
  if (nj_ == 0) return;
  const ControlParams& k = model.control;
  const bool joint_rates = k.damping == ControlParams::Damping::Joint;
  const Vec3 e_x = Vec3::UnitX(), e_y = Vec3::UnitY();
  // The rows and directions of each joint: columns 0-3 W_J, 4 the h torque, 5 the v torque;
  // rows 0-5 link j, 6-11 link j+1.
  for (int j = 0; j < nj_; ++j) {
    const Mat3 R_rel = P[j].R.transpose() * P[j + 1].R;  // R^Bj_B(j+1)
    Mat12x6& R = right_[j];
    Mat12x6& L = left_[j];
    R.setZero();
    R.leftCols<4>() = joints.W_J[j];
    R.block<3, 1>(3, 4) = e_y;                       // (52): +tau_h e_y^Bj on link j
    R.block<3, 1>(9, 4) = -R_rel.transpose() * e_y;  // -tau_h on link j+1
    R.block<3, 1>(3, 5) = R_rel * e_x;               // +tau_v e_x^B(j+1) on link j
    R.block<3, 1>(9, 5) = -e_x;                      // -tau_v on link j+1
    L.setZero();
    L.leftCols<4>() = joints.W_J[j];
    if (joint_rates) {
      L.col(4) = R.col(4);
      L.col(5) = R.col(5);
    } else {
      L.block<3, 1>(3, 4) = e_y;   // (61): (omega_j)_2
      L.block<3, 1>(9, 5) = -e_x;  // (62): -(omega_(j+1))_1
    }
    L.col(4) *= k.K_hd * dt;
    L.col(5) *= k.K_vd * dt;
  }
  for (std::size_t i = 0; i < Minv_.size(); ++i) Minv_[i] = joints.Minv[i].asDiagonal();
  factor_system(Minv_.data(), thomas_);
}

// Block Thomas on A = L^T S R + C: A_jj = La_j^T S_j Ra_j + Lb_j^T S_(j+1) Rb_j + C,
// A_(j,j-1) = La_j^T S_j Rb_(j-1), A_(j,j+1) = Lb_j^T S_(j+1) Ra_(j+1) (a: rows 0-5, link j;
// b: rows 6-11, link j+1). A general LU inverse of each pivot: with Damping::Body A is not
// symmetric.
void JointDamping::factor_system(const Mat6* S, BlockThomas6& thomas) const {
  for (int j = 0; j < nj_; ++j) {
    const Mat12x6& L = left_[j];
    const Mat12x6& R = right_[j];
    const Mat6 LbS = L.bottomRows<6>().transpose() * S[j + 1];
    const Mat6 LaS = L.topRows<6>().transpose() * S[j];
    Mat6 D;
    D.noalias() = LaS * R.topRows<6>();
    D.noalias() += LbS * R.bottomRows<6>();
    D(4, 4) += 1.0;
    D(5, 5) += 1.0;
    if (j > 0) thomas.set_lower(j, LaS * right_[j - 1].bottomRows<6>());
    thomas.eliminate(j, D);
    const Mat6 D_inv = D.inverse();
    thomas.set_pivot_inverse(j, D_inv);
    if (j + 1 < nj_) thomas.set_upper(j, D_inv, LbS * right_[j + 1].topRows<6>());
  }
}

void JointDamping::remove_violation(Eigen::VectorXd& v, Eigen::VectorXd& x) const {
  if (nj_ == 0) return;
  const std::vector<Vec6>& Minv = joints_->Minv;
  thomas_.solve(
      nj_,
      [&](int j) -> Vec6d {
        return -rows_times(j, v.segment<6>(6 * j), v.segment<6>(6 * (j + 1)));
      },
      [&](int j) { return x.segment<6>(6 * j); });
  for (int j = 0; j < nj_; ++j) {
    const Vec6d x_j = x.segment<6>(6 * j);
    v.segment<6>(6 * j) += Minv[static_cast<std::size_t>(j)].cwiseProduct(force_front(j, x_j));
    v.segment<6>(6 * (j + 1)) +=
        Minv[static_cast<std::size_t>(j) + 1].cwiseProduct(force_rear(j, x_j));
  }
}

void JointDamping::add_torques(const Eigen::VectorXd& x, double dt, JointCommand* torque) const {
  if (torque == nullptr) return;
  for (int j = 0; j < nj_; ++j) {
    torque[j].h += x(6 * j + 4) / dt;
    torque[j].v += x(6 * j + 5) / dt;
  }
}

void JointDamping::apply(const Model& model, double dt, const LinkPose* P,
                         const JointSystem& joints, Eigen::VectorXd& u, JointCommand* torque) {
  factor(model, dt, P, joints);
  remove_violation(u, x_);
  add_torques(x_, dt, torque);
}

}  // namespace snake
