// ChainDelassus::dense_G: the dense Delassus matrix G = W^T A^-1 W of the active rows, built
// from the chain's factors only when the Gauss-Seidel fallback asks for it (engine/solver.cpp).
#include <algorithm>
#include <new>

#include "engine/chain_delassus.hpp"

namespace snake {

Eigen::Ref<const Eigen::MatrixXd> ChainDelassus::dense_G() {
  const int nj = joints_->nj;
  if (m_ > kMaxDenseRows) return G_.topLeftCorner(0, 0);
  if (G_.rows() < m_ || Qt_.cols() < m_) {  // grown on first use, kept for later steps
    try {
      const int cap = std::min(kMaxDenseRows, std::max(m_, 2 * static_cast<int>(G_.rows())));
      G_.resize(cap, cap);
      Qt_.resize(4 * nj, cap);
      Qd_.resize(4 * nj, cap);
    } catch (const std::bad_alloc&) {
      G_.resize(0, 0);
      Qt_.resize(0, 0);
      Qd_.resize(0, 0);
      return G_.topLeftCorner(0, 0);
    }
  }
  auto G = G_.topLeftCorner(m_, m_);
  if (dense_valid_) return G;
  if (damping_ != nullptr) {
    dense_G_damped(G);
    dense_valid_ = true;
    return G;
  }
  auto Qt = Qt_.leftCols(m_);
  Qt.setZero();
  // z = L^-1 W_J^T M^-1 w per row (A = L D L^T): link l is the rear side of joint l-1, the
  // front of joint l.
  for (int k = 0; k < nc_; ++k) {
    const int l = contact_link_[k];
    for (int j = 0; j < rows_[k].nrows; ++j) {
      const int col = rows_[k].row + j;
      const Vec6 y = Y3_[k].col(j);
      first_joint_[col] = nj;
      if (nj == 0) continue;
      int first = nj;
      if (l >= 1) {
        Qt.col(col).segment<4>(4 * (l - 1)) = joints_->W_J[l - 1].bottomRows<6>().transpose() * y;
        first = l - 1;
      }
      if (l < nj) {
        Qt.col(col).segment<4>(4 * l) = joints_->W_J[l].topRows<6>().transpose() * y;
        first = std::min(first, l);
      }
      joints_->forward(first, Qt_.col(col));
      for (int i = first; i < nj; ++i)
        Qd_.col(col).segment<4>(4 * i).noalias() =
            joints_->thomas.pivot_inverse(i) * Qt_.col(col).segment<4>(4 * i);
      first_joint_[col] = first;
    }
  }
  // G = W^T M^-1 W - z^T D^-1 z. A column of z is zero above its first joint, so each entry
  // is the dot product of two columns' common tails.
  for (int a = 0; a < m_; ++a)
    for (int b = a; b < m_; ++b) {
      const int start = 4 * std::max(first_joint_[a], first_joint_[b]);
      const int len = 4 * nj - start;
      const double v =
          len > 0 ? -Qt.col(a).segment(start, len).dot(Qd_.col(b).segment(start, len)) : 0.0;
      G(a, b) = v;
      G(b, a) = v;
    }
  // Plus the local blocks W_k^T M^-1 W_l of contacts on one link, from setup()'s rows T_i.
  for (int i = 0; i < n_; ++i) {
    const int k0 = link_start_[i], k_i = link_start_[i + 1] - k0;
    const int w = padded(3 * k_i) + 8;
    const double* T = local_delassus_.data() + row_offset_[i];
    for (int a = 0; a < k_i; ++a)
      for (int b = 0; b < k_i; ++b) {
        const ContactRows& ra = rows_[link_contacts_[k0 + a]];
        const ContactRows& rb = rows_[link_contacts_[k0 + b]];
        for (int r = 0; r < ra.nrows; ++r)
          for (int c = 0; c < rb.nrows; ++c)
            G(ra.row + r, rb.row + c) += T[(3 * a + r) * w + 3 * b + c];
      }
  }
  dense_valid_ = true;
  return G;
}

// With damping M_D^-1 has no symmetric L D L^T factor to share between columns: column by
// column, G e_r = W^T M_D^-1 w_r, one chain solve each (m O(n + m), still below the undamped
// path's m^2 n / 2 for long chains). Stored transposed: with Damping::Body G is not symmetric,
// and the fallback's Gauss-Seidel (engine/solver.cpp) reads row a of G as column a (measured,
// passive snake on bumps, body + implicit, 10 s: 10 and 68 unconverged steps at dt 1e-3 and
// 2.5e-4 with G stored as is, 0 and 0 transposed).
void ChainDelassus::dense_G_damped(Eigen::Ref<Eigen::MatrixXd> G) {
  for (int k = 0; k < nc_; ++k)
    for (int j = 0; j < rows_[k].nrows; ++j) {
      v_.setZero();
      v_.segment<6>(6 * contact_link_[k]) = Y3_[k].col(j);
      damping_->remove_violation(v_, damp_x_);
      for (int k2 = 0; k2 < nc_; ++k2) {
        const Vec6 v = v_.segment<6>(6 * contact_link_[k2]);
        for (int r = 0; r < rows_[k2].nrows; ++r)
          G(rows_[k].row + j, rows_[k2].row + r) = W3_[k2].col(r).dot(v);  // G^T (above)
      }
    }
  v_valid_ = false;  // v_ and damp_x_ no longer hold the last mobility
}

}  // namespace snake
