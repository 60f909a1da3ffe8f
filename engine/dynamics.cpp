#include "engine/dynamics.hpp"

namespace snake {

Vec6 mass_diagonal(const Model& model, int i) {
  const LinkBody& b = model.body(i);
  Vec6 d;
  d << b.m, b.m, b.m, b.Theta1, b.Theta1, b.Theta3;
  return d;
}

Vec6 inverse_mass_diagonal(const Model& model, int i) {
  return mass_diagonal(model, i).cwiseInverse();
}

void smooth_forces(const Model& model, const Eigen::VectorXd& u, Eigen::VectorXd& h) {
  for (int i = 0; i < model.n; ++i) {
    const LinkBody& b = model.body(i);
    const Vec3 Theta(b.Theta1, b.Theta1, b.Theta3);
    const Vec3 omega = u.segment<3>(6 * i + 3);
    h.segment<3>(6 * i) = b.m * model.gravity;
    h.segment<3>(6 * i + 3) = -omega.cross(Theta.cwiseProduct(omega));  // -omega~ Theta omega
  }
}

double kinetic_energy(const Model& model, const Eigen::VectorXd& u) {
  double T = 0.0;
  for (int i = 0; i < model.n; ++i) {
    const Vec6 M = mass_diagonal(model, i);
    T += 0.5 * u.segment<6>(6 * i).cwiseAbs2().dot(M);
  }
  return T;
}

double potential_energy(const Model& model, const Eigen::VectorXd& q) {
  double V = 0.0;
  for (int i = 0; i < model.n; ++i) V -= model.body(i).m * model.gravity.dot(q.segment<3>(7 * i));
  return V;
}

}  // namespace snake
