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

// Calls f(std::integral_constant<int, nq>{}) for a reduced link system of nq = 1..12 rows,
// f(<0>) otherwise (none, or more: sizes at run time).
template <class F>
void by_reduced_rows(int nq, F&& f) {
  switch (nq) {
    case 1:
      f(std::integral_constant<int, 1>{});
      break;
    case 2:
      f(std::integral_constant<int, 2>{});
      break;
    case 3:
      f(std::integral_constant<int, 3>{});
      break;
    case 4:
      f(std::integral_constant<int, 4>{});
      break;
    case 5:
      f(std::integral_constant<int, 5>{});
      break;
    case 6:
      f(std::integral_constant<int, 6>{});
      break;
    case 7:
      f(std::integral_constant<int, 7>{});
      break;
    case 8:
      f(std::integral_constant<int, 8>{});
      break;
    case 9:
      f(std::integral_constant<int, 9>{});
      break;
    case 10:
      f(std::integral_constant<int, 10>{});
      break;
    case 11:
      f(std::integral_constant<int, 11>{});
      break;
    case 12:
      f(std::integral_constant<int, 12>{});
      break;
    default:
      f(std::integral_constant<int, 0>{});
      break;
  }
}

// The n x n system in A (rows of w = padded(n) + 8 doubles: the matrix in columns [0, n),
// zeros up to P = padded(n), then 7 right-hand columns and a zero, so that a row operation is a
// few whole SIMD vectors) reduced by Gaussian elimination with partial pivoting (whole rows
// swapped, LAPACK style), then back substitution on the right-hand columns (the pivot rows
// scaled to 1). Those row operations also run over the eliminated columns, which keep
// rounding-level leftovers that nothing reads (no scalar fix-ups: a scalar store into a row
// that is read back whole next stalls on store forwarding, on the critical path). The
// multipliers and inverse pivots (Lm, n x n), the scaled U above the diagonal (in A; its
// diagonal taken as 1) and the row swaps (piv) stay for lu_solve. N = n at compile time (0:
// at run time).
template <int N>
void lu_factor(double* A, double* Lm, int* piv, int n_rows) {
  constexpr int WF = N > 0 ? ChainDelassus::padded(N) + 8 : Eigen::Dynamic;
  const int n = N > 0 ? N : n_rows;
  using Row = Eigen::Map<Eigen::Matrix<double, 1, WF>>;
  using Rhs = Eigen::Map<Eigen::Matrix<double, 1, 8>>;
  const int P = ChainDelassus::padded(n), w = P + 8;
  for (int c = 0; c < n; ++c) {
    int p = c;
    double best = std::abs(A[c * w + c]);
    for (int r = c + 1; r < n; ++r) {
      const double v = std::abs(A[r * w + c]);
      p = v > best ? r : p;
      best = v > best ? v : best;
    }
    piv[c] = p;
    if (p != c) {
      Row(A + c * w, w).swap(Row(A + p * w, w));
      for (int t = 0; t < c; ++t) std::swap(Lm[c * n + t], Lm[p * n + t]);
    }
    const double inv = 1.0 / A[c * w + c];
    Lm[c * n + c] = inv;
    Row rc(A + c * w, w);
    rc *= inv;
    for (int r = c + 1; r < n; ++r) {
      const double f = A[r * w + c];
      Lm[r * n + c] = f;
      Row(A + r * w, w).noalias() -= f * rc;
    }
  }
  for (int c = n - 1; c >= 0; --c) {
    const Rhs xc(A + c * w + P);
    for (int r = 0; r < c; ++r) Rhs(A + r * w + P).noalias() -= A[r * w + c] * xc;
  }
}

// b := K^-1 b with lu_factor's LU: P K = L U with L's rows swapped by the later pivots too
// (LAPACK style): all the row swaps first, then L y = P b (L's diagonal holds the inverse
// pivots), then U x = y.
template <int N>
void lu_solve(const double* __restrict A, const double* __restrict Lm, const int* piv,
              double* __restrict b, int n_rows) {
  const int n = N > 0 ? N : n_rows;
  const int w = ChainDelassus::padded(n) + 8;
  for (int c = 0; c < n; ++c) std::swap(b[c], b[piv[c]]);
  for (int c = 0; c < n; ++c) {
    const double bc = b[c] * Lm[c * n + c];
    b[c] = bc;
    for (int r = c + 1; r < n; ++r) b[r] -= Lm[r * n + c] * bc;
  }
  for (int c = n - 1; c >= 0; --c) {
    const double bc = b[c];
    for (int r = 0; r < c; ++r) b[r] -= A[r * w + c] * bc;
  }
}

