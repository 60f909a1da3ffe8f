#include "engine/chain_delassus.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <utility>

#include "engine/dense_lu.hpp"

namespace snake {

namespace {

using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = ChainDelassus::Mat6;

// Calls f(std::integral_constant<int, 3 k>{}) for a link with k = 1..4 contacts (the local
// kernels' fixed sizes, so their short loops unroll), f(<0>) for more (sizes at run time).
template <class F>
void by_link_rows(int k, F&& f) {
  switch (k) {
    case 1:
      f(std::integral_constant<int, 3>{});
      break;
    case 2:
      f(std::integral_constant<int, 6>{});
      break;
    case 3:
      f(std::integral_constant<int, 9>{});
      break;
    case 4:
      f(std::integral_constant<int, 12>{});
      break;
    default:
      f(std::integral_constant<int, 0>{});
      break;
  }
}

}  // namespace

void ChainDelassus::reserve(const Model& model, int max_contacts, int max_rows) {
  n_ = model.n;
  const int nj = std::max(n_ - 1, 0);
  link_start_.resize(n_ + 1);
  cursor_.resize(n_);
  response_S_.resize(n_);
  response_s_.resize(n_);
  joint_thomas_.resize(nj);
  joint_impulse_.resize(nj);
  damped_thomas_.resize(nj);
  damped_impulse_.resize(nj);
  damp_x_.resize(6 * nj);
  row_offset_.resize(n_ + 1);
  mult_offset_.resize(n_ + 1);
  augmented_.resize(12 * (padded(12) + 8) * n_);  // up to 4 contacts on every link without growing
  local_delassus_.resize(augmented_.size());
  W_rows_.resize(18 * 4);
  multipliers_.resize(12 * 12 * n_);
  v_.resize(6 * n_);
  rhs_.resize(4 * nj);
  lam_.resize(4 * nj);
  grow(max_contacts, max_rows);
}

void ChainDelassus::grow(int n_contacts, int m_rows) {
  if (n_contacts > static_cast<int>(W3_.size())) {
    const int cap = std::max(n_contacts, 2 * static_cast<int>(W3_.size()));
    link_contacts_.resize(cap);
    contact_link_.resize(cap);
    W3_.resize(cap);
    Y3_.resize(cap);
    contact_solve_.resize(cap);
    piv_.resize(3 * cap);
  }
  if (m_rows > c_.size()) {
    const int cap = std::max<int>(m_rows, 2 * static_cast<int>(c_.size()));
    c_.resize(cap);
    Lambda_v_.resize(cap);
    first_joint_.resize(cap);  // G_, Qt_, Qd_: in dense_G(), when the fallback needs them
  }
}

void ChainDelassus::setup(const JointSystem& joints, const ContactPoint* contacts,
                          const ForceDirections* W_c, const ContactRows* rows, int n_contacts,
                          const Eigen::VectorXd& u_free, const double* normal_offset,
                          const JointDamping* damping) {
  assert(n_contacts >= 0 &&
         (n_contacts == 0 || (contacts != nullptr && W_c != nullptr && rows != nullptr)));
  assert(u_free.size() == 6 * n_ && joints.nj == std::max(n_ - 1, 0));
  joints_ = &joints;
  damping_ = damping;
  rows_ = rows;
  u_free_ = &u_free;
  nc_ = n_contacts;
  m_ = n_contacts > 0 ? rows[n_contacts - 1].row + rows[n_contacts - 1].nrows : 0;
  dense_valid_ = false;
  v_valid_ = false;

  // The contacts of each link, in their order (a counting sort).
  std::fill(link_start_.begin(), link_start_.end(), 0);
  for (int k = 0; k < nc_; ++k) {
    assert(contacts[k].link >= 0 && contacts[k].link < n_);
    ++link_start_[contacts[k].link + 1];
  }
  int max_k = 0;
  for (int i = 0; i < n_; ++i) {
    max_k = std::max(max_k, link_start_[i + 1]);
    link_start_[i + 1] += link_start_[i];
  }
  grow(nc_, m_);
  factored_ = false;
  // Sizes in std::size_t: n links of k contacts each need n (3k)^2 doubles, beyond an int
  // (this overflowed at ~15,500 contacts on one link before kMaxContactsPerLink).
  std::size_t lu_size = 0, lm_size = 0;
  for (int i = 0; i < n_; ++i) {
    const std::size_t nl = 3 * static_cast<std::size_t>(link_start_[i + 1] - link_start_[i]);
    row_offset_[i] = lu_size;
    mult_offset_[i] = lm_size;
    lu_size += nl * (static_cast<std::size_t>(padded(static_cast<int>(nl))) + 8);
    lm_size += nl * nl;
  }
  if (lu_size > augmented_.size()) augmented_.resize(lu_size);
  if (lu_size > local_delassus_.size()) local_delassus_.resize(lu_size);
  if (6 * padded(3 * max_k) > static_cast<int>(W_rows_.size()))
    W_rows_.resize(6 * padded(3 * max_k));
  if (lm_size > multipliers_.size()) multipliers_.resize(lm_size);
  if (3 * max_k > static_cast<int>(rhs_local_.size())) rhs_local_.resize(3 * max_k);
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
    W.col(0) = W_c[k].w_N;
    if (rows[k].nrows == 3) {
      W.col(1) = W_c[k].w_T1;
      W.col(2) = W_c[k].w_T2;
    } else {
      W.rightCols<2>().setZero();
    }
    Y3_[k] = Minv(cp.link).asDiagonal() * W;
    const Eigen::Vector3d ck = W.transpose() * u_free.segment<6>(6 * cp.link);
    c_.segment(rows[k].row, rows[k].nrows) = ck.head(rows[k].nrows);
    if (normal_offset) c_(rows[k].row) += normal_offset[k];
  }
  // The local rows of each link, T_i = [W_i^T M^-1 W_i | 0 | W_i^T M^-1 | 0 0] (nl x w, the
  // layout of eliminate_link's system): with w_p the row p of W_i (nl entries, p = 0..5), the
  // local Delassus matrix is sum_p m_p^-1 w_p^T w_p, row by row a few whole-vector updates.
  for (int i = 0; i < n_; ++i)
    if (const int k = link_start_[i + 1] - link_start_[i]; k > 0)
      by_link_rows(k, [&](auto NL) { local_rows<decltype(NL)::value>(i); });
}

