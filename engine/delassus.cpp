#include "engine/delassus.hpp"

#include <algorithm>

#include "engine/dense_lu.hpp"

namespace snake {

DenseDelassus::DenseDelassus(const Eigen::Ref<const Eigen::MatrixXd>& G,
                             const Eigen::Ref<const Eigen::VectorXd>& c)
    : G_(G), c_(c), J_(G.rows(), G.cols()), piv_(G.rows()) {}

void DenseDelassus::gamma(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                          Eigen::Ref<Eigen::VectorXd> gamma) {
  gamma.noalias() = G_ * Lambda;
  gamma += c_;
}

double DenseDelassus::diagonal_scale() const {
  return G_.rows() > 0 ? G_.diagonal().maxCoeff() : 0.0;
}

bool DenseDelassus::solve_newton(const NewtonBlocks& J,
                                 const Eigen::Ref<const Eigen::VectorXd>& rhs,
                                 Eigen::Ref<Eigen::VectorXd> d,
                                 Eigen::Ref<Eigen::VectorXd> dgamma) {
  const int m = rows();
  J_.setZero();
  for (int k = 0; k < J.n_blocks; ++k) {
    const ContactRows& b = J.blocks[k];
    const int nr = b.nrows;
    J_.middleRows(b.row, nr).noalias() = J.D_b[k].topLeftCorner(nr, nr) * G_.middleRows(b.row, nr);
    J_.block(b.row, b.row, nr, nr) += J.D_a[k].topLeftCorner(nr, nr);
  }
  factored_ = false;
  if (!lu_factor(J_.data(), m, m, piv_.data())) return false;
  factored_ = true;
  d = rhs;
  lu_solve(J_.data(), m, m, piv_.data(), d.data());
  dgamma.noalias() = G_ * d;
  return d.allFinite();
}

bool DenseDelassus::resolve_newton(const Eigen::Ref<const Eigen::VectorXd>& rhs,
                                   Eigen::Ref<Eigen::VectorXd> d,
                                   Eigen::Ref<Eigen::VectorXd> dgamma) {
  if (!factored_) return false;
  const int m = rows();
  d = rhs;
  lu_solve(J_.data(), m, m, piv_.data(), d.data());
  dgamma.noalias() = G_ * d;
  return d.allFinite();
}

}  // namespace snake
