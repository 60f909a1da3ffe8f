// The joints of the chain as one linear system (sections III-C and VI): the force directions
// W_J of all n-1 joints at one configuration and the block LDL^T factor of
//   A = W_J^T M^-1 W_J,
// which is block tridiagonal with 4x4 blocks (joint i touches links i and i+1 only), so it is
// factored and solved in O(n) (block Thomas: one 4x4 inverse per joint, and products; no
// square roots, whose latency dominated a scalar Cholesky along the chain). Used to make
// velocities joint-consistent (gamma_J = 0), to apply M_J^-1 (the inverse mass on
// joint-consistent velocities), and by the joint projection.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/block_thomas.hpp"
#include "engine/joints.hpp"
#include "engine/kinematics.hpp"
#include "engine/model.hpp"

namespace snake {

using Mat43 = Eigen::Matrix<double, 4, 3>;

/// The structure of one side of a joint's W_J (eq. 40, 42): its translational rows are
/// +-[I3 0] (+ for the link in front of the joint, rows 0-2, - for the one behind, rows 6-8),
/// its rotational rows B (3x4) are dense. These helpers use it to halve the products, on
/// B^T (4x3, contiguous columns: the products are whole 4-vectors) and on whole columns
/// (partial stores read back whole stall on store forwarding in these latency-bound chains).
/// The 4x6 products are inlined by force (issue 29): as calls (GCC's choice) each result went
/// through memory; inline, the chain's Newton sweep keeps them in registers.
struct JointSide {
  double sign;      // +1 rows 0-5 (link i), -1 rows 6-11 (link i+1)
  const double* W;  // W_J (12x4, column-major); B(k, c) = W[12 c + k]
  const Mat43* BT;  // B^T

  /// The two sides of a joint from its W_J block and the sides' B^T (JointSystem::front/rear,
  /// and the sweeps that hold the blocks' data pointers).
  static JointSide front_of(const Mat12x4& W_j, const Mat43& BT_j) {
    return {1.0, W_j.data() + 3, &BT_j};
  }
  static JointSide rear_of(const Mat12x4& W_j, const Mat43& BT_j) {
    return {-1.0, W_j.data() + 9, &BT_j};
  }

  double B(int k, int c) const { return W[12 * c + k]; }

  /// W^T v for a link velocity v (6).
  Eigen::Vector4d tr_times(const Vec6& v) const { return tr_times(v.data()); }
  Eigen::Vector4d tr_times(const double* v) const {
    Eigen::Vector4d r(sign * v[0], sign * v[1], sign * v[2], 0.0);
    r.noalias() += *BT * Eigen::Map<const Eigen::Vector3d>(v + 3);
    return r;
  }
  /// W x (6) for a joint impulse x (4).
  Vec6 times(const Eigen::Vector4d& x) const {
    Vec6 r;
    for (int c = 0; c < 3; ++c) r[c] = sign * x[c];
    for (int k = 0; k < 3; ++k)
      r[3 + k] = B(k, 0) * x[0] + B(k, 1) * x[1] + B(k, 2) * x[2] + B(k, 3) * x[3];
    return r;
  }
  /// W^T S (4x6) for a 6x6 S.
  EIGEN_ALWAYS_INLINE Eigen::Matrix<double, 4, 6> tr_times(
      const Eigen::Matrix<double, 6, 6>& S) const {
    Eigen::Matrix<double, 4, 6> r = sign * S.topRows<4>();
    r.row(3).setZero();
    r.noalias() += *BT * S.bottomRows<3>();
    return r;
  }
  /// X W (4x4) for a 4x6 X.
  EIGEN_ALWAYS_INLINE Eigen::Matrix4d right_times(const Eigen::Matrix<double, 4, 6>& X) const {
    Eigen::Matrix4d r;
    r.leftCols<3>() = sign * X.leftCols<3>();
    r.col(3).setZero();
    r.noalias() += X.rightCols<3>() * BT->transpose();
    return r;
  }
};

struct JointSystem {
  int nj = 0;                            // number of joints n - 1
  std::vector<Vec6> Minv;                // diagonal of M_i^-1 (47), link by link
  std::vector<Mat12x4> W_J;              // nj blocks (40), (42): rows 0-5 link i, 6-11 link i+1
  std::vector<Mat43> BT_front, BT_rear;  // B^T of each joint's two sides (rows 3-5, 9-11)
  // A = L D L^T with D block diagonal and L unit block lower bidiagonal, L_(i+1,i) = X_i^T,
  // as block Thomas factors (lower(i) = A_(i,i-1), pivot_inverse(i) = D_i^-1 with
  // D_i = A_ii - A_(i,i-1) D_(i-1)^-1 A_(i-1,i), X(i) = D_i^-1 A_(i,i+1)).
  BlockThomas4 thomas;

  JointSide front(int j) const { return JointSide::front_of(W_J[j], BT_front[j]); }
  JointSide rear(int j) const { return JointSide::rear_of(W_J[j], BT_rear[j]); }

  /// Sizes the blocks for a model (outside the time step), with W_J's constant entries.
  void resize(const Model& model);
  /// W_J at poses P (n of them: its pose-dependent entries) and the block LDL^T factor of A.
  void factor(const Model& model, const LinkPose* P);

  /// b = W_J^T v (4 nj rows).
  void velocities(const Eigen::VectorXd& v, Eigen::VectorXd& b) const;
  /// v += M^-1 W_J x.
  void add_impulse(const Eigen::VectorXd& x, Eigen::VectorXd& v) const;
  /// (M^-1 W_J x)_k, link k's part of add_impulse's sum for x (4 nj doubles): from the joint
  /// behind link k (its rear side), then the one in front (its front side), summed onto zero in
  /// add_impulse's order (so the same bits as add_impulse into a zero vector). Inline: the joint
  /// projection applies it link by link.
  EIGEN_ALWAYS_INLINE Vec6 link_impulse(int k, const double* x) const {
    Vec6 d = Vec6::Zero();
    if (k > 0)
      d += Minv[k].cwiseProduct(
          rear(k - 1).times(Eigen::Map<const Eigen::Vector4d>(x + 4 * (k - 1))));
    if (k < nj)
      d += Minv[k].cwiseProduct(front(k).times(Eigen::Map<const Eigen::Vector4d>(x + 4 * k)));
    return d;
  }
  /// L z = b in place (L unit lower), starting at joint block `first` (the blocks of b
  /// before it are zero). Then b^T A^-1 c = z_b^T D^-1 z_c.
  void forward(int first, Eigen::Ref<Eigen::VectorXd> b) const;
  /// x = A^-1 b in place.
  void solve(Eigen::Ref<Eigen::VectorXd> b) const;
  /// v <- v - M^-1 W_J A^-1 W_J^T v: the joint-consistent part of v (W_J^T v = 0 after).
  /// `rhs` and `lambda` (4 nj) are scratch; lambda ends as the joint impulse applied.
  void remove_violation(Eigen::VectorXd& v, Eigen::VectorXd& rhs, Eigen::VectorXd& lambda) const;
};

}  // namespace snake