template <int NL>
void ChainDelassus::local_rows(int i) {
  // The rows of W_i padded with zeros to P = padded(nl): each row of T's G part is a few whole
  // SIMD vectors (the padding columns' +-0 are set to 0 after).
  constexpr int PF = NL > 0 ? padded(NL) : Eigen::Dynamic;
  const LinkRows lr = link_rows<NL>(i);
  const int k0 = lr.first, k = lr.k, nl = lr.nl, P = lr.pad, w = lr.width;
  double* wp = W_rows_.data();  // 6 x P, row-major: wp[p P + j] = W_i(p, j), zeros from nl on
  const Vec6& Minv_i = Minv(i);
  for (int a = 0; a < k; ++a) {
    const Mat63& W = W3_[link_contacts_[k0 + a]];
    for (int r = 0; r < 3; ++r)
      for (int p = 0; p < 6; ++p) wp[p * P + 3 * a + r] = W(p, r);
  }
  for (int p = 0; p < 6; ++p)
    for (int t = nl; t < P; ++t) wp[p * P + t] = 0.0;
  double* T = local_delassus_.data() + lr.offset;
  if constexpr (NL > 0) {
    // Fixed sizes: row j's G part is summed in a local (registers) and stored once, where the
    // row in place was stored again after each of its six updates (the stores of y may alias
    // it); y = (M^-1 W_i)(:, j) is one vector product of the contact's column of W (the same
    // products m_p^-1 W_i(p, j)), stored whole.
    double scale = diag_scale_;
    for (int a = 0; a < k; ++a) {
      const Mat63& W = W3_[link_contacts_[k0 + a]];
      for (int r = 0; r < 3; ++r) {
        const int j = 3 * a + r;
        double* row = T + j * w;
        Eigen::Map<Vec6>(row + P) = Minv_i.cwiseProduct(W.col(r));
        Eigen::Matrix<double, 1, PF> G = Eigen::Matrix<double, 1, PF>::Zero();
        for (int p = 0; p < 6; ++p)
          G.noalias() += row[P + p] * Eigen::Map<const Eigen::Matrix<double, 1, PF>>(wp + p * P);
        Eigen::Map<Eigen::Matrix<double, 1, PF>> G_row(row);
        G_row = G;
        for (int t = nl; t < P; ++t) row[t] = 0.0;
        row[P + 6] = row[P + 7] = 0.0;
        scale = std::max(scale, row[j]);
      }
    }
    diag_scale_ = scale;
    return;
  }
  for (int j = 0; j < nl; ++j) {
    double* row = T + j * w;
    Eigen::Map<Eigen::Matrix<double, 1, PF>> G(row, P);
    G.setZero();
    for (int p = 0; p < 6; ++p) {
      const double y = Minv_i[p] * wp[p * P + j];  // (M^-1 W_i)(p, j)
      G.noalias() += y * Eigen::Map<const Eigen::Matrix<double, 1, PF>>(wp + p * P, P);
      row[P + p] = y;
    }
    for (int t = nl; t < P; ++t) row[t] = 0.0;
    row[P + 6] = row[P + 7] = 0.0;
    diag_scale_ = std::max(diag_scale_, row[j]);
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
  if (damping_ != nullptr)
    damping_->remove_violation(v_, damp_x_);
  else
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
  // Bit for bit (memcmp): the solver's last gamma() was at this very Lambda, and a bitwise
  // test costs a few vector compares where Eigen's != compares entry by entry.
  if (!v_valid_ || std::memcmp(Lambda.data(), Lambda_v_.data(),
                               sizeof(double) * static_cast<std::size_t>(m_)) != 0)
    mobility(Lambda);
  u = *u_free_ + v_;
}

void ChainDelassus::add_damping_torques(double dt, JointCommand* torque) const {
  if (damping_ != nullptr && v_valid_ && nc_ > 0) damping_->add_torques(damp_x_, dt, torque);
}

// One link's contacts eliminated (step 1 of solve_newton): with the link's nl = 3 k rows,
// the augmented system [K | D_b Y^T | rhs] is reduced by Gaussian elimination with partial
// pivoting, which leaves R = [K^-1 D_b Y^T | K^-1 rhs] per contact (contact_solve_), then S = M^-1
// - Y R(:,0:6) and s = Y R(:,6). NL = nl at compile time (0: from k). Each row of A holds K in
// columns [0, nl), zeros up to P = padded(nl), and the 7 right-hand columns and a zero from P on,
// so a row operation is a few whole SIMD vectors. Those also run over the eliminated columns, which
// keep rounding-level leftovers that nothing reads (no scalar fix-ups: a scalar store into a row
// that is read back whole next stalls on store forwarding, on the critical path). The
// multipliers and inverse pivots (multipliers_), the scaled U above the diagonal (in A; its
// diagonal is taken as 1) and the row swaps (piv_) stay for resolve_newton.
template <int NL>
void ChainDelassus::eliminate_link(const NewtonBlocks& J,
                                   const Eigen::Ref<const Eigen::VectorXd>& rhs, int i) {
  constexpr int WF = NL > 0 ? padded(NL) + 8 : Eigen::Dynamic;
  using Row = Eigen::Map<Eigen::Matrix<double, 1, WF>>;
  using ConstRow = Eigen::Map<const Eigen::Matrix<double, 1, WF>>;
  using Rhs = Eigen::Map<Eigen::Matrix<double, 1, 8>>;
  const LinkRows lr = link_rows<NL>(i);
  const int k0 = lr.first, k = lr.k, nl = lr.nl, P = lr.pad, w = lr.width;
  double* A = augmented_.data() + lr.offset;
  double* Lm = multipliers_.data() +
               lr.mult_offset;  // nl x nl: multipliers below, inverse pivots on the diagonal
  int* piv = piv_.data() + 3 * k0;
  const int* ks = link_contacts_.data() + k0;
  const double* T = local_delassus_.data() + lr.offset;
  for (int a = 0; a < k; ++a) {
    const int kc = ks[a];
    const ContactRows& b = rows_[kc];
    // D_a read in place; a frictionless contact's copy has identity padding rows.
    const Mat3* Da_k = &J.D_a[kc];
    Mat3 Da_pad;
    if (b.nrows == 1) {  // padding rows: identity
      Da_pad = *Da_k;
      Da_pad.bottomRows<2>().setZero();
      Da_pad(1, 1) = Da_pad(2, 2) = 1.0;
      Da_k = &Da_pad;
    }
    const Mat3& Da = *Da_k;
    const Mat3& Db = J.D_b[kc];
    const ConstRow T0(T + 3 * a * w, w), T1(T + (3 * a + 1) * w, w), T2(T + (3 * a + 2) * w, w);
    for (int r = 0; r < 3; ++r) {
      Row row(A + (3 * a + r) * w, w);
      row.noalias() = Db(r, 0) * T0 + Db(r, 1) * T1 + Db(r, 2) * T2;  // [D_b G | 0 | D_b Y^T | 0]
      for (int t = 0; t < 3; ++t) row[3 * a + t] += Da(r, t);
      row[P + 6] = r < b.nrows ? rhs(b.row + r) : 0.0;
    }
  }
  // Forward elimination with partial pivoting (whole rows swapped, LAPACK style).
  for (int c = 0; c < nl; ++c) {
    int p = c;
    double best = std::abs(A[c * w + c]);
    for (int r = c + 1; r < nl; ++r) {
      const double v = std::abs(A[r * w + c]);
      p = v > best ? r : p;
      best = v > best ? v : best;
    }
    piv[c] = p;
    if (p != c) {
      Row(A + c * w, w).swap(Row(A + p * w, w));
      for (int t = 0; t < c; ++t) std::swap(Lm[c * nl + t], Lm[p * nl + t]);
    }
    const double inv = 1.0 / A[c * w + c];
    Lm[c * nl + c] = inv;
    Row rc(A + c * w, w);
    rc *= inv;
    for (int r = c + 1; r < nl; ++r) {
      const double f = A[r * w + c];
      Lm[r * nl + c] = f;
      Row(A + r * w, w).noalias() -= f * rc;
    }
  }
  // Back substitution on the right-hand columns (the pivot rows are scaled to 1).
  for (int c = nl - 1; c >= 0; --c) {
    const Rhs xc(A + c * w + P);
    for (int r = 0; r < c; ++r) Rhs(A + r * w + P).noalias() -= A[r * w + c] * xc;
  }
  // R per contact; S = M^-1 - Y R(:,0:6), s = Y R(:,6). Y's columns, padded to 8 rows with
  // zeros, are T's rows from column P on (the same products as Y3_): the 8-row products run on
  // whole SIMD vectors where a 6-row one takes three half vectors a column, each entry the same
  // arithmetic (a multiply and two fused multiply-adds over the contact's three rows). S is
  // built column by column over the contacts, in registers, and stored once into response_S_
  // (a whole 8 x 6 S on the stack was zeroed, loaded and stored again for every contact and
  // copied at the end: 479 of eliminate_link<6>'s 1,502 instructions). Its column q starts as
  // M^-1 e_q: m_q times a unit column (m_q * 1 = m_q, m_q * 0 = +0, the entries of the
  // diagonal matrix it replaces), then S(p, q) = ((M^-1)(p, q) - (Y_0 R_0)(p, q)) - ... in
  // the contacts' order, as before.
  using Col8 = Eigen::Matrix<double, 8, 1>;
  using Y8 = Eigen::Map<const Eigen::Matrix<double, 8, 3>, Eigen::Unaligned, Eigen::OuterStride<>>;
  using RCol = Eigen::Map<const Eigen::Vector3d, Eigen::Unaligned, Eigen::InnerStride<>>;
  alignas(32) static constexpr double kUnit[6][8] = {
      {1, 0, 0, 0, 0, 0, 0, 0}, {0, 1, 0, 0, 0, 0, 0, 0}, {0, 0, 1, 0, 0, 0, 0, 0},
      {0, 0, 0, 1, 0, 0, 0, 0}, {0, 0, 0, 0, 1, 0, 0, 0}, {0, 0, 0, 0, 0, 1, 0, 0}};
  for (int a = 0; a < k; ++a) {
    Mat37& R = contact_solve_[ks[a]];
    for (int r = 0; r < 3; ++r)
      R.row(r) = Eigen::Map<const Eigen::Matrix<double, 1, 7>>(A + (3 * a + r) * w + P);
  }
  const Vec6& Minv_i = Minv(i);
  Mat6& S = response_S_[i];
  for (int q = 0; q < 6; ++q) {
    Col8 col = Minv_i[q] * Eigen::Map<const Col8, Eigen::Aligned32>(kUnit[q]);
    for (int a = 0; a < k; ++a) {
      const Y8 Y(T + 3 * a * w + P, Eigen::OuterStride<>(w));
      col.noalias() -= Y * RCol(A + 3 * a * w + P + q, Eigen::InnerStride<>(w));
    }
    S.col(q) = col.head<6>();
  }
  Col8 sv = Col8::Zero();
  for (int a = 0; a < k; ++a) {
    const Y8 Y(T + 3 * a * w + P, Eigen::OuterStride<>(w));
    sv.noalias() += Y * RCol(A + 3 * a * w + P + 6, Eigen::InnerStride<>(w));
  }
  response_s_[i] = sv.head<6>();
}

bool ChainDelassus::solve_newton(const NewtonBlocks& J,
                                 const Eigen::Ref<const Eigen::VectorXd>& rhs,
                                 Eigen::Ref<Eigen::VectorXd> d,
                                 Eigen::Ref<Eigen::VectorXd> dgamma) {
  const int nj = joints_->nj;
  // 1. Each link's contacts eliminated locally: K_i dLambda_i = rhs_i - D_b Y_i^T f_i with
  //    K_i = D_a + D_b W_i^T M^-1 W_i, so dLambda_i = z_i - Z_i f_i and
  //    du_i = M^-1 (f_i + W_i dLambda_i) = S_i f_i + s_i.
  //    K_i is factored by Gaussian elimination with partial pivoting (eliminate_link).
  for (int i = 0; i < n_; ++i) {
    const int k_i = link_start_[i + 1] - link_start_[i];
    if (k_i == 0) {
      response_S_[i] = Minv(i).asDiagonal();
      response_s_[i].setZero();
      continue;
    }
    by_link_rows(k_i, [&](auto NL) { eliminate_link<decltype(NL)::value>(J, rhs, i); });
  }
  if (damping_ != nullptr) {
    damped_joint_impulses(true);
    factored_ = true;
    return contact_steps(d, dgamma);
  }

  // 2. The joint impulses x: W_J^T u = 0 with u_i = S_i f_i + s_i, f = W_J x, is block
  //    tridiagonal, D_j = Wa_j^T S_j Wa_j + Wb_j^T S_j+1 Wb_j, L_j = Wa_j^T S_j Wb_j-1,
  //    U_j = Wb_j^T S_j+1 Wa_j+1, b_j = -(Wa_j^T s_j + Wb_j^T s_j+1). Block Thomas.
  auto impulse = [&](int j) -> Eigen::Vector4d& { return joint_impulse_[j]; };
  for (int j = 0; j < nj; ++j) {
    const JointSide Wa = joints_->front(j);
    const JointSide Wb = joints_->rear(j);
    const Eigen::Matrix<double, 4, 6> WaS = Wa.tr_times(response_S_[j]);
    const Eigen::Matrix<double, 4, 6> WbS = Wb.tr_times(response_S_[j + 1]);
    Mat4 D = Wa.right_times(WaS) + Wb.right_times(WbS);
    if (j > 0) joint_thomas_.set_lower(j, joints_->rear(j - 1).right_times(WaS));
    joint_thomas_.eliminate(j, D);
    // A pivoted LU: with over-constrained links S_j is near-singular and D_j ill-conditioned,
    // where the cofactor inverse loses up to 1e-11 of backward error (tested).
    const Mat4 D_inv = pivoted_inverse4(D);
    joint_thomas_.set_pivot_inverse(j, D_inv);
    if (j + 1 < nj) joint_thomas_.set_upper(j, D_inv, joints_->front(j + 1).right_times(WbS));
    // The forward sweep row by row, as the rows are factored.
    joint_impulse_[j] = joint_thomas_.forward_row(
        j, D_inv, -(Wa.tr_times(response_s_[j]) + Wb.tr_times(response_s_[j + 1])),
        joint_impulse_[j > 0 ? j - 1 : 0]);
  }
  joint_thomas_.back(nj, impulse);
  factored_ = true;
  return contact_steps(d, dgamma);
}

// K_i^-1 rhs_i for link i with the LU that eliminate_link<NL> left, into R's last column
// (contact_solve_), and s_i = Y R(:,6). Fixed sizes (NL > 0) let the short loops unroll.
template <int NL>
void ChainDelassus::solve_link(const Eigen::Ref<const Eigen::VectorXd>& rhs, int i) {
  const LinkRows lr = link_rows<NL>(i);
  const int k0 = lr.first, k = lr.k, nl = lr.nl, w = lr.width;
  const double* __restrict A = augmented_.data() + lr.offset;
  const double* __restrict Lm = multipliers_.data() + lr.mult_offset;
  const int* piv = piv_.data() + 3 * k0;
  const int* ks = link_contacts_.data() + k0;
  double x[NL > 0 ? NL : 1];
  double* __restrict b = NL > 0 ? x : rhs_local_.data();
  for (int a = 0; a < k; ++a) {
    const ContactRows& r = rows_[ks[a]];
    for (int j = 0; j < 3; ++j) b[3 * a + j] = j < r.nrows ? rhs(r.row + j) : 0.0;
  }
  // P A = L U with L's rows swapped by the later pivots too (LAPACK style): all the row
  // swaps first, then L y = P b (L's diagonal holds the inverse pivots), then U x = y.
  for (int c = 0; c < nl; ++c) std::swap(b[c], b[piv[c]]);
  for (int c = 0; c < nl; ++c) {
    const double bc = b[c] * Lm[c * nl + c];
    b[c] = bc;
    for (int r = c + 1; r < nl; ++r) b[r] -= Lm[r * nl + c] * bc;
  }
  for (int c = nl - 1; c >= 0; --c) {
    const double bc = b[c];
    for (int r = 0; r < c; ++r) b[r] -= A[r * w + c] * bc;
  }
  Vec6 sv = Vec6::Zero();
  for (int a = 0; a < k; ++a) {
    const Eigen::Map<const Eigen::Vector3d> z(b + 3 * a);
    contact_solve_[ks[a]].col(6) = z;
    sv.noalias() += Y3_[ks[a]] * z;
  }
  response_s_[i] = sv;
}

bool ChainDelassus::resolve_newton(const Eigen::Ref<const Eigen::VectorXd>& rhs,
                                   Eigen::Ref<Eigen::VectorXd> d,
                                   Eigen::Ref<Eigen::VectorXd> dgamma) {
  if (!factored_) return false;
  const int nj = joints_->nj;
  // 1. K_i^-1 rhs_i with the stored LU of each link, and s_i.
  for (int i = 0; i < n_; ++i)
    if (const int k = link_start_[i + 1] - link_start_[i]; k > 0)
      by_link_rows(k, [&](auto NL) { solve_link<decltype(NL)::value>(rhs, i); });
  if (damping_ != nullptr) {
    damped_joint_impulses(false);
    return contact_steps(d, dgamma);
  }
  // 2. The joint impulses with the stored block Thomas factors.
  joint_thomas_.solve(
      nj,
      [&](int j) -> Eigen::Vector4d {
        return -(joints_->front(j).tr_times(response_s_[j]) +
                 joints_->rear(j).tr_times(response_s_[j + 1]));
      },
      [&](int j) -> Eigen::Vector4d& { return joint_impulse_[j]; });
  return contact_steps(d, dgamma);
}

// Step 2 with damping: (L^T S R + C) x = -L^T s, the joint's six rows read L_j, its impulses
// act along R_j (engine/joint_damping.hpp), S_i and s_i the links' responses of step 1.
void ChainDelassus::damped_joint_impulses(bool factor) {
  const int nj = joints_->nj;
  if (factor) damping_->factor_system(response_S_.data(), damped_thomas_);
  damped_thomas_.solve(
      nj,
      [&](int j) -> JointDamping::Vec6d {
        return -damping_->rows_times(j, response_s_[j], response_s_[j + 1]);
      },
      [&](int j) -> JointDamping::Vec6d& { return damped_impulse_[j]; });
}

Vec6 ChainDelassus::damped_joint_force(int i) const {
  Vec6 f = Vec6::Zero();
  if (i > 0) f += damping_->force_rear(i - 1, damped_impulse_[i - 1]);
  if (i < joints_->nj) f += damping_->force_front(i, damped_impulse_[i]);
  return f;
}

bool ChainDelassus::contact_steps(Eigen::Ref<Eigen::VectorXd> d,
                                  Eigen::Ref<Eigen::VectorXd> dgamma) {
  const int nj = joints_->nj;
  double* __restrict dp = d.data();
  double* __restrict gp = dgamma.data();
  const int* __restrict start = link_start_.data();
  const int* __restrict order = link_contacts_.data();
  const ContactRows* __restrict rows = rows_;
  const Mat37* __restrict R = contact_solve_.data();
  const Mat63* __restrict Y = Y3_.data();
  const Mat63* __restrict W = W3_.data();
  const Vec6* __restrict Minv_links = joints_->Minv.data();
  // 3. The contact steps, link by link, and dgamma = W_i^T du_i with du_i = M^-1 (f_i + W_i d_i).
  for (int i = 0; i < n_; ++i) {
    const int a0 = start[i], a1 = start[i + 1];
    if (a1 == a0) continue;
    Vec6 f = Vec6::Zero();
    if (damping_ != nullptr) {
      f = damped_joint_force(i);
    } else {
      if (i > 0) f += joints_->rear(i - 1).times(joint_impulse_[i - 1]);
      if (i < nj) f += joints_->front(i).times(joint_impulse_[i]);
    }
    Vec6 du = Minv_links[i].cwiseProduct(f);
    for (int a = a0; a < a1; ++a) {
      const int k = order[a];
      const ContactRows& b = rows[k];
      Eigen::Vector3d dk = R[k].col(6) - R[k].leftCols<6>() * f;
      if (b.nrows == 3) {
        Eigen::Map<Eigen::Vector3d>(dp + b.row) = dk;
      } else {
        dp[b.row] = dk(0);
        dk.tail<2>().setZero();
      }
      du.noalias() += Y[k] * dk;
    }
    for (int a = a0; a < a1; ++a) {
      const int k = order[a];
      const ContactRows& b = rows[k];
      if (b.nrows == 3)
        Eigen::Map<Eigen::Vector3d>(gp + b.row).noalias() = W[k].transpose() * du;
      else
        gp[b.row] = W[k].col(0).dot(du);
    }
  }
  // Finite: every d_r * 0 is a zero, an infinite or NaN d_r makes it NaN (a vectorised sum,
  // where allFinite() tests entry by entry).
  return (d.head(m_).array() * 0.0).sum() == 0.0;
}

}  // namespace snake
