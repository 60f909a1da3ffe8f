// Shared helpers of the engine tests: random states, numerical derivatives.
#pragma once

#include <random>

#include "engine/kinematics.hpp"
#include "engine/model.hpp"
#include "engine/state.hpp"

namespace snake::test {

/// A random unit quaternion.
inline Vec4 random_p(std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Vec4 p(N(rng), N(rng), N(rng), N(rng));
  return p.normalized();
}

/// A random state of n links (positions in a 2 m box, any orientation, velocities ~1).
inline State random_state(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  State s;
  s.q.resize(7 * model.n);
  s.u.resize(6 * model.n);
  for (int i = 0; i < model.n; ++i) {
    s.q.segment<3>(7 * i) = Vec3(U(rng), U(rng), U(rng));
    s.q.segment<4>(7 * i + 3) = random_p(rng);
    for (int k = 0; k < 6; ++k) s.u(6 * i + k) = U(rng);
  }
  return s;
}

/// Central difference (f(q + h F u) - f(q - h F u)) / 2h along the flow of u, with q advanced
/// by the exact exponential map (displace) so p stays on the unit sphere.
template <class F>
double flow_derivative(const Model& model, const State& s, F&& f, double h = 1e-6) {
  Eigen::VectorXd qp = s.q, qm = s.q;
  displace(model, qp, h * s.u);
  displace(model, qm, -h * s.u);
  return (f(qp) - f(qm)) / (2.0 * h);
}

}  // namespace snake::test
