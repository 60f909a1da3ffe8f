#include "engine/joint_system.hpp"

#include <algorithm>
#include <cmath>

#include "engine/dynamics.hpp"

namespace snake {

using Mat4 = Eigen::Matrix4d;

void JointSystem::resize(const Model& model) {
  nj = std::max(model.n - 1, 0);
  Minv = inverse_mass_diagonal(model);
  W_J.resize(nj);
  L_diag.resize(nj);
  L_sub.resize(nj);
  L_inv.resize(nj);
}

namespace {

// The Cholesky factor L of an SPD 4x4 S and its inverse, with one square root and one
// division per column (the factor is a chain of dependent operations; products beat
// divisions there). A non-positive pivot gives NaN, which the step reports.
void cholesky4(const Mat4& S, Mat4& L, Mat4& L_inv) {
  double inv_d[4];
  L.setZero();
  for (int j = 0; j < 4; ++j) {
    double d = S(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    const double l = std::sqrt(d);
    L(j, j) = l;
    inv_d[j] = 1.0 / l;
    for (int i = j + 1; i < 4; ++i) {
      double v = S(i, j);
      for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v * inv_d[j];
    }
  }
  L_inv.setZero();
  for (int c = 0; c < 4; ++c) {
    L_inv(c, c) = inv_d[c];
    for (int r = c + 1; r < 4; ++r) {
      double v = 0.0;
      for (int k = c; k < r; ++k) v += L(r, k) * L_inv(k, c);
      L_inv(r, c) = -v * inv_d[r];
    }
  }
}

// B_a^T Theta^-1 B_b for the rotational rows of two joint sides.
Mat4 rot_product(const Eigen::Matrix<double, 3, 4>& Ba, const Vec3& Theta_inv,
                 const Eigen::Matrix<double, 3, 4>& Bb) {
  return Ba.transpose() * Theta_inv.asDiagonal() * Bb;
}

}  // namespace

// A_ii = Wa_i^T M^-1 Wa_i + Wb_i^T M^-1 Wb_i,  A_(i,i+1) = Wb_i^T M^-1 Wa_(i+1). With the
// translational rows +-[I3 0] of each side, the translational parts are m^-1 diag(1,1,1,0)
// (twice on the diagonal, negated off it) and only the rotational rows need products.
void JointSystem::factor(const Model& model, const LinkPose* P) {
  for (int i = 0; i < nj; ++i) W_J[i] = joint_force_directions(model, P[i], P[i + 1]);
  const double m_inv = Minv(0);
  const Vec3 Theta_inv = Minv.tail<3>();
  Mat4 C_prev = Mat4::Zero();
  for (int i = 0; i < nj; ++i) {
    const auto Ba = W_J[i].block<3, 4>(3, 0);
    const auto Bb = W_J[i].block<3, 4>(9, 0);
    Mat4 S = rot_product(Ba, Theta_inv, Ba) + rot_product(Bb, Theta_inv, Bb);
    S.topLeftCorner<3, 3>().diagonal().array() += 2.0 * m_inv;
    if (i > 0) S.noalias() -= C_prev * C_prev.transpose();
    cholesky4(S, L_diag[i], L_inv[i]);
    if (i + 1 < nj) {
      Mat4 A_next = rot_product(Bb, Theta_inv, W_J[i + 1].block<3, 4>(3, 0));
      A_next.topLeftCorner<3, 3>().diagonal().array() -= m_inv;
      // C_i = A_(i+1,i) L_i^-T  <=>  C_i^T = L_i^-1 A_(i,i+1)
      C_prev = (L_inv[i] * A_next).transpose();
      L_sub[i] = C_prev;
    }
  }
}

void JointSystem::velocities(const Eigen::VectorXd& v, Eigen::VectorXd& b) const {
  for (int i = 0; i < nj; ++i)
    b.segment<4>(4 * i) = JointSide::front(W_J[i]).tr_times(v.data() + 6 * i) +
                          JointSide::rear(W_J[i]).tr_times(v.data() + 6 * (i + 1));
}

void JointSystem::add_impulse(const Eigen::VectorXd& x, Eigen::VectorXd& v) const {
  for (int i = 0; i < nj; ++i) {
    const Eigen::Vector4d xi = x.segment<4>(4 * i);
    v.segment<6>(6 * i) += Minv.cwiseProduct(JointSide::front(W_J[i]).times(xi));
    v.segment<6>(6 * (i + 1)) += Minv.cwiseProduct(JointSide::rear(W_J[i]).times(xi));
  }
}

void JointSystem::forward(int first, Eigen::Ref<Eigen::VectorXd> b) const {
  for (int i = first; i < nj; ++i) {
    Eigen::Vector4d r = b.segment<4>(4 * i);
    if (i > first) r -= L_sub[i - 1] * b.segment<4>(4 * (i - 1));
    b.segment<4>(4 * i).noalias() = L_inv[i] * r;
  }
}

void JointSystem::backward(Eigen::Ref<Eigen::VectorXd> y) const {
  for (int i = nj - 1; i >= 0; --i) {
    Eigen::Vector4d r = y.segment<4>(4 * i);
    if (i + 1 < nj) r.noalias() -= L_sub[i].transpose() * y.segment<4>(4 * (i + 1));
    y.segment<4>(4 * i).noalias() = L_inv[i].transpose() * r;  // L_i^-T r: products, no divisions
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
