#include "engine/chain_delassus.hpp"

#include <Eigen/LU>
#include <algorithm>

namespace snake {

namespace {

using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = ChainDelassus::Mat6;

}  // namespace

void ChainDelassus::reserve(const Model& model, int max_contacts, int max_rows) {
  n_ = model.n;
  const int nj = std::max(n_ - 1, 0);
  link_start_.resize(n_ + 1);
  cursor_.resize(n_);
  G_off_.resize(n_ + 1);
  S_.resize(n_);
  s_.resize(n_);
  X_.resize(nj);
  y_.resize(nj);
  v_.resize(6 * n_);
  rhs_.resize(4 * nj);
  lam_.resize(4 * nj);
  if (K_.size() < 16) K_.resize(16);  // up to 4 contacts on one link without growing
  grow(max_contacts, max_rows, 4 * max_contacts);
}

void ChainDelassus::grow(int n_contacts, int m_rows, int local_blocks) {
  const int nj = std::max(n_ - 1, 0);
  if (n_contacts > static_cast<int>(W3_.size())) {
    const int cap = std::max(n_contacts, 2 * static_cast<int>(W3_.size()));
    link_contacts_.resize(cap);
    contact_link_.resize(cap);
    W3_.resize(cap);
    Y3_.resize(cap);
    R_.resize(cap);
  }
  if (m_rows > c_.size()) {
    const int cap = std::max<int>(m_rows, 2 * static_cast<int>(c_.size()));
    c_.resize(cap);
    Lambda_v_.resize(cap);
    G_.resize(cap, cap);
    Qt_.resize(4 * nj, cap);
    first_joint_.resize(cap);
  }
  if (local_blocks > static_cast<int>(G_loc_.size()))
    G_loc_.resize(std::max(local_blocks, 2 * static_cast<int>(G_loc_.size())));
}

void ChainDelassus::setup(const JointSystem& joints, const ContactPoint* contacts,
                          const ContactRows* rows, int n_contacts, const Eigen::VectorXd& u_free,
                          const double* normal_offset) {
  joints_ = &joints;
  rows_ = rows;
  u_free_ = &u_free;
  Minv_ = joints.Minv;
  nc_ = n_contacts;
  m_ = n_contacts > 0 ? rows[n_contacts - 1].row + rows[n_contacts - 1].nrows : 0;
  dense_valid_ = false;
  v_valid_ = false;

  // The contacts of each link, in their order (a counting sort).
  std::fill(link_start_.begin(), link_start_.end(), 0);
  for (int k = 0; k < nc_; ++k) ++link_start_[contacts[k].link + 1];
  int max_k = 0, blocks = 0;
  for (int i = 0; i < n_; ++i) {
    const int k_i = link_start_[i + 1];
    max_k = std::max(max_k, k_i);
    G_off_[i] = blocks;
    blocks += k_i * k_i;
    link_start_[i + 1] += link_start_[i];
  }
  grow(nc_, m_, blocks);
  if (max_k * max_k > static_cast<int>(K_.size())) K_.resize(max_k * max_k);
  std::copy(link_start_.begin(), link_start_.end() - 1, cursor_.begin());
  for (int k = 0; k < nc_; ++k) {
    const int i = contacts[k].link;
    contact_link_[k] = i;
    link_contacts_[cursor_[i]++] = k;
  }

  // Directions, M^-1 w and c = W^T u_free of every contact.
  diag_scale_ = 0.0;
  for (int k = 0; k < nc_; ++k) {
    const ContactPoint& cp = contacts[k];
    Mat63& W = W3_[k];
    W.col(0) = cp.w_N;
    if (rows[k].nrows == 3) {
      W.col(1) = cp.w_T1;
      W.col(2) = cp.w_T2;
    } else {
      W.rightCols<2>().setZero();
    }
    Y3_[k] = Minv_.asDiagonal() * W;
    const Eigen::Vector3d ck = W.transpose() * u_free.segment<6>(6 * cp.link);
    c_.segment(rows[k].row, rows[k].nrows) = ck.head(rows[k].nrows);
    if (normal_offset) c_(rows[k].row) += normal_offset[k];
    diag_scale_ = std::max(diag_scale_, (W.transpose() * Y3_[k]).diagonal().maxCoeff());
  }
  // The local Delassus matrices W_i^T M^-1 W_i, block (a, b) for the link's contacts a, b.
  for (int i = 0; i < n_; ++i) {
    const int k0 = link_start_[i], k_i = link_start_[i + 1] - k0;
    for (int a = 0; a < k_i; ++a)
      for (int b = 0; b < k_i; ++b)
        G_loc_[G_off_[i] + a * k_i + b].noalias() =
            W3_[link_contacts_[k0 + a]].transpose() * Y3_[link_contacts_[k0 + b]];
  }
}

void ChainDelassus::mobility(const Eigen::Ref<const Eigen::VectorXd>& Lambda) {
  v_.setZero();
  for (int k = 0; k < nc_; ++k) {
    const ContactRows& b = rows_[k];
    if (b.nrows == 3)
      v_.segment<6>(6 * contact_link_[k]).noalias() += Y3_[k] * Lambda.segment<3>(b.row);
    else
      v_.segment<6>(6 * contact_link_[k]) += Y3_[k].col(0) * Lambda(b.row);
  }
  joints_->remove_violation(v_, rhs_, lam_);
  Lambda_v_.head(m_) = Lambda.head(m_);
  v_valid_ = true;
}

void ChainDelassus::gamma(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                          Eigen::Ref<Eigen::VectorXd> gamma) {
  mobility(Lambda);
  for (int k = 0; k < nc_; ++k) {
    const ContactRows& b = rows_[k];
    const Vec6 v = v_.segment<6>(6 * contact_link_[k]);
    if (b.nrows == 3)
      gamma.segment<3>(b.row).noalias() = c_.segment<3>(b.row) + W3_[k].transpose() * v;
    else
      gamma(b.row) = c_(b.row) + W3_[k].col(0).dot(v);
  }
}

void ChainDelassus::velocity(const Eigen::Ref<const Eigen::VectorXd>& Lambda, Eigen::VectorXd& u) {
  if (!v_valid_ || Lambda.head(m_) != Lambda_v_.head(m_)) mobility(Lambda);
  u = *u_free_ + v_;
}

bool ChainDelassus::solve_newton(const NewtonBlocks& J, const Eigen::Ref<const Eigen::VectorXd>& rhs,
                                 Eigen::Ref<Eigen::VectorXd> d, Eigen::Ref<Eigen::VectorXd> dgamma) {
  const int nj = joints_->nj;
  const Mat6 Minv = Minv_.asDiagonal();
  // 1. Each link's contacts eliminated locally: K_i dLambda_i = rhs_i - D_b Y_i^T f_i with
  //    K_i = D_a + D_b W_i^T M^-1 W_i, so dLambda_i = z_i - Z_i f_i and
  //    du_i = M^-1 (f_i + W_i dLambda_i) = S_i f_i + s_i.
  //    K_i is factored by block Gaussian elimination on its 3x3 contact blocks.
  for (int i = 0; i < n_; ++i) {
    const int k0 = link_start_[i], k_i = link_start_[i + 1] - k0;
    if (k_i == 0) {
      S_[i] = Minv;
      s_[i].setZero();
      continue;
    }
    const int* ks = link_contacts_.data() + k0;
    const Mat3* Gi = G_loc_.data() + G_off_[i];
    for (int a = 0; a < k_i; ++a) {
      const int k = ks[a];
      const ContactRows& b = rows_[k];
      Mat3 Da = J.D_a[k];
      const Mat3& Db = J.D_b[k];
      if (b.nrows == 1) {  // padding rows: identity
        Da.bottomRows<2>().setZero();
        Da(1, 1) = Da(2, 2) = 1.0;
      }
      for (int c = 0; c < k_i; ++c) K_[a * k_i + c].noalias() = Db * Gi[a * k_i + c];
      K_[a * k_i + a] += Da;
      R_[k].leftCols<6>().noalias() = Db * Y3_[k].transpose();
      if (b.nrows == 3)
        R_[k].col(6) = rhs.segment<3>(b.row);
      else
        R_[k].col(6) = Eigen::Vector3d(rhs(b.row), 0.0, 0.0);
    }
    for (int a = 0; a < k_i; ++a) {
      // The pivot block's explicit inverse: a 3x3 cofactor inverse is several times cheaper
      // than an LU solve with 7 + 3 (k_i - a - 1) right-hand sides.
      const Mat3 inv = K_[a * k_i + a].inverse();
      for (int c = a + 1; c < k_i; ++c) K_[a * k_i + c] = inv * K_[a * k_i + c];
      R_[ks[a]] = inv * R_[ks[a]];
      for (int r = a + 1; r < k_i; ++r) {
        const Mat3 K_ra = K_[r * k_i + a];
        for (int c = a + 1; c < k_i; ++c) K_[r * k_i + c].noalias() -= K_ra * K_[a * k_i + c];
        R_[ks[r]].noalias() -= K_ra * R_[ks[a]];
      }
    }
    for (int a = k_i - 2; a >= 0; --a)
      for (int c = a + 1; c < k_i; ++c) R_[ks[a]].noalias() -= K_[a * k_i + c] * R_[ks[c]];
    Mat6 S = Minv;
    Vec6 s = Vec6::Zero();
    for (int a = 0; a < k_i; ++a) {
      S.noalias() -= Y3_[ks[a]] * R_[ks[a]].leftCols<6>();
      s.noalias() += Y3_[ks[a]] * R_[ks[a]].col(6);
    }
    S_[i] = S;
    s_[i] = s;
  }

  // 2. The joint impulses x: W_J^T u = 0 with u_i = S_i f_i + s_i, f = W_J x, is block
  //    tridiagonal, D_j = Wa_j^T S_j Wa_j + Wb_j^T S_j+1 Wb_j, L_j = Wa_j^T S_j Wb_j-1,
  //    U_j = Wb_j^T S_j+1 Wa_j+1, b_j = -(Wa_j^T s_j + Wb_j^T s_j+1). Block Thomas.
  for (int j = 0; j < nj; ++j) {
    const JointSide Wa = JointSide::front(joints_->W_J[j]);
    const JointSide Wb = JointSide::rear(joints_->W_J[j]);
    const Eigen::Matrix<double, 4, 6> WaS = Wa.tr_times(S_[j]);
    const Eigen::Matrix<double, 4, 6> WbS = Wb.tr_times(S_[j + 1]);
    Mat4 D = Wa.right_times(WaS) + Wb.right_times(WbS);
    Eigen::Vector4d b = -(Wa.tr_times(s_[j]) + Wb.tr_times(s_[j + 1]));
    if (j > 0) {
      const Mat4 L = JointSide::rear(joints_->W_J[j - 1]).right_times(WaS);
      D.noalias() -= L * X_[j - 1];
      b.noalias() -= L * y_[j - 1];
    }
    const Mat4 inv = D.inverse();
    if (j + 1 < nj) X_[j].noalias() = inv * JointSide::front(joints_->W_J[j + 1]).right_times(WbS);
    y_[j].noalias() = inv * b;
  }
  for (int j = nj - 2; j >= 0; --j) y_[j].noalias() -= X_[j] * y_[j + 1];

  // 3. The contact steps, link by link, and dgamma = W_i^T du_i with du_i = M^-1 (f_i + W_i d_i).
  for (int i = 0; i < n_; ++i) {
    if (link_start_[i + 1] == link_start_[i]) continue;
    Vec6 f = Vec6::Zero();
    if (i > 0) f += JointSide::rear(joints_->W_J[i - 1]).times(y_[i - 1]);
    if (i < nj) f += JointSide::front(joints_->W_J[i]).times(y_[i]);
    Vec6 du = Minv_.cwiseProduct(f);
    for (int a = link_start_[i]; a < link_start_[i + 1]; ++a) {
      const int k = link_contacts_[a];
      const ContactRows& b = rows_[k];
      Eigen::Vector3d dk = R_[k].col(6) - R_[k].leftCols<6>() * f;
      if (b.nrows == 3) {
        d.segment<3>(b.row) = dk;
      } else {
        d(b.row) = dk(0);
        dk.tail<2>().setZero();
      }
      du.noalias() += Y3_[k] * dk;
    }
    for (int a = link_start_[i]; a < link_start_[i + 1]; ++a) {
      const int k = link_contacts_[a];
      const ContactRows& b = rows_[k];
      if (b.nrows == 3)
        dgamma.segment<3>(b.row).noalias() = W3_[k].transpose() * du;
      else
        dgamma(b.row) = W3_[k].col(0).dot(du);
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
  // Plus the local blocks W_k^T M^-1 W_l of contacts on one link, from setup().
  for (int i = 0; i < n_; ++i) {
    const int k0 = link_start_[i], k_i = link_start_[i + 1] - k0;
    for (int a = 0; a < k_i; ++a)
      for (int b = 0; b < k_i; ++b) {
        const ContactRows& ra = rows_[link_contacts_[k0 + a]];
        const ContactRows& rb = rows_[link_contacts_[k0 + b]];
        G.block(ra.row, rb.row, ra.nrows, rb.nrows) +=
            G_loc_[G_off_[i] + a * k_i + b].topLeftCorner(ra.nrows, rb.nrows);
      }
  }
  dense_valid_ = true;
  return G;
}

}  // namespace snake