Eigen::Vector3d contact_rhs(const ContactRows& b, const Eigen::Ref<const Eigen::VectorXd>& rhs) {
  return b.nrows == 3 ? Eigen::Vector3d(rhs.segment<3>(b.row))
                      : Eigen::Vector3d(rhs(b.row), 0.0, 0.0);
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
  reduced_maps_.resize(2 * multipliers_.size());
  link_nq_.assign(n_, -1);
  comb_.resize(padded(12) + 8);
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
    reduced_.resize(cap);
    known_.resize(cap);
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
  if (2 * lm_size > reduced_maps_.size()) reduced_maps_.resize(2 * lm_size);
  if (3 * max_k > static_cast<int>(rhs_local_.size())) rhs_local_.resize(3 * max_k);
  if (padded(3 * max_k) + 8 > static_cast<int>(comb_.size())) comb_.resize(padded(3 * max_k) + 8);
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
// pivoting (lu_factor), which leaves R = [K^-1 D_b Y^T | K^-1 rhs] per contact (contact_solve_),
// then S = M^-1 - Y R(:,0:6) and s = Y R(:,6). NL = nl at compile time (0: from k). Each row of A
// holds K in columns [0, nl), zeros up to P = padded(nl), and the 7 right-hand columns and a zero
// from P on. The multipliers and inverse pivots (multipliers_), the scaled U (in A) and the row
// swaps (piv_) stay for resolve_newton.
template <int NL>
void ChainDelassus::eliminate_link(const NewtonBlocks& J,
                                   const Eigen::Ref<const Eigen::VectorXd>& rhs, int i) {
  constexpr int WF = NL > 0 ? padded(NL) + 8 : Eigen::Dynamic;
  using Row = Eigen::Map<Eigen::Matrix<double, 1, WF>>;
  using ConstRow = Eigen::Map<const Eigen::Matrix<double, 1, WF>>;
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
    Mat3 Da = J.D_a[kc];
    const Mat3& Db = J.D_b[kc];
    if (b.nrows == 1) {  // padding rows: identity
      Da.bottomRows<2>().setZero();
      Da(1, 1) = Da(2, 2) = 1.0;
    }
    const ConstRow T0(T + 3 * a * w, w), T1(T + (3 * a + 1) * w, w), T2(T + (3 * a + 2) * w, w);
    for (int r = 0; r < 3; ++r) {
      Row row(A + (3 * a + r) * w, w);
      row.noalias() = Db(r, 0) * T0 + Db(r, 1) * T1 + Db(r, 2) * T2;  // [D_b G | 0 | D_b Y^T | 0]
      for (int t = 0; t < 3; ++t) row[3 * a + t] += Da(r, t);
      row[P + 6] = r < b.nrows ? rhs(b.row + r) : 0.0;
    }
  }
  lu_factor<NL>(A, Lm, piv, nl);
  // R per contact; S = M^-1 - Y R(:,0:6), s = Y R(:,6). Y's columns, padded to 8 rows with
  // zeros, are T's rows from column P on (the same products as Y3_): the 8-row products run on
  // whole SIMD vectors where a 6-row one takes three half vectors a column, each entry the same
  // arithmetic (a multiply and two fused multiply-adds over the contact's three rows).
  using Mat8 = Eigen::Matrix<double, 8, 6>;
  using Y8 = Eigen::Map<const Eigen::Matrix<double, 8, 3>, Eigen::Unaligned, Eigen::OuterStride<>>;
  Mat8 S = Mat8::Zero();
  S.topRows<6>().diagonal() = Minv(i);
  Eigen::Matrix<double, 8, 1> sv = Eigen::Matrix<double, 8, 1>::Zero();
  for (int a = 0; a < k; ++a) {
    Mat37& R = contact_solve_[ks[a]];
    for (int r = 0; r < 3; ++r)
      R.row(r) = Eigen::Map<const Eigen::Matrix<double, 1, 7>>(A + (3 * a + r) * w + P);
    const Y8 Y(T + 3 * a * w + P, Eigen::OuterStride<>(w));
    S.noalias() -= Y * R.leftCols<6>();
    sv.noalias() += Y * R.col(6);
  }
  response_S_[i] = S.topRows<6>();
  response_s_[i] = sv.head<6>();
}

