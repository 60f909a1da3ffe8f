// Proximal point functions of the set-valued force laws (section IV-B.3, eq. 60):
//   -gamma in N_C(lambda)  <=>  lambda = prox_C(lambda - r gamma),  r > 0.
// prox_C(x) is x if x is in C, else the point of C nearest to x (C convex).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace snake {

/// C_N = R+ = {lambda_N >= 0}: unilateral normal contact (56) and the inelastic impact law (57).
inline double prox_R_plus(double x) { return x > 0.0 ? x : 0.0; }

/// C_T = {lambda_T in R^2 : |lambda_T| <= radius}: isotropic Coulomb friction (58), radius =
/// mu lambda_N. A radius <= 0 is the set {0}.
/// `branch` tells which case gave it: kDiskEmpty (radius <= 0), kDiskInside (x itself) or
/// kDiskBoundary (x scaled onto the circle).
enum DiskBranch : unsigned char { kDiskEmpty, kDiskInside, kDiskBoundary };
inline Eigen::Vector2d prox_disk(const Eigen::Vector2d& x, double radius, DiskBranch& branch) {
  if (radius <= 0.0) {
    branch = kDiskEmpty;
    return Eigen::Vector2d::Zero();
  }
  const double n = x.norm();
  branch = n <= radius ? kDiskInside : kDiskBoundary;
  return n <= radius ? x : Eigen::Vector2d(x * (radius / n));
}
inline Eigen::Vector2d prox_disk(const Eigen::Vector2d& x, double radius) {
  DiskBranch branch;
  return prox_disk(x, radius, branch);
}

/// The friction set of scales, the union of two half-ellipses C = {x_1 <= 0 : (x_1 / (rho s_f))^2
/// + (x_2 / (rho s_t))^2 <= 1} u {x_1 >= 0 : the same with s_b}: semi-axis rho s_f toward -e_1
/// (the force resisting sliding toward +e_1), rho s_b toward +e_1, rho s_t across (convex: the
/// halves meet with a common tangent). Its prox in the metric of the half that x lies in,
///   prox(x) = S prox_disk(rho)(S^-1 x),  S = diag(x_1 < 0 ? s_f : s_b, s_t),
/// keeps that half (S and the disk's radial step keep the sign of x_1), so it is idempotent and
/// on each half the projection in the norm |S^-1 x| (non-expansive there); s_f = s_b is the
/// ellipse. A radius rho <= 0 is the set {0}. The solver's friction law on scales
/// (engine/solver.cpp) is Lambda_T = prox_scales(Lambda_T - r S^2 gamma_T) with S of the half.
inline Eigen::Vector2d prox_scales(const Eigen::Vector2d& x, double rho, double s_f, double s_b,
                                   double s_t) {
  const double s_1 = x(0) < 0.0 ? s_f : s_b;
  const Eigen::Vector2d p = prox_disk(Eigen::Vector2d(x(0) / s_1, x(1) / s_t), rho);
  return Eigen::Vector2d(s_1 * p(0), s_t * p(1));
}

}  // namespace snake
