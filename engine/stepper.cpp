#include "engine/stepper.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/control.hpp"
#include "engine/dynamics.hpp"
#include "engine/ground.hpp"
#include "engine/kinematics.hpp"

namespace snake {

namespace {

using Mat4 = Eigen::Matrix4d;

int n_joints(const Model& model) { return std::max(model.n - 1, 0); }

// Stage 4: W_J at poses P and the block Cholesky factor of A = W_J^T M^-1 W_J.
// Joint i touches links i (rows 0-5 of W_Ji) and i+1 (rows 6-11), so A is block tridiagonal:
//   A_ii = Wa_i^T M^-1 Wa_i + Wb_i^T M^-1 Wb_i,  A_(i,i+1) = Wb_i^T M^-1 Wa_(i+1).
void factor_joints(const Model& model, const LinkPose* P, const Vec6& Minv, Workspace& ws) {
  const int nj = n_joints(model);
  for (int i = 0; i < nj; ++i) ws.W_J[i] = joint_force_directions(model, P[i], P[i + 1]);
  Mat4 C_prev = Mat4::Zero();
  for (int i = 0; i < nj; ++i) {
    const auto Wa = ws.W_J[i].topRows<6>();
    const auto Wb = ws.W_J[i].bottomRows<6>();
    Mat4 S = Wa.transpose() * Minv.asDiagonal() * Wa + Wb.transpose() * Minv.asDiagonal() * Wb;
    if (i > 0) S -= C_prev * C_prev.transpose();
    Eigen::LLT<Mat4> llt(S);
    ws.L_diag[i] = llt.matrixL();
    if (i + 1 < nj) {
      const Mat4 A_next = Wb.transpose() * Minv.asDiagonal() * ws.W_J[i + 1].topRows<6>();
      // C_i = A_(i+1,i) L_i^-T  <=>  C_i^T = L_i^-1 A_(i,i+1)
      C_prev = ws.L_diag[i].triangularView<Eigen::Lower>().solve(A_next).transpose();
      ws.L_sub[i] = C_prev;
    }
  }
}

// Forward substitution L y = b on the joint blocks, in place, starting at block `first`
// (the blocks before it are zero).
template <class V>
void forward_joints(const Workspace& ws, int nj, int first, V&& b) {
  for (int i = first; i < nj; ++i) {
    Eigen::Vector4d r = b.template segment<4>(4 * i);
    if (i > first) r -= ws.L_sub[i - 1] * b.template segment<4>(4 * (i - 1));
    b.template segment<4>(4 * i) = ws.L_diag[i].triangularView<Eigen::Lower>().solve(r);
  }
}

// Backward substitution L^T x = y, in place.
template <class V>
void backward_joints(const Workspace& ws, int nj, V&& y) {
  for (int i = nj - 1; i >= 0; --i) {
    Eigen::Vector4d r = y.template segment<4>(4 * i);
    if (i + 1 < nj) r -= ws.L_sub[i].transpose() * y.template segment<4>(4 * (i + 1));
    y.template segment<4>(4 * i) =
        ws.L_diag[i].transpose().triangularView<Eigen::Upper>().solve(r);
  }
}

// b = W_J^T v (4(n-1)).
void joint_velocities(const Workspace& ws, int nj, const Eigen::VectorXd& v, Eigen::VectorXd& b) {
  for (int i = 0; i < nj; ++i)
    b.segment<4>(4 * i) = ws.W_J[i].topRows<6>().transpose() * v.segment<6>(6 * i) +
                          ws.W_J[i].bottomRows<6>().transpose() * v.segment<6>(6 * (i + 1));
}

// v += M^-1 W_J x.
void add_joint_impulse(const Workspace& ws, int nj, const Vec6& Minv, const Eigen::VectorXd& x,
                       Eigen::VectorXd& v) {
  for (int i = 0; i < nj; ++i) {
    const Eigen::Vector4d xi = x.segment<4>(4 * i);
    v.segment<6>(6 * i) += Minv.cwiseProduct(ws.W_J[i].topRows<6>() * xi);
    v.segment<6>(6 * (i + 1)) += Minv.cwiseProduct(ws.W_J[i].bottomRows<6>() * xi);
  }
}

// v <- v - M^-1 W_J A^-1 W_J^T v: the part of v that satisfies the joints (gamma_J = 0).
void remove_joint_violation(const Workspace& ws, int nj, const Vec6& Minv, Eigen::VectorXd& v,
                            Eigen::VectorXd& rhs, Eigen::VectorXd& lambda) {
  if (nj == 0) return;
  joint_velocities(ws, nj, v, rhs);
  forward_joints(ws, nj, 0, rhs);
  backward_joints(ws, nj, rhs);
  lambda = -rhs;
  add_joint_impulse(ws, nj, Minv, lambda, v);
}

const Vec6& row_direction(const ContactPoint& c, int k) {
  return k == 0 ? c.w_N : (k == 1 ? c.w_T1 : c.w_T2);
}

double max_point_speed(const Model& model, const Eigen::VectorXd& u) {
  double v = 0.0;
  for (int i = 0; i < model.n; ++i)
    v = std::max(v, u.segment<3>(6 * i).norm() +
                        u.segment<3>(6 * i + 3).norm() * (model.L_GS + model.L_SC));
  return v;
}

}  // namespace

Workspace::Workspace(const Model& model) {
  const int n = model.n;
  const int nj = n_joints(model);
  const int nu = static_cast<int>(model.obstacles.size());
  q_M.resize(7 * n);
  q_A.resize(7 * n);
  P_M.resize(n);
  P_E.resize(n);
  h_M.resize(6 * n);
  tau_C.resize(6 * n);
  u_free.resize(6 * n);
  u_A.resize(6 * n);
  u_E.resize(6 * n);
  delta.resize(6 * n);
  W_J.resize(nj);
  L_diag.resize(nj);
  L_sub.resize(nj);
  joint_rhs.resize(4 * nj);
  Lambda_J.resize(4 * nj);
  // Box and mesh obstacles give up to 3 contacts per link: room for a snake along one wall.
  candidates.reserve(6 * n + 16);
  active.reserve(8 * n + 16);
  active_id.reserve(8 * n + 16);
  rows.reserve(8 * n + 16);
  forces.reserve(8 * n + 16);
  n_ids = 2 * n + 3 * n * nu;
  Lambda_prev.setZero(3 * n_ids);
  Lambda_prev_step.assign(n_ids, -1);
  reserve_rows(3 * (2 * n + 2 * n));
}

void Workspace::reserve_rows(int m_rows) {
  if (m_rows <= Y.cols()) return;
  const int cap = std::max(m_rows, 2 * static_cast<int>(Y.cols()));
  Y.resize(6, cap);
  Qt.resize(joint_rhs.size(), cap);
  G.resize(cap, cap);
  c.resize(cap);
  Lambda.resize(cap);
  gamma.resize(cap);
  first_joint.resize(cap);
  solver.reserve(cap);
}

int contact_id(const Model& model, const ContactPoint& c) {
  if (c.target == kGroundFront) return 2 * c.link;
  if (c.target == kGroundRear) return 2 * c.link + 1;
  return 2 * model.n + 3 * (c.link * static_cast<int>(model.obstacles.size()) + c.target) +
         c.feature;
}

double project_joints(const Model& model, int iterations, Eigen::VectorXd& q, Workspace& ws) {
  const int nj = n_joints(model);
  const Vec6 Minv = inverse_mass_diagonal(model);
  link_poses(model, q, ws.P_E.data());
  double worst = max_joint_gap(model, ws.P_E.data());
  for (int it = 0; it < iterations && nj > 0; ++it) {
    if (worst < 1e-14) break;
    factor_joints(model, ws.P_E.data(), Minv, ws);
    for (int i = 0; i < nj; ++i)
      ws.joint_rhs.segment<4>(4 * i) = -joint_gaps(model, ws.P_E[i], ws.P_E[i + 1]);
    forward_joints(ws, nj, 0, ws.joint_rhs);
    backward_joints(ws, nj, ws.joint_rhs);  // lambda = A^-1 (-g_J)
    ws.delta.setZero();
    add_joint_impulse(ws, nj, Minv, ws.joint_rhs, ws.delta);  // M^-1 W_J lambda
    displace(model, q, ws.delta);
    link_poses(model, q, ws.P_E.data());
    worst = max_joint_gap(model, ws.P_E.data());
  }
  return worst;
}

void step(const Model& model, const Options& opt, double dt, ObstacleDetector* detector,
          State& state, Workspace& ws, StepReport& report) {
  const int n = model.n;
  const int nj = n_joints(model);
  const Vec6 Minv = inverse_mass_diagonal(model);
  const double t_M = state.t + 0.5 * dt;
  ws.q_A = state.q;
  ws.u_A = state.u;

  // 1. midpoint
  advance(model, state.q, state.u, 0.5 * dt, ws.q_M);
  normalize_quaternions(model, ws.q_M);
  link_poses(model, ws.q_M, ws.P_M.data());

  // 2. smooth forces and control torques at the midpoint (velocities of t_A)
  control_torques(model, ws.P_M.data(), state.u, t_M, ws.tau_C);
  if (opt.gyroscopic_predictor) {
    // The body rates at t_M, predicted by half an explicit step of the free Euler equations,
    // make the gyroscopic term a midpoint evaluation (second order) instead of an explicit one.
    smooth_forces(model, state.u, ws.h_M);
    ws.delta = state.u;
    for (int i = 0; i < n; ++i)
      ws.delta.segment<3>(6 * i + 3) +=
          0.5 * dt * Minv.tail<3>().cwiseProduct(ws.h_M.segment<3>(6 * i + 3) + ws.tau_C.segment<3>(6 * i + 3));
    smooth_forces(model, ws.delta, ws.h_M);
  } else {
    smooth_forces(model, state.u, ws.h_M);
  }
  for (int i = 0; i < n; ++i)
    ws.u_free.segment<6>(6 * i) =
        state.u.segment<6>(6 * i) +
        Minv.cwiseProduct(ws.h_M.segment<6>(6 * i) + ws.tau_C.segment<6>(6 * i)) * dt;

  // 3. contacts: the active sets I (ground, eq. 48) and H (obstacles, eq. 49)
  ws.active.clear();
  ws.active_id.clear();
  if (model.has_ground) {
    for (int i = 0; i < n; ++i)
      for (int f = 0; f < 2; ++f) {
        const bool front = f == 0;
        if (ground_gap(model, ws.P_M[i], front) <= opt.activation_tol)
          ws.active.push_back(ground_contact(model, opt.friction_point, ws.P_M[i], i, front));
      }
  }
  report.active_ground = static_cast<int>(ws.active.size());
  if (detector && !model.obstacles.empty()) {
    ws.candidates.clear();
    const double margin = std::max(opt.obstacle_margin, 2.0 * max_point_speed(model, state.u) * dt);
    detector->detect(model, ws.P_M.data(), margin, ws.candidates);
    for (const ContactPoint& cp : ws.candidates)
      if (cp.g <= opt.activation_tol) ws.active.push_back(cp);
  }
  report.active_obstacle = static_cast<int>(ws.active.size()) - report.active_ground;

  ws.rows.clear();
  int m = 0;
  for (const ContactPoint& cp : ws.active) {
    ContactRows r;
    r.row = m;
    r.mu = cp.mu;
    r.nrows = cp.mu > 0.0 ? 3 : 1;
    const bool ground = cp.target < 0;
    r.r_N = ground ? opt.r_N : opt.r_H;
    r.r_T = opt.r_T;
    ws.rows.push_back(r);
    ws.active_id.push_back(contact_id(model, cp));
    m += r.nrows;
  }
  ws.m = m;
  ws.reserve_rows(m);

  // 4. joints
  factor_joints(model, ws.P_M.data(), Minv, ws);

  // 5. contact problem. u_free,J: the joint-consistent free velocity.
  remove_joint_violation(ws, nj, Minv, ws.u_free, ws.joint_rhs, ws.Lambda_J);
  auto Y = ws.Y.leftCols(m);
  auto Qt = ws.Qt.leftCols(m);
  auto G = ws.G.topLeftCorner(m, m);
  auto c = ws.c.head(m);
  auto Lambda = ws.Lambda.head(m);
  Qt.setZero();
  for (std::size_t k = 0; k < ws.active.size(); ++k) {
    const ContactPoint& cp = ws.active[k];
    const ContactRows& r = ws.rows[k];
    const int l = cp.link;
    const int id = ws.active_id[k];
    const bool warm = ws.Lambda_prev_step[id] == ws.step_count - 1;
    for (int j = 0; j < r.nrows; ++j) {
      const int col = r.row + j;
      const Vec6& w = row_direction(cp, j);
      Y.col(col) = Minv.cwiseProduct(w);
      c(col) = w.dot(ws.u_free.segment<6>(6 * l));
      Lambda(col) = warm ? ws.Lambda_prev(3 * id + j) : 0.0;
      ws.first_joint[col] = nj;
      if (nj == 0) continue;
      // Q = W_J^T M^-1 w: link l is the rear side of joint l-1 and the front side of joint l.
      int first = nj;
      if (l >= 1) {
        Qt.col(col).segment<4>(4 * (l - 1)) = ws.W_J[l - 1].bottomRows<6>().transpose() * Y.col(col);
        first = l - 1;
      }
      if (l < nj) {
        Qt.col(col).segment<4>(4 * l) = ws.W_J[l].topRows<6>().transpose() * Y.col(col);
        first = std::min(first, l);
      }
      forward_joints(ws, nj, first, Qt.col(col));
      ws.first_joint[col] = first;
    }
  }
  // -W^T M^-1 W_J A^-1 W_J^T M^-1 W = -Qt^T Qt. Column k of Qt is zero above the first joint
  // of its link (the forward substitution starts there), so each entry is a dot product of the
  // columns' common tails; G is symmetric.
  for (int a = 0; a < m; ++a)
    for (int b = a; b < m; ++b) {
      const int start = 4 * std::max(ws.first_joint[a], ws.first_joint[b]);
      const int len = 4 * nj - start;
      const double v = len > 0 ? -Qt.col(a).segment(start, len).dot(Qt.col(b).segment(start, len)) : 0.0;
      G(a, b) = v;
      G(b, a) = v;
    }
  for (std::size_t a = 0; a < ws.active.size(); ++a)
    for (std::size_t b = 0; b < ws.active.size(); ++b) {
      if (ws.active[a].link != ws.active[b].link) continue;
      const ContactRows& ra = ws.rows[a];
      const ContactRows& rb = ws.rows[b];
      for (int i = 0; i < ra.nrows; ++i)
        for (int j = 0; j < rb.nrows; ++j)
          G(ra.row + i, rb.row + j) += row_direction(ws.active[a], i).dot(Y.col(rb.row + j));
    }

  const SolveResult sr = ws.solver.solve(G, c, ws.rows.data(), static_cast<int>(ws.rows.size()),
                                         Lambda, opt);
  report.converged = sr.converged;
  report.used_fallback = sr.used_fallback;
  report.iterations = sr.iterations;
  report.residual = sr.residual;

  // 6. velocities: u_E = u_free,J + M_J^-1 W Lambda
  ws.u_E = ws.u_free;
  for (std::size_t k = 0; k < ws.active.size(); ++k) {
    const int l = ws.active[k].link;
    for (int j = 0; j < ws.rows[k].nrows; ++j)
      ws.u_E.segment<6>(6 * l) += Y.col(ws.rows[k].row + j) * Lambda(ws.rows[k].row + j);
  }
  remove_joint_violation(ws, nj, Minv, ws.u_E, ws.joint_rhs, ws.Lambda_J);
  auto gamma = ws.gamma.head(m);
  gamma.noalias() = G * Lambda;
  gamma += c;

  // Warm start store and the contact forces for display.
  ws.forces.clear();
  for (std::size_t k = 0; k < ws.active.size(); ++k) {
    const ContactPoint& cp = ws.active[k];
    const ContactRows& r = ws.rows[k];
    const int id = ws.active_id[k];
    ws.Lambda_prev.segment<3>(3 * id).setZero();
    for (int j = 0; j < r.nrows; ++j) ws.Lambda_prev(3 * id + j) = Lambda(r.row + j);
    ws.Lambda_prev_step[id] = ws.step_count;
    ContactForce f;
    f.link = cp.link;
    f.target = cp.target;
    f.point = cp.point;
    f.normal_force = cp.normal * (Lambda(r.row) / dt);
    if (r.nrows == 3)
      f.friction_force = (cp.t1 * Lambda(r.row + 1) + cp.t2 * Lambda(r.row + 2)) / dt;
    ws.forces.push_back(f);
  }

  // 7. end point
  advance(model, ws.q_M, ws.u_E, 0.5 * dt, state.q);
  normalize_quaternions(model, state.q);
  state.u = ws.u_E;
  state.t += dt;
  if (opt.joint_projection)
    report.joint_gap = project_joints(model, opt.joint_projection_iterations, state.q, ws);
  else {
    link_poses(model, state.q, ws.P_E.data());
    report.joint_gap = max_joint_gap(model, ws.P_E.data());
  }

  // Diagnostics at q_E: the smallest gap of any contact.
  double g_min = std::numeric_limits<double>::infinity();
  if (model.has_ground)
    for (int i = 0; i < n; ++i)
      g_min = std::min({g_min, ground_gap(model, ws.P_E[i], true), ground_gap(model, ws.P_E[i], false)});
  if (detector && !model.obstacles.empty()) {
    ws.candidates.clear();
    detector->detect(model, ws.P_E.data(), 0.0, ws.candidates);
    for (const ContactPoint& cp : ws.candidates) g_min = std::min(g_min, cp.g);
  }
  report.min_gap = g_min;
  report.t = state.t;
  ++ws.step_count;
}

}  // namespace snake
