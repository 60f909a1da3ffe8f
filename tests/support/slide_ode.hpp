// The maximum-dissipation slide of a point mass on the plane (per unit mass, normal force g) on
// the friction ellipse of semi-axes mu_a (along) and mu_c (across), the analytic oracle of the
// anisotropic and scales friction tests:
//   dv/dt = -g (mu_a^2 v_a, mu_c^2 v_c) / sqrt(mu_a^2 v_a^2 + mu_c^2 v_c^2),
// integrated by RK4 until it stops. Header-only.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace snake::test {

/// Returns the displacement until the stop (velocity v in the axis frame [m/s]); the stop time
/// into *t_stop if given. v_a keeps its sign while it decelerates: a slide stays on one half of
/// the scales law's set.
inline Eigen::Vector2d ode_slide(double mu_a, double mu_c, Eigen::Vector2d v, double* t_stop,
                                 double g = 9.81) {
  auto acc = [&](const Eigen::Vector2d& w) {
    const double d = std::hypot(mu_a * w(0), mu_c * w(1));
    return Eigen::Vector2d(-g * mu_a * mu_a * w(0) / d, -g * mu_c * mu_c * w(1) / d);
  };
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  const double h = 1e-6;
  double t = 0.0;
  for (;;) {
    const Eigen::Vector2d a0 = acc(v);
    if (v.norm() <= a0.norm() * h) {  // stops within this step: decelerate at a0 to rest
      const double tau = v.norm() / a0.norm();
      x += 0.5 * v * tau;
      t += tau;
      break;
    }
    const Eigen::Vector2d k1v = a0, k1x = v;
    const Eigen::Vector2d k2v = acc(v + 0.5 * h * k1v), k2x = v + 0.5 * h * k1v;
    const Eigen::Vector2d k3v = acc(v + 0.5 * h * k2v), k3x = v + 0.5 * h * k2v;
    const Eigen::Vector2d k4v = acc(v + h * k3v), k4x = v + h * k3v;
    x += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
  }
  if (t_stop) *t_stop = t;
  return x;
}

}  // namespace snake::test
