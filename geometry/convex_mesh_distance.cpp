// The exact signed distance to a convex mesh (geometry/convex_mesh_distance.hpp).
#include "geometry/convex_mesh_distance.hpp"

#include <cmath>

#include "geometry/terrain_contact.hpp"

namespace snake::geometry {

// The exact signed distance of p to the convex mesh (planes, corners) (inside: max over the face
// planes; outside: min over the triangles of the point-triangle distance); *grad (if not null)
// receives its unit gradient (inside: the normal of the nearest face plane).
double convex_mesh_signed_distance(const std::vector<Eigen::Vector4d>& planes,
                                   const std::vector<Vec3>& corners, const Vec3& p, Vec3* grad) {
  double best = -INFINITY;
  for (const Eigen::Vector4d& pl : planes) {
    const double v = pl.head<3>().dot(p) - pl(3);
    if (v > best) {
      best = v;
      if (grad) *grad = pl.head<3>();
    }
  }
  if (best <= 0.0) return best;  // inside (or on the surface): the nearest face
  double d2 = INFINITY;
  Vec3 q = p;
  for (std::size_t k = 0; k + 2 < corners.size(); k += 3) {
    const Vec3 cq = closest_point_on_triangle(p, corners[k], corners[k + 1], corners[k + 2]);
    const double dd = (p - cq).squaredNorm();
    if (dd < d2) {
      d2 = dd;
      q = cq;
    }
  }
  const double dist = std::sqrt(d2);
  if (grad && dist > 0.0) *grad = (p - q) / dist;
  return dist;
}

}  // namespace snake::geometry