int ChainDelassus::reduce_link(const NewtonBlocks& J, int i) {
  const int k0 = link_start_[i], k = link_start_[i + 1] - k0;
  if (k > 4) return -1;  // eliminate_link at sizes from run time
  int nq = 0, nloc = 0;
  bool any = false;
  for (int a = 0; a < k; ++a) {
    const int kc = link_contacts_[k0 + a];
    Reduced& r = reduced_[kc];
    Mat3 Da = J.D_a[kc];
    if (rows_[kc].nrows == 1) {  // padding rows: identity
      Da.bottomRows<2>().setZero();
      Da(1, 1) = Da(2, 2) = 1.0;
    }
    r.q = J.coupled[kc];
    r.z = nq;
    r.loc = nloc;
    nq += r.q;
    nloc += 3 - r.q;
    r.identity = r.q == 3;
    if (r.identity) {
      r.Dr = Da;
      r.Db = J.D_b[kc];
      r.kept[0] = 0, r.kept[1] = 1, r.kept[2] = 2;
      continue;
    }
    any = true;
    const Mat3& Q = J.basis[kc];
    r.Dr.noalias() = Q.transpose() * Da;
    r.Db.noalias() = Q.transpose() * J.D_b[kc];
    r.Mr = Q.transpose();
    // The local rows (q..2) reduced to a triangular set, each pivoting on the largest entry of
    // the columns not yet taken.
    bool used[3] = {false, false, false};
    for (int t = 0; t < 3 - r.q; ++t) {
      const int row = r.q + t;
      int pc = 0;
      double best = -1.0;
      for (int c = 0; c < 3; ++c)
        if (!used[c] && std::abs(r.Dr(row, c)) > best) best = std::abs(r.Dr(row, c)), pc = c;
      used[pc] = true;
      r.pc[t] = pc;
      r.inv(t) = 1.0 / r.Dr(row, pc);
      for (int u = row + 1; u < 3; ++u) {
        const double g = r.Dr(u, pc) * r.inv(t);
        r.Dr.row(u) -= g * r.Dr.row(row);
        r.Mr.row(u) -= g * r.Mr.row(row);
      }
    }
    for (int c = 0, n_kept = 0; c < 3; ++c)
      if (!used[c]) r.kept[n_kept++] = c;
  }
  if (!any) return -1;
  // The maps B_i, C_i: contact by contact, dLambda = B z + C l from the local rows
  // (triangular, last first): the kept unknowns are z, each dropped one
  // x(pc_t) = (l_t - Dr_t x) / Dr_t(pc_t).
  const int nl = 3 * k;
  double* maps = reduced_maps_.data() + 2 * mult_offset_[i];
  Eigen::Map<Eigen::MatrixXd> B(maps, nl, nl), C(maps + nl * nl, nl, nl);
  B.setZero();
  C.setZero();
  for (int a = 0; a < k; ++a) {
    const Reduced& r = reduced_[link_contacts_[k0 + a]];
    const int nlc = 3 - r.q;
    for (int col = 0; col < 3; ++col) {  // z's columns kept[0..q), then l's
      if (col >= r.q && col - r.q >= nlc) break;
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      if (col < r.q) x(r.kept[col]) = 1.0;
      for (int t = nlc - 1; t >= 0; --t)
        x(r.pc[t]) = r.inv(t) * ((col - r.q == t ? 1.0 : 0.0) - r.Dr.row(r.q + t).dot(x));
      if (col < r.q)
        B.block<3, 1>(3 * a, r.z + col) = x;
      else
        C.block<3, 1>(3 * a, r.loc + col - r.q) = x;
    }
  }
  return nq;
}

void ChainDelassus::reduced_rhs(const Eigen::Ref<const Eigen::VectorXd>& rhs, int i) {
  for (int a = link_start_[i]; a < link_start_[i + 1]; ++a) {
    const int kc = link_contacts_[a];
    const Reduced& r = reduced_[kc];
    const Eigen::Vector3d b = contact_rhs(rows_[kc], rhs);
    if (r.identity)
      known_[kc] = b;
    else
      known_[kc].noalias() = r.Mr * b;
  }
}

