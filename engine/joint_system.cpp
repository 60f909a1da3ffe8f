#include "engine/joint_system.hpp"

#include <algorithm>
#include <cassert>

#include "engine/dense_lu.hpp"
#include "engine/dynamics.hpp"

namespace snake {

using Mat4 = Eigen::Matrix4d;

void JointSystem::resize(const Model& model) {
  nj = std::max(model.n - 1, 0);
  Minv.resize(static_cast<std::size_t>(std::max(model.n, 0)));
  for (int i = 0; i < model.n; ++i)
    Minv[static_cast<std::size_t>(i)] = inverse_mass_diagonal(model, i);
  W_J.resize(nj);
  BT_front.resize(nj);
  BT_rear.resize(nj);
  for (int i = 0; i < nj; ++i) joint_constant_directions(W_J[i], BT_front[i], BT_rear[i]);
  thomas.resize(nj);
}

// A_ii = Wa_i^T M^-1 Wa_i + Wb_i^T M^-1 Wb_i,  A_(i,i+1) = Wb_i^T M^-1 Wa_(i+1). With the
// translational rows +-[I3 0] of each side, the translational parts are m^-1 diag(1,1,1,0)
// (twice on the diagonal, negated off it) and only the rotational rows need products.
void JointSystem::factor(const Model& model, const LinkPose* P) {
  assert(nj == std::max(model.n - 1, 0) && (P != nullptr || model.n == 0));
  for (int i = 0; i < nj; ++i)
    joint_pose_directions(model, i, P[i], P[i + 1], W_J[i], BT_front[i], BT_rear[i]);
  if (nj == 0) return;
  // B_a^T Theta^-1 B_b = (Ba^T Theta^-1) (Bb^T)^T: 4x3 times 3x4, column by column. Joint i
  // joins link i (side a, in front of it) and link i+1 (side b).
  // Local pointers: Eigen's packet stores may alias anything (see velocities).
  const Vec6* Mi = Minv.data();
  const Mat43* Ba = BT_front.data();
  const Mat43* Bb = BT_rear.data();
  for (int i = 0; i < nj; ++i) {
    const Vec6& Minv_a = Mi[i];
    const Vec6& Minv_b = Mi[i + 1];
    const Vec3 Theta_inv_a = Minv_a.tail<3>(), Theta_inv_b = Minv_b.tail<3>();
    const double m_inv_b = Minv_b(0);
    const Mat43& BaT = Ba[i];
    const Mat43& BbT = Bb[i];
    const Mat43 BbTs = BbT * Theta_inv_b.asDiagonal();
    Mat4 D;
    D.noalias() = (BaT * Theta_inv_a.asDiagonal()) * BaT.transpose();
    D.noalias() += BbTs * BbT.transpose();
    D.topLeftCorner<3, 3>().diagonal().array() += Minv_a(0) + m_inv_b;  // 2 m^-1 if uniform
    thomas.eliminate(i, D);
    // D_i is SPD (a Schur complement of the SPD A): a cofactor inverse, one division.
    const Mat4 D_inv = spd_inverse4(D);
    thomas.set_pivot_inverse(i, D_inv);
    if (i + 1 < nj) {
      Mat4 A_next;
      A_next.noalias() = BbTs * Ba[i + 1].transpose();  // A_(i,i+1)
      A_next.topLeftCorner<3, 3>().diagonal().array() -= m_inv_b;
      thomas.set_lower(i + 1, A_next.transpose());
      thomas.set_upper(i, D_inv, A_next);
    }
  }
}

// The sweeps here read the blocks and vectors through local pointers: Eigen's packet stores
// may alias anything, so member and Ref data pointers would be reloaded after every store.
void JointSystem::velocities(const Eigen::VectorXd& v, Eigen::VectorXd& b) const {
  const Mat12x4* W = W_J.data();
  const Mat43* Ba = BT_front.data();
  const Mat43* Bb = BT_rear.data();
  const double* vd = v.data();
  double* bd = b.data();
  for (int i = 0; i < nj; ++i) {
    const JointSide front_i = JointSide::front_of(W[i], Ba[i]);
    const JointSide rear_i = JointSide::rear_of(W[i], Bb[i]);
    Eigen::Map<Eigen::Vector4d>(bd + 4 * i) =
        front_i.tr_times(vd + 6 * i) + rear_i.tr_times(vd + 6 * (i + 1));
  }
}

void JointSystem::add_impulse(const Eigen::VectorXd& x, Eigen::VectorXd& v) const {
  const Mat12x4* W = W_J.data();
  const Mat43* Ba = BT_front.data();
  const Mat43* Bb = BT_rear.data();
  const Vec6* Mi = Minv.data();
  const double* xd = x.data();
  double* vd = v.data();
  for (int i = 0; i < nj; ++i) {
    const JointSide front_i = JointSide::front_of(W[i], Ba[i]);
    const JointSide rear_i = JointSide::rear_of(W[i], Bb[i]);
    const Eigen::Vector4d xi = Eigen::Map<const Eigen::Vector4d>(xd + 4 * i);
    Eigen::Map<Vec6>(vd + 6 * i) += Mi[i].cwiseProduct(front_i.times(xi));
    Eigen::Map<Vec6>(vd + 6 * (i + 1)) += Mi[i + 1].cwiseProduct(rear_i.times(xi));
  }
}

void JointSystem::forward(int first, Eigen::Ref<Eigen::VectorXd> b) const {
  for (int i = first + 1; i < nj; ++i)
    b.segment<4>(4 * i).noalias() -= thomas.X(i - 1).transpose() * b.segment<4>(4 * (i - 1));
}

void JointSystem::solve(Eigen::Ref<Eigen::VectorXd> b) const {
  double* bd = b.data();  // by value: not reloaded through the Ref after every store
  auto block = [bd](int i) { return Eigen::Map<Eigen::Vector4d>(bd + 4 * i); };
  thomas.solve(
      nj, [&](int i) -> Eigen::Vector4d { return block(i); }, block);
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
