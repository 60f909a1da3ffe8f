#include "engine/model.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace snake {

void set_ground_slope(Model& model, double slope, double downhill) {
  model.ground_slope = slope;
  model.ground_downhill = downhill;
  const Eigen::Vector3d axis(-std::sin(downhill), std::cos(downhill), 0.0);  // e_z x d
  model.ground_frame = slope == 0.0 ? Eigen::Matrix3d::Identity()
                                    : Eigen::AngleAxisd(slope, axis).toRotationMatrix();
}

double Model::max_radius() const {
  double r = link.L_SC;
  if (!bodies.empty()) {
    r = bodies.front().L_SC;
    for (const LinkBody& b : bodies) r = std::max(r, b.L_SC);
  }
  return r;
}

double Model::total_mass() const {
  if (bodies.empty()) return link.m * n;
  double M = 0.0;
  for (const LinkBody& b : bodies) M += b.m;
  return M;
}

}  // namespace snake