// eliminate_link for a link whose contacts have local rows (NewtonBlocks::basis, reduce_link):
// in the rows Q^T J each local row involves its own contact's three unknowns only, and with
// them dLambda_i = B_i z + C_i l (reduce_link; z the kept unknowns, l the local rows'
// right-hand side). The coupled rows g dLambda_i + ... = rhs_c then read (g B_i) z + ... =
// rhs_c - (g C_i) l: the nq x nq system of the coupled rows in z (a 4x4 for two sliding
// contacts where eliminate_link takes 6x6), factored as eliminate_link's, with f = g C_i in
// multipliers_ after its LU (for resolve_newton); R = B_i R_z, plus C_i l in its last column.
template <int NL>
void ChainDelassus::eliminate_reduced(const Eigen::Ref<const Eigen::VectorXd>& rhs, int i) {
  static_assert(NL > 0, "reduced links have 1 to 4 contacts");
  constexpr int WF = padded(NL) + 8;
  using Row = Eigen::Map<Eigen::Matrix<double, 1, WF>>;
  using ConstRow = Eigen::Map<const Eigen::Matrix<double, 1, WF>>;
  using RowL = Eigen::Matrix<double, 1, NL>;
  using MapL = Eigen::Map<const Eigen::Matrix<double, NL, NL>>;
  const LinkRows lr = link_rows<NL>(i);
  const int k0 = lr.first, PT = lr.pad, wT = lr.width;
  constexpr int k = NL / 3;
  const int nq = link_nq_[i], P = padded(nq), w = P + 8, nloc = NL - nq;
  double* A = augmented_.data() + lr.offset;
  double* Lm = multipliers_.data() + lr.mult_offset;
  double* Fm = Lm + nq * nq;  // nq x nloc: f of each coupled row
  int* piv = piv_.data() + 3 * k0;
  const int* ks = link_contacts_.data() + k0;
  const double* T = local_delassus_.data() + lr.offset;
  const double* maps = reduced_maps_.data() + 2 * lr.mult_offset;
  const MapL B(maps), C(maps + NL * NL);
  reduced_rhs(rhs, i);
  Eigen::Matrix<double, NL, 1> l = Eigen::Matrix<double, NL, 1>::Zero();
  for (int a = 0; a < k; ++a) {
    const Reduced& r = reduced_[ks[a]];
    for (int t = r.q; t < 3; ++t) l(r.loc + t - r.q) = known_[ks[a]](t);
  }
  double* comb = comb_.data();
  for (int a = 0; a < k; ++a) {
    const Reduced& r = reduced_[ks[a]];
    const ConstRow T0(T + 3 * a * wT), T1(T + (3 * a + 1) * wT), T2(T + (3 * a + 2) * wT);
    for (int j = 0; j < r.q; ++j) {
      Row(comb).noalias() = r.Db(j, 0) * T0 + r.Db(j, 1) * T1 + r.Db(j, 2) * T2;
      for (int t = 0; t < 3; ++t) comb[3 * a + t] += r.Dr(j, t);
      const Eigen::Map<const RowL> g(comb);
      const int row = r.z + j;
      double* out = A + row * w;
      Eigen::Map<RowL>(out).noalias() = g * B;  // zeros from nq on (B's columns)
      const RowL f = g * C;
      for (int u = 0; u < nloc; ++u) Fm[row * nloc + u] = f(u);
      const double rh = known_[ks[a]](j) - f.dot(l.transpose());
      for (int t = nq; t < P; ++t) out[t] = 0.0;
      Eigen::Map<Eigen::Matrix<double, 1, 8>>(out + P) =
          Eigen::Map<const Eigen::Matrix<double, 1, 8>>(comb + PT);  // [D_b Y^T | 0 0]
      out[P + 6] = rh;
    }
  }
  by_reduced_rows(nq, [&](auto NQ) { lu_factor<decltype(NQ)::value>(A, Lm, piv, nq); });
  Eigen::Matrix<double, NL, 7> Rz = Eigen::Matrix<double, NL, 7>::Zero();
  for (int t = 0; t < nq; ++t)
    Rz.row(t) = Eigen::Map<const Eigen::Matrix<double, 1, 7>>(A + t * w + P);
  Eigen::Matrix<double, NL, 7> Rl;
  Rl.noalias() = B * Rz;
  Rl.col(6).noalias() += C * l;
  using Mat8 = Eigen::Matrix<double, 8, 6>;
  using Y8 = Eigen::Map<const Eigen::Matrix<double, 8, 3>, Eigen::Unaligned, Eigen::OuterStride<>>;
  Mat8 S = Mat8::Zero();
  S.topRows<6>().diagonal() = Minv(i);
  Eigen::Matrix<double, 8, 1> sv = Eigen::Matrix<double, 8, 1>::Zero();
  for (int a = 0; a < k; ++a) {
    Mat37& R = contact_solve_[ks[a]];
    R = Rl.template middleRows<3>(3 * a);
    const Y8 Y(T + 3 * a * wT + PT, Eigen::OuterStride<>(wT));
    S.noalias() -= Y * R.leftCols<6>();
    sv.noalias() += Y * R.col(6);
  }
  response_S_[i] = S.topRows<6>();
  response_s_[i] = sv.head<6>();
}

