#include "engine/joint_system.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

#include "engine/dynamics.hpp"

namespace snake {

using Mat4 = Eigen::Matrix4d;

void JointSystem::resize(const Model& model) {
  nj = std::max(model.n - 1, 0);
  Minv = inverse_mass_diagonal(model);
  W_J.resize(nj);
  L_diag.resize(nj);
  L_sub.resize(nj);
}

// A_ii = Wa_i^T M^-1 Wa_i + Wb_i^T M^-1 Wb_i,  A_(i,i+1) = Wb_i^T M^-1 Wa_(i+1).
void JointSystem::factor(const Model& model, const LinkPose* P) {
  for (int i = 0; i < nj; ++i) W_J[i] = joint_force_directions(model, P[i], P[i + 1]);
  Mat4 C_prev = Mat4::Zero();
  for (int i = 0; i < nj; ++i) {
    const auto Wa = W_J[i].topRows<6>();
    const auto Wb = W_J[i].bottomRows<6>();
    Mat4 S = Wa.transpose() * Minv.asDiagonal() * Wa + Wb.transpose() * Minv.asDiagonal() * Wb;
    if (i > 0) S -= C_prev * C_prev.transpose();
    Eigen::LLT<Mat4> llt(S);
    L_diag[i] = llt.matrixL();
    if (i + 1 < nj) {
      const Mat4 A_next = Wb.transpose() * Minv.asDiagonal() * W_J[i + 1].topRows<6>();
      // C_i = A_(i+1,i) L_i^-T  <=>  C_i^T = L_i^-1 A_(i,i+1)
      C_prev = L_diag[i].triangularView<Eigen::Lower>().solve(A_next).transpose();
      L_sub[i] = C_prev;
    }
  }
}

void JointSystem::velocities(const Eigen::VectorXd& v, Eigen::VectorXd& b) const {
  for (int i = 0; i < nj; ++i)
    b.segment<4>(4 * i) = W_J[i].topRows<6>().transpose() * v.segment<6>(6 * i) +
                          W_J[i].bottomRows<6>().transpose() * v.segment<6>(6 * (i + 1));
}

void JointSystem::add_impulse(const Eigen::VectorXd& x, Eigen::VectorXd& v) const {
  for (int i = 0; i < nj; ++i) {
    const Eigen::Vector4d xi = x.segment<4>(4 * i);
    v.segment<6>(6 * i) += Minv.cwiseProduct(W_J[i].topRows<6>() * xi);
    v.segment<6>(6 * (i + 1)) += Minv.cwiseProduct(W_J[i].bottomRows<6>() * xi);
  }
}

void JointSystem::forward(int first, Eigen::Ref<Eigen::VectorXd> b) const {
  for (int i = first; i < nj; ++i) {
    Eigen::Vector4d r = b.segment<4>(4 * i);
    if (i > first) r -= L_sub[i - 1] * b.segment<4>(4 * (i - 1));
    b.segment<4>(4 * i) = L_diag[i].triangularView<Eigen::Lower>().solve(r);
  }
}

void JointSystem::backward(Eigen::Ref<Eigen::VectorXd> y) const {
  for (int i = nj - 1; i >= 0; --i) {
    Eigen::Vector4d r = y.segment<4>(4 * i);
    if (i + 1 < nj) r -= L_sub[i].transpose() * y.segment<4>(4 * (i + 1));
    y.segment<4>(4 * i) = L_diag[i].transpose().triangularView<Eigen::Upper>().solve(r);
  }
}

void JointSystem::remove_violation(Eigen::VectorXd& v, Eigen::VectorXd& rhs,
                                   Eigen::VectorXd& lambda) const {
  if (nj == 0) return;
  velocities(v, rhs);
  solve(rhs);
  lambda = -rhs;
  add_impulse(lambda, v);
}

}  // namespace snake
