// The contact problem of one step on the snake's chain, in O(n) (section VI):
//   gamma = W^T u,  M u = M u_free + W Lambda + W_J Lambda_J,  W_J^T u = 0.
// Every contact row acts on one link, and the joints couple neighbouring links only, so:
//   * gamma(Lambda) is one pass over the contacts plus one block-tridiagonal joint solve;
//   * a Newton system (D_a + D_b G) d = rhs of the prox equations (60) is solved by eliminating
//     each link's contact rows locally (a small LU, with partial pivoting, of
//     K_i = D_a + D_b W_i^T M^-1 W_i), which leaves the link's response to joint forces, u_i = S_i
//     f_i + s_i with S_i 6x6; the joint impulses then solve a block-tridiagonal 4x4 system (W_J^T S
//     W_J) x = -W_J^T s, and the contact steps follow link by link. This is the same direction a
//     dense LU of the m x m Newton matrix gives, without ever forming G (which is dense: a push on
//     the tail moves the head).
// The dense G is built only on request, for the projected Gauss-Seidel fallback.
// With implicit damping (engine/joint_damping.hpp) each joint has two soft rows besides its four
// bilateral ones, and M_J^-1 becomes the damped M_D^-1: the same elimination with 6x6 joint
// blocks (L^T S R + C) in step 2, so that u_E meets the damping law with the contact impulses
// included. G is then not symmetric for Damping::Body.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/block_thomas.hpp"
#include "engine/contact.hpp"
#include "engine/delassus.hpp"
#include "engine/force_directions.hpp"
#include "engine/joint_damping.hpp"
#include "engine/joint_system.hpp"

namespace snake {

class ChainDelassus final : public DelassusOperator {
 public:
  using Mat6 = Eigen::Matrix<double, 6, 6>;

  /// Sizes the buffers for n links and up to `max_rows` contact rows (outside the time step;
  /// setup grows them if a step ever needs more).
  void reserve(const Model& model, int max_contacts, int max_rows);

  /// The problem of one step: `joints` factored at the step's configuration, the active
  /// contacts, their force directions W and their rows, and the joint-consistent free velocity
  /// u_free (6n). Keeps
  /// pointers to all of them until the next setup. `normal_offset` (may be null) adds a
  /// constant to each contact's gamma_N (the predictive contacts' g / dt). `damping` (null: the
  /// paper's explicit damping) factored at the same configuration, when u_free met its soft
  /// rows: the contact impulses' velocities then meet them too.
  void setup(const JointSystem& joints, const ContactPoint* contacts, const ForceDirections* W,
             const ContactRows* rows, int n_contacts, const Eigen::VectorXd& u_free,
             const double* normal_offset = nullptr, const JointDamping* damping = nullptr);

  int rows() const override { return m_; }
  void gamma(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
             Eigen::Ref<Eigen::VectorXd> gamma) override;
  bool solve_newton(const NewtonBlocks& J, const Eigen::Ref<const Eigen::VectorXd>& rhs,
                    Eigen::Ref<Eigen::VectorXd> d, Eigen::Ref<Eigen::VectorXd> dgamma) override;
  /// A new right-hand side on the last factored Newton matrix: the per-link LU solves and the
  /// block Thomas sweeps only, about a third of solve_newton's instructions.
  bool resolve_newton(const Eigen::Ref<const Eigen::VectorXd>& rhs, Eigen::Ref<Eigen::VectorXd> d,
                      Eigen::Ref<Eigen::VectorXd> dgamma) override;
  double diagonal_scale() const override { return diag_scale_; }
  /// The dense G for the Gauss-Seidel fallback, allocated on its first use (never up front:
  /// (12 n)^2 doubles would not fit for thousands of links). Empty (0 x 0) when the problem
  /// has more than kMaxDenseRows rows or the memory cannot be had: the fallback is skipped.
  Eigen::Ref<const Eigen::MatrixXd> dense_G() override;
  /// The largest contact problem given a dense fallback: G is 8 m^2 bytes (134 MB) and
  /// building it costs m^2 (n - 1) / 2 flops, seconds at this size.
  static constexpr int kMaxDenseRows = 4096;
  Eigen::Ref<const Eigen::VectorXd> offset() const override { return c_.head(m_); }

  /// u = u_free + M_J^-1 W Lambda: the end velocities the impulses give (6n). Reuses the
  /// last gamma() evaluation when it was at the same Lambda (the solver's last call is).
  void velocity(const Eigen::Ref<const Eigen::VectorXd>& Lambda, Eigen::VectorXd& u);
  /// With damping: adds to `torque` (n - 1) the damping torques [N m] the contact impulses of
  /// the last velocity() add (the soft rows' impulses in M_D^-1 W Lambda, over dt).
  void add_damping_torques(double dt, JointCommand* torque) const;

