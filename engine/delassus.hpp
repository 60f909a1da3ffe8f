// The contact problem's linear part, gamma = G Lambda + c (G = W^T M_J^-1 W, the Delassus
// matrix after the joints are eliminated), seen by the prox solver only through what it does:
//   * evaluate gamma for given impulses,
//   * solve a Newton system (D_a + D_b G) d = rhs of the prox equations (60), where D_a and
//     D_b are block diagonal with one block per contact (its 1 or 3 rows),
//   * hand out G densely, for the Gauss-Seidel fallback only.
// ChainDelassus (engine/chain_delassus.hpp) does all three in O(n) on the snake's chain;
// DenseDelassus works from a given G (small problems and tests).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/contact_rows.hpp"

namespace snake {

/// The Newton matrix J = D_a + D_b G of (60), block by block: for contact k with rows
/// r = blocks[k].row .. row + nrows - 1, the rows r of J are D_a[k] E_r + D_b[k] G_r
/// (the top-left nrows x nrows of each 3x3 is used; D_a[k] may couple a contact's tangent
/// rows to its normal column, as slip does).
struct NewtonBlocks {
  const ContactRows* blocks = nullptr;
  int n_blocks = 0;
  const Eigen::Matrix3d* D_a = nullptr;
  const Eigen::Matrix3d* D_b = nullptr;
};

class DelassusOperator {
 public:
  virtual ~DelassusOperator() = default;
  virtual int rows() const = 0;
  /// gamma = G Lambda + c.
  virtual void gamma(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                     Eigen::Ref<Eigen::VectorXd> gamma) = 0;
  /// Solves (D_a + D_b G) d = rhs, and gives dgamma = G d with it (gamma is affine in
  /// Lambda, so a line search needs no further products). Returns false when singular.
  virtual bool solve_newton(const NewtonBlocks& J, const Eigen::Ref<const Eigen::VectorXd>& rhs,
                            Eigen::Ref<Eigen::VectorXd> d, Eigen::Ref<Eigen::VectorXd> dgamma) = 0;
  /// Solves the last solve_newton's matrix for a new right-hand side (a chord step of the
  /// Newton method). Returns false when there is no such factor (nothing solved).
  virtual bool resolve_newton(const Eigen::Ref<const Eigen::VectorXd>& /*rhs*/,
                              Eigen::Ref<Eigen::VectorXd> /*d*/,
                              Eigen::Ref<Eigen::VectorXd> /*dgamma*/) {
    return false;
  }
  /// A scale of G's diagonal (for the solver's proximal regularisation) [m/(N s)].
  virtual double diagonal_scale() const = 0;
  /// G and c densely (G may be built on the first call after a change of problem).
  virtual Eigen::Ref<const Eigen::MatrixXd> dense_G() = 0;
  virtual Eigen::Ref<const Eigen::VectorXd> offset() const = 0;
};

/// G and c given as dense matrices; the Newton system by a dense LU. Not for the time step of
/// large chains (O(m^3)); the reference the chain operator is tested against.
class DenseDelassus final : public DelassusOperator {
 public:
  /// Keeps references: G and c must outlive the operator.
  DenseDelassus(const Eigen::Ref<const Eigen::MatrixXd>& G,
                const Eigen::Ref<const Eigen::VectorXd>& c);
  int rows() const override { return static_cast<int>(c_.size()); }
  void gamma(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
             Eigen::Ref<Eigen::VectorXd> gamma) override;
  bool solve_newton(const NewtonBlocks& J, const Eigen::Ref<const Eigen::VectorXd>& rhs,
                    Eigen::Ref<Eigen::VectorXd> d, Eigen::Ref<Eigen::VectorXd> dgamma) override;
  bool resolve_newton(const Eigen::Ref<const Eigen::VectorXd>& rhs, Eigen::Ref<Eigen::VectorXd> d,
                      Eigen::Ref<Eigen::VectorXd> dgamma) override;
  double diagonal_scale() const override;
  Eigen::Ref<const Eigen::MatrixXd> dense_G() override { return G_; }
  Eigen::Ref<const Eigen::VectorXd> offset() const override { return c_; }

 private:
  Eigen::Ref<const Eigen::MatrixXd> G_;
  Eigen::Ref<const Eigen::VectorXd> c_;
  Eigen::MatrixXd J_;
  std::vector<int> piv_;
  bool factored_ = false;
};

}  // namespace snake
