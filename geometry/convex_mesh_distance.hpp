// The exact signed distance of a point to a convex mesh given by its face planes and triangles.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/pose.hpp"

namespace snake::geometry {

/// Signed distance [m] of p to the convex mesh whose face planes are `planes` ((n, d), n.x - d
/// <= 0 inside) and whose triangles are `corners` (3 corners each); *grad (if not null)
/// receives its unit gradient.
double convex_mesh_signed_distance(const std::vector<Eigen::Vector4d>& planes,
                                   const std::vector<Vec3>& corners, const Vec3& p, Vec3* grad);

}  // namespace snake::geometry
