#include "engine/delassus.hpp"

#include <algorithm>

#include "engine/dense_lu.hpp"

namespace snake {

int reduction_basis(bool normal_coupled, TangentRows tangents, const Eigen::Vector2d& yh,
                    Eigen::Matrix3d& Q) {
  const Eigen::Vector3d e_N(1.0, 0.0, 0.0), e_1(0.0, 1.0, 0.0), e_2(0.0, 0.0, 1.0);
  Eigen::Vector3d coupled[3], local[3];
  int q = 0, l = 0;
  (normal_coupled ? coupled[q++] : local[l++]) = e_N;
  switch (tangents) {
    case TangentRows::Coupled:
      coupled[q++] = e_1;
      coupled[q++] = e_2;
      break;
    case TangentRows::Local:
      local[l++] = e_1;
      local[l++] = e_2;
      break;
    case TangentRows::Slip:  // across the slip coupled, along it local (yh^T D_b_T = 0)
      coupled[q++] = Eigen::Vector3d(0.0, -yh(1), yh(0));
      local[l++] = Eigen::Vector3d(0.0, yh(0), yh(1));
      break;
  }
  for (int c = 0; c < q; ++c) Q.col(c) = coupled[c];
  for (int c = 0; c < l; ++c) Q.col(q + c) = local[c];
  return q;
}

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