// solve_link on a reduced link (eliminate_reduced's factors): the coupled rows' right-hand side
// less f l, the LU solve, dLambda_i = B_i z + C_i l.
template <int NL>
void ChainDelassus::solve_reduced(const Eigen::Ref<const Eigen::VectorXd>& rhs, int i) {
  static_assert(NL > 0, "reduced links have 1 to 4 contacts");
  using MapL = Eigen::Map<const Eigen::Matrix<double, NL, NL>>;
  const LinkRows lr = link_rows<NL>(i);
  const int k0 = lr.first;
  constexpr int k = NL / 3;
  const int nq = link_nq_[i], nloc = NL - nq;
  const double* __restrict A = augmented_.data() + lr.offset;
  const double* __restrict Lm = multipliers_.data() + lr.mult_offset;
  const double* __restrict Fm = Lm + nq * nq;
  const int* piv = piv_.data() + 3 * k0;
  const int* ks = link_contacts_.data() + k0;
  const double* maps = reduced_maps_.data() + 2 * lr.mult_offset;
  const MapL B(maps), C(maps + NL * NL);
  reduced_rhs(rhs, i);
  Eigen::Matrix<double, NL, 1> l = Eigen::Matrix<double, NL, 1>::Zero();
  for (int a = 0; a < k; ++a) {
    const Reduced& r = reduced_[ks[a]];
    for (int t = r.q; t < 3; ++t) l(r.loc + t - r.q) = known_[ks[a]](t);
  }
  Eigen::Matrix<double, NL, 1> z = Eigen::Matrix<double, NL, 1>::Zero();
  for (int a = 0; a < k; ++a) {
    const Reduced& r = reduced_[ks[a]];
    for (int j = 0; j < r.q; ++j) {
      const int row = r.z + j;
      double rh = known_[ks[a]](j);
      for (int u = 0; u < nloc; ++u) rh -= Fm[row * nloc + u] * l(u);
      z(row) = rh;
    }
  }
  by_reduced_rows(nq, [&](auto NQ) { lu_solve<decltype(NQ)::value>(A, Lm, piv, z.data(), nq); });
  Eigen::Matrix<double, NL, 1> x;
  x.noalias() = B * z;
  x.noalias() += C * l;
  Vec6 sv = Vec6::Zero();
  for (int a = 0; a < k; ++a) {
    const int kc = ks[a];
    contact_solve_[kc].col(6) = x.template segment<3>(3 * a);
    sv.noalias() += Y3_[kc] * contact_solve_[kc].col(6);
  }
  response_s_[i] = sv;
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
    const int nq = J.basis != nullptr ? reduce_link(J, i) : -1;
    link_nq_[i] = nq;
    if (nq < 0)
      by_link_rows(k_i, [&](auto NL) { eliminate_link<decltype(NL)::value>(J, rhs, i); });
    else
      by_link_rows(k_i, [&](auto NL) {
        if constexpr (decltype(NL)::value > 0) eliminate_reduced<decltype(NL)::value>(rhs, i);
      });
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
  const int k0 = lr.first, k = lr.k, nl = lr.nl;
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
  lu_solve<NL>(A, Lm, piv, b, nl);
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
  for (int i = 0; i < n_; ++i) {
    const int k = link_start_[i + 1] - link_start_[i];
    if (k == 0) continue;
    if (const int nq = link_nq_[i]; nq < 0)
      by_link_rows(k, [&](auto NL) { solve_link<decltype(NL)::value>(rhs, i); });
    else
      by_link_rows(k, [&](auto NL) {
        if constexpr (decltype(NL)::value > 0) solve_reduced<decltype(NL)::value>(rhs, i);
      });
  }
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
