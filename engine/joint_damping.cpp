#include "engine/joint_damping.hpp"

#include <Eigen/LU>
#include <algorithm>

namespace snake {

void JointDamping::resize(const Model& model) {
  nj_ = std::max(model.n - 1, 0);
  const auto n = static_cast<std::size_t>(nj_);
  left_.resize(n);
  right_.resize(n);
  lower_.resize(n);
  D_inv_.resize(n);
  X_.resize(n);
  x_.resize(n);
}

void JointDamping::apply(const Model& model, double dt, const LinkPose* P,
                         const JointSystem& joints, Eigen::VectorXd& u, JointCommand* torque) {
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
  auto Minv = [&](int i) { return joints.Minv[static_cast<std::size_t>(i)].asDiagonal(); };
  // Block Thomas: D'_j = A_jj - A_(j,j-1) X_(j-1), X_j = D'_j^-1 A_(j,j+1),
  // y_j = D'_j^-1 (b_j - A_(j,j-1) y_(j-1)), b_j = -L_j^T u; then x_j = y_j - X_j x_(j+1).
  for (int j = 0; j < nj_; ++j) {
    const Mat12x6& L = left_[j];
    const Mat12x6& R = right_[j];
    Mat6 D;
    D.noalias() = L.topRows<6>().transpose() * Minv(j) * R.topRows<6>();
    D.noalias() += L.bottomRows<6>().transpose() * Minv(j + 1) * R.bottomRows<6>();
    D(4, 4) += 1.0;
    D(5, 5) += 1.0;
    Vec6d b = -(L.topRows<6>().transpose() * u.segment<6>(6 * j) +
                L.bottomRows<6>().transpose() * u.segment<6>(6 * (j + 1)));
    if (j > 0) {
      D.noalias() -= lower_[j] * X_[j - 1];
      b.noalias() -= lower_[j] * x_[j - 1];
    }
    D_inv_[j] = D.inverse();
    x_[j] = D_inv_[j] * b;
    if (j + 1 < nj_) {
      // A_(j,j+1) = L_j(link j+1)^T M^-1 R_(j+1)(link j+1), A_(j+1,j) the other way round.
      const Mat6 upper = L.bottomRows<6>().transpose() * Minv(j + 1) * right_[j + 1].topRows<6>();
      X_[j].noalias() = D_inv_[j] * upper;
    }
    if (j + 1 < nj_) {
      // left_[j + 1] is filled above: the lower block of the next row.
      lower_[j + 1].noalias() =
          left_[j + 1].topRows<6>().transpose() * Minv(j + 1) * R.bottomRows<6>();
    }
  }
  for (int j = nj_ - 2; j >= 0; --j) x_[j].noalias() -= X_[j] * x_[j + 1];
  for (int j = 0; j < nj_; ++j) {
    const Mat12x6& R = right_[j];
    u.segment<6>(6 * j) += Minv(j) * (R.topRows<6>() * x_[j]);
    u.segment<6>(6 * (j + 1)) += Minv(j + 1) * (R.bottomRows<6>() * x_[j]);
    if (torque != nullptr) {
      torque[j].h += x_[j](4) / dt;
      torque[j].v += x_[j](5) / dt;
    }
  }
}

}  // namespace snake
