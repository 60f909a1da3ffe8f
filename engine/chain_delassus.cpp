#include "engine/chain_delassus.hpp"

#include <Eigen/LU>
#include <algorithm>

#include "engine/dense_lu.hpp"

namespace snake {

namespace {

using Mat4 = Eigen::Matrix4d;
using Mat6 = ChainDelassus::Mat6;
using LocalMap = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstLocal = Eigen::Map<const Eigen::MatrixXd>;

const Vec6& row_direction(const ContactPoint& c, int k) {
  return k == 0 ? c.w_N : (k == 1 ? c.w_T1 : c.w_T2);
}

}  // namespace

void ChainDelassus::reserve(const Model& model, int max_contacts, int max_rows) {
  n_ = model.n;
  const int nj = std::max(n_ - 1, 0);
  link_start_.resize(n_ + 1);
  cursor_.resize(n_);
  link_m_.resize(n_);
  link_row0_.resize(n_ + 1);
  G_off_.resize(n_ + 1);
  S_.resize(n_);
  s_.resize(n_);
  X_.resize(nj);
  y_.resize(nj);
  v_.resize(6 * n_);
  rhs_.resize(4 * nj);
  lam_.resize(4 * nj);
  if (static_cast<int>(link_contacts_.size()) < max_contacts) {
    link_contacts_.resize(max_contacts);
    contact_link_.resize(max_contacts);
    local_.resize(max_contacts);
  }
  if (W_.cols() < max_rows) {
    W_.resize(6, max_rows);
    Y_.resize(6, max_rows);
    c_.resize(max_rows);
    Z_.resize(max_rows, 6);
    z_.resize(max_rows);
    G_.resize(max_rows, max_rows);
    Qt_.resize(4 * nj, max_rows);
    first_joint_.resize(max_rows);
  }
  grow_link_buffers(12, 12 * max_rows);
}

void ChainDelassus::grow_link_buffers(int max_local_rows, int local_entries) {
  if (max_local_rows > K_lda_) {
    K_lda_ = std::max(max_local_rows, 2 * K_lda_);
    K_.resize(K_lda_ * K_lda_);
    piv_.resize(K_lda_);
  }
  if (local_entries > G_loc_.size()) G_loc_.resize(std::max<Eigen::Index>(local_entries, 2 * G_loc_.size()));
}

void ChainDelassus::setup(const JointSystem& joints, const ContactPoint* contacts,
                          const ContactRows* rows, int n_contacts, const Eigen::VectorXd& u_free) {
  joints_ = &joints;
  rows_ = rows;
  u_free_ = &u_free;
  Minv_ = joints.Minv;
  nc_ = n_contacts;
  m_ = n_contacts > 0 ? rows[n_contacts - 1].row + rows[n_contacts - 1].nrows : 0;
  dense_valid_ = false;
  const int nj = joints.nj;
  if (nc_ > static_cast<int>(link_contacts_.size()) || m_ > W_.cols()) {
    const int cap_c = std::max(nc_, 2 * static_cast<int>(link_contacts_.size()));
    const int cap_r = std::max(m_, 2 * static_cast<int>(W_.cols()));
    link_contacts_.resize(cap_c);
    contact_link_.resize(cap_c);
    local_.resize(cap_c);
    W_.resize(6, cap_r);
    Y_.resize(6, cap_r);
    c_.resize(cap_r);
    Z_.resize(cap_r, 6);
    z_.resize(cap_r);
    G_.resize(cap_r, cap_r);
    Qt_.resize(4 * nj, cap_r);
    first_joint_.resize(cap_r);
  }

  // The contacts of each link, in their order (a counting sort).
  std::fill(link_start_.begin(), link_start_.end(), 0);
  for (int k = 0; k < nc_; ++k) ++link_start_[contacts[k].link + 1];
  for (int i = 0; i < n_; ++i) link_start_[i + 1] += link_start_[i];
  std::copy(link_start_.begin(), link_start_.end() - 1, cursor_.begin());
  std::fill(link_m_.begin(), link_m_.end(), 0);
  for (int k = 0; k < nc_; ++k) {
    const int i = contacts[k].link;
    contact_link_[k] = i;
    link_contacts_[cursor_[i]++] = k;
    local_[k] = link_m_[i];
    link_m_[i] += rows[k].nrows;
  }
  int max_local = 0, entries = 0;
  link_row0_[0] = 0;
  for (int i = 0; i < n_; ++i) {
    max_local = std::max(max_local, link_m_[i]);
    G_off_[i] = entries;
    entries += link_m_[i] * link_m_[i];
    link_row0_[i + 1] = link_row0_[i] + link_m_[i];
  }
  grow_link_buffers(max_local, entries);

  // Directions, M^-1 w and c = W^T u_free of every row.
  diag_scale_ = 0.0;
  for (int k = 0; k < nc_; ++k) {
    const int i = contact_link_[k];
    for (int j = 0; j < rows[k].nrows; ++j) {
      const int r = rows[k].row + j;
      W_.col(r) = row_direction(contacts[k], j);
      Y_.col(r) = Minv_.cwiseProduct(W_.col(r));
      c_(r) = W_.col(r).dot(u_free.segment<6>(6 * i));
      diag_scale_ = std::max(diag_scale_, W_.col(r).dot(Y_.col(r)));
    }
  }
  // The local Delassus matrices W_i^T M^-1 W_i, in local row order.
  for (int i = 0; i < n_; ++i) {
    const int mi = link_m_[i];
    if (mi == 0) continue;
    Eigen::Map<Eigen::MatrixXd> Gi(G_loc_.data() + G_off_[i], mi, mi);
    for (int a = link_start_[i]; a < link_start_[i + 1]; ++a) {
      const int ka = link_contacts_[a];
      for (int b = link_start_[i]; b < link_start_[i + 1]; ++b) {
        const int kb = link_contacts_[b];
        const int ra = rows[ka].row, rb = rows[kb].row;
        Gi.block(local_[ka], local_[kb], rows[ka].nrows, rows[kb].nrows).noalias() =
            W_.middleCols(ra, rows[ka].nrows).transpose() * Y_.middleCols(rb, rows[kb].nrows);
      }
    }
  }
  (void)nj;
}

void ChainDelassus::mobility(const Eigen::Ref<const Eigen::VectorXd>& Lambda) {
  v_.setZero();
  for (int k = 0; k < nc_; ++k) {
    const ContactRows& b = rows_[k];
    v_.segment<6>(6 * contact_link_[k]).noalias() += Y_.middleCols(b.row, b.nrows) * Lambda.segment(b.row, b.nrows);
  }
  joints_->remove_violation(v_, rhs_, lam_);
}

void ChainDelassus::gamma(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                          Eigen::Ref<Eigen::VectorXd> gamma) {
  mobility(Lambda);
  for (int k = 0; k < nc_; ++k) {
    const ContactRows& b = rows_[k];
    gamma.segment(b.row, b.nrows).noalias() =
        c_.segment(b.row, b.nrows) + W_.middleCols(b.row, b.nrows).transpose() * v_.segment<6>(6 * contact_link_[k]);
  }
}

void ChainDelassus::velocity(const Eigen::Ref<const Eigen::VectorXd>& Lambda, Eigen::VectorXd& u) {
  mobility(Lambda);
  u = *u_free_ + v_;
}

bool ChainDelassus::solve_newton(const NewtonBlocks& J, const Eigen::Ref<const Eigen::VectorXd>& rhs,
                                 Eigen::Ref<Eigen::VectorXd> d) {
  const int nj = joints_->nj;
  const Mat6 Minv = Minv_.asDiagonal();
  // 1. Each link's contact rows eliminated locally: K_i dLambda_i = rhs_i - D_b Y_i^T f_i with
  //    K_i = D_a + D_b W_i^T M^-1 W_i, so dLambda_i = z_i - Z_i f_i and
  //    du_i = M^-1 (f_i + W_i dLambda_i) = S_i f_i + s_i.
  for (int i = 0; i < n_; ++i) {
    const int mi = link_m_[i];
    if (mi == 0) {
      S_[i] = Minv;
      s_[i].setZero();
      continue;
    }
    const int r0 = link_row0_[i];
    LocalMap K(K_.data(), mi, mi, Eigen::OuterStride<>(K_lda_));
    ConstLocal Gi(G_loc_.data() + G_off_[i], mi, mi);
    for (int a = link_start_[i]; a < link_start_[i + 1]; ++a) {
      const int k = link_contacts_[a];
      const int p = local_[k], nr = rows_[k].nrows;
      const auto Db = J.D_b[k].topLeftCorner(nr, nr);
      K.middleRows(p, nr).noalias() = Db * Gi.middleRows(p, nr);
      K.block(p, p, nr, nr) += J.D_a[k].topLeftCorner(nr, nr);
      Z_.middleRows(r0 + p, nr).noalias() = Db * Y_.middleCols(rows_[k].row, nr).transpose();
      z_.segment(r0 + p, nr) = rhs.segment(rows_[k].row, nr);
    }
    if (!lu_factor(K_.data(), K_lda_, mi, piv_.data())) return false;
    for (int col = 0; col < 6; ++col) lu_solve(K_.data(), K_lda_, mi, piv_.data(), Z_.col(col).data() + r0);
    lu_solve(K_.data(), K_lda_, mi, piv_.data(), z_.data() + r0);
    Mat6 S = Minv;
    Vec6 s = Vec6::Zero();
    for (int a = link_start_[i]; a < link_start_[i + 1]; ++a) {
      const int k = link_contacts_[a];
      const int p = local_[k], nr = rows_[k].nrows;
      S.noalias() -= Y_.middleCols(rows_[k].row, nr) * Z_.middleRows(r0 + p, nr);
      s.noalias() += Y_.middleCols(rows_[k].row, nr) * z_.segment(r0 + p, nr);
    }
    S_[i] = S;
    s_[i] = s;
  }

  // 2. The joint impulses x: W_J^T u = 0 with u_i = S_i f_i + s_i, f = W_J x, is block
  //    tridiagonal, D_j = Wa_j^T S_j Wa_j + Wb_j^T S_j+1 Wb_j, L_j = Wa_j^T S_j Wb_j-1,
  //    U_j = Wb_j^T S_j+1 Wa_j+1, b_j = -(Wa_j^T s_j + Wb_j^T s_j+1). Block Thomas.
  for (int j = 0; j < nj; ++j) {
    const auto Wa = joints_->W_J[j].topRows<6>();
    const auto Wb = joints_->W_J[j].bottomRows<6>();
    const Eigen::Matrix<double, 4, 6> WaS = Wa.transpose() * S_[j];
    const Eigen::Matrix<double, 4, 6> WbS = Wb.transpose() * S_[j + 1];
    Mat4 D = WaS * Wa + WbS * Wb;
    Eigen::Vector4d b = -(Wa.transpose() * s_[j] + Wb.transpose() * s_[j + 1]);
    if (j > 0) {
      const Mat4 L = WaS * joints_->W_J[j - 1].bottomRows<6>();
      D.noalias() -= L * X_[j - 1];
      b.noalias() -= L * y_[j - 1];
    }
    const Eigen::PartialPivLU<Mat4> lu(D);
    if (j + 1 < nj) X_[j] = lu.solve(WbS * joints_->W_J[j + 1].topRows<6>());
    y_[j] = lu.solve(b);
  }
  for (int j = nj - 2; j >= 0; --j) y_[j].noalias() -= X_[j] * y_[j + 1];

  // 3. The contact steps, link by link.
  for (int i = 0; i < n_; ++i) {
    if (link_m_[i] == 0) continue;
    Vec6 f = Vec6::Zero();
    if (i > 0) f.noalias() += joints_->W_J[i - 1].bottomRows<6>() * y_[i - 1];
    if (i < nj) f.noalias() += joints_->W_J[i].topRows<6>() * y_[i];
    const int r0 = link_row0_[i];
    for (int a = link_start_[i]; a < link_start_[i + 1]; ++a) {
      const int k = link_contacts_[a];
      const int p = local_[k], nr = rows_[k].nrows;
      d.segment(rows_[k].row, nr).noalias() = z_.segment(r0 + p, nr) - Z_.middleRows(r0 + p, nr) * f;
    }
  }
  return d.head(m_).allFinite();
}

Eigen::Ref<const Eigen::MatrixXd> ChainDelassus::dense_G() {
  auto G = G_.topLeftCorner(m_, m_);
  if (dense_valid_) return G;
  const int nj = joints_->nj;
  auto Qt = Qt_.leftCols(m_);
  Qt.setZero();
  // Q = L^-1 W_J^T M^-1 w per row: link l is the rear side of joint l-1, the front of joint l.
  for (int k = 0; k < nc_; ++k) {
    const int l = contact_link_[k];
    for (int j = 0; j < rows_[k].nrows; ++j) {
      const int col = rows_[k].row + j;
      first_joint_[col] = nj;
      if (nj == 0) continue;
      int first = nj;
      if (l >= 1) {
        Qt.col(col).segment<4>(4 * (l - 1)) = joints_->W_J[l - 1].bottomRows<6>().transpose() * Y_.col(col);
        first = l - 1;
      }
      if (l < nj) {
        Qt.col(col).segment<4>(4 * l) = joints_->W_J[l].topRows<6>().transpose() * Y_.col(col);
        first = std::min(first, l);
      }
      joints_->forward(first, Qt_.col(col));
      first_joint_[col] = first;
    }
  }
  // G = W^T M^-1 W - Qt^T Qt. A column of Qt is zero above its first joint, so each entry is
  // the dot product of two columns' common tails.
  for (int a = 0; a < m_; ++a)
    for (int b = a; b < m_; ++b) {
      const int start = 4 * std::max(first_joint_[a], first_joint_[b]);
      const int len = 4 * nj - start;
      const double v = len > 0 ? -Qt.col(a).segment(start, len).dot(Qt.col(b).segment(start, len)) : 0.0;
      G(a, b) = v;
      G(b, a) = v;
    }
  for (int k = 0; k < nc_; ++k)
    for (int l = 0; l < nc_; ++l) {
      if (contact_link_[k] != contact_link_[l]) continue;
      G.block(rows_[k].row, rows_[l].row, rows_[k].nrows, rows_[l].nrows).noalias() +=
          W_.middleCols(rows_[k].row, rows_[k].nrows).transpose() * Y_.middleCols(rows_[l].row, rows_[l].nrows);
    }
  dense_valid_ = true;
  return G;
}

}  // namespace snake
