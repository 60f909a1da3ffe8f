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
inline Eigen::Vector2d prox_disk(const Eigen::Vector2d& x, double radius) {
  if (radius <= 0.0) return Eigen::Vector2d::Zero();
  const double n = x.norm();
  return n <= radius ? x : Eigen::Vector2d(x * (radius / n));
}

}  // namespace snake