 private:
  using Mat63 = Eigen::Matrix<double, 6, 3>;
  using Mat37 = Eigen::Matrix<double, 3, 7>;
  void grow(int n_contacts, int m_rows);
  template <int NL>
  void eliminate_link(const NewtonBlocks& J, const Eigen::Ref<const Eigen::VectorXd>& rhs, int i);
  // setup: link i's rows T_i.
  template <int NL>
  void local_rows(int i);
  template <int NL>
  void solve_link(const Eigen::Ref<const Eigen::VectorXd>& rhs, int i);
  // Step 3 of a Newton solve: the contact steps d and dgamma = G d from the joint impulses.
  bool contact_steps(Eigen::Ref<Eigen::VectorXd> d, Eigen::Ref<Eigen::VectorXd> dgamma);
  // v_ = M_J^-1 W Lambda (M_D^-1 with damping).
  void mobility(const Eigen::Ref<const Eigen::VectorXd>& Lambda);
  // Step 2 of a Newton solve with damping: the joint and soft-row impulses from the link
  // responses (the system factored first when `factor`).
  void damped_joint_impulses(bool factor);
  // The force on link i of those impulses.
  Vec6 damped_joint_force(int i) const;
  // dense_G with damping, column by column from the mobility of each row.
  void dense_G_damped(Eigen::Ref<Eigen::MatrixXd> G);

  const JointSystem* joints_ = nullptr;
  const JointDamping* damping_ = nullptr;  // null: the bilateral joint rows only
  const ContactRows* rows_ = nullptr;
  const Eigen::VectorXd* u_free_ = nullptr;
  int n_ = 0, nc_ = 0, m_ = 0;
  double diag_scale_ = 0.0;
  // Diagonal of M_i^-1 (47) of link i (the joint system's).
  const Vec6& Minv(int i) const { return joints_->Minv[static_cast<std::size_t>(i)]; }

  // The contacts of each link: link_contacts_[link_start_[i] .. link_start_[i+1]). Every
  // contact is handled as a 3-row block; a frictionless contact's two tangent rows are
  // padding (zero directions, identity Newton rows).
  std::vector<int> link_start_, link_contacts_, cursor_;
  std::vector<int> contact_link_;  // link of each contact
  std::vector<Mat63> W3_, Y3_;     // w and M^-1 w of each contact's rows
  Eigen::VectorXd c_;              // c = W^T u_free, by row

  // Each link's local system is nl = 3 k rows (k contacts) of `width` = padded(nl) + 8 doubles:
  // columns [0, nl) the link's block, zeros up to padded(nl), then 7 right-hand columns and a
  // zero, so that a row operation is a few whole SIMD vectors. Link i's rows start at
  // `offset` in local_delassus_ and augmented_, its nl x nl multipliers at `mult_offset` in
  // multipliers_. NL > 0: nl at compile time (k = NL / 3), 0: from the link's contact count.
  static constexpr int padded(int nl) { return (nl + 3) / 4 * 4; }
  struct LinkRows {
    int first = 0;                // the link's first entry in link_contacts_
    int k = 0;                    // its contacts
    int nl = 0;                   // its rows, 3 k
    int pad = 0;                  // padded(nl): where the right-hand columns start
    int width = 0;                // row length, pad + 8
    std::size_t offset = 0;       // its first row in local_delassus_ and augmented_
    std::size_t mult_offset = 0;  // its multipliers in multipliers_
  };
  template <int NL>
  LinkRows link_rows(int i) const {
    LinkRows L;
    L.first = link_start_[i];
    L.k = NL > 0 ? NL / 3 : link_start_[i + 1] - L.first;
    L.nl = 3 * L.k;
    L.pad = padded(L.nl);
    L.width = L.pad + 8;
    L.offset = row_offset_[i];
    L.mult_offset = mult_offset_[i];
    return L;
  }
  std::vector<std::size_t> row_offset_, mult_offset_;  // LinkRows::offset, mult_offset of each link
  // Per link: T_i = [W_i^T M^-1 W_i | 0 | W_i^T M^-1 | 0], setup()'s local Delassus rows.
  std::vector<double> local_delassus_;
  std::vector<double> W_rows_;  // scratch: W_i by rows (6 x nl)

  // Newton scratch
  std::vector<double> augmented_;     // per link: [K_i | D_b Y^T | rhs] reduced in place to U
  std::vector<double> multipliers_;   // per link: the multipliers and inverse pivots, nl x nl
  std::vector<int> piv_;              // row swaps, 3 per contact (in link order)
  std::vector<double> rhs_local_;     // a link's right-hand side when it has more contacts
  bool factored_ = false;             // a Newton matrix of this problem is factored
  std::vector<Mat37> contact_solve_;  // per contact: [K_i^-1 D_b Y^T | K_i^-1 rhs] after the solve
  // Link i's response to the joint forces f_i on it: u_i = S_i f_i + s_i.
  std::vector<Mat6> response_S_;
  std::vector<Vec6> response_s_;
  BlockThomas4 joint_thomas_;                   // the joint impulses' block-tridiagonal system
  std::vector<Eigen::Vector4d> joint_impulse_;  // its right-hand side, then the joint impulses
  BlockThomas6 damped_thomas_;                  // the same with damping's soft rows (6x6)
  std::vector<JointDamping::Vec6d> damped_impulse_;

  // gamma scratch; v_ = M_J^-1 W Lambda_v_ of the last evaluation
  Eigen::VectorXd v_, rhs_, lam_, Lambda_v_;
  Eigen::VectorXd damp_x_;  // 6 (n-1): with damping, the joint and soft-row impulses of v_
  bool v_valid_ = false;

  // dense fallback
  bool dense_valid_ = false;
  Eigen::MatrixXd G_, Qt_, Qd_;  // dense G; z = L^-1 W_J^T M^-1 W and D^-1 z by column
  std::vector<int> first_joint_;
};

}  // namespace snake
