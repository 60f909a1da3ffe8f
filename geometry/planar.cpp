#include "geometry/planar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace snake::geometry {

double cross2(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

V2 rotate2(double yaw, const V2& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return V2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

double point_segment_distance(const V2& p, const V2& a, const V2& b) {
  const V2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

bool segments_intersect(const V2& a, const V2& b, const V2& c, const V2& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  return ((d1 > 0) != (d2 > 0) && d1 != 0 && d2 != 0) &&
         ((d3 > 0) != (d4 > 0) && d3 != 0 && d4 != 0);
}

double segment_segment_distance(const V2& a, const V2& b, const V2& c, const V2& d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

std::vector<V2> convex_hull(std::vector<V2> p) {
  std::sort(p.begin(), p.end(), [](const V2& a, const V2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  // Turn o -> a -> b: > 0 counter-clockwise.
  auto turn = [](const V2& o, const V2& a, const V2& b) { return cross2(a - o, b - o); };
  std::vector<V2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && turn(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

bool inside_convex(const V2& p, const std::vector<V2>& poly) {
  bool pos = false, neg = false;
  for (size_t k = 0; k < poly.size(); ++k) {
    const double c = cross2(poly[(k + 1) % poly.size()] - poly[k], p - poly[k]);
    pos = pos || c > 0;
    neg = neg || c < 0;
  }
  return !(pos && neg);
}

double segment_polygon_distance(const V2& a, const V2& b, const std::vector<V2>& poly) {
  double area2 = 0.0;
  for (size_t k = 0; k < poly.size(); ++k) area2 += cross2(poly[k], poly[(k + 1) % poly.size()]);
  if (std::abs(area2) > 1e-18 && (inside_convex(a, poly) || inside_convex(b, poly))) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < poly.size(); ++k)
    d = std::min(d, segment_segment_distance(a, b, poly[k], poly[(k + 1) % poly.size()]));
  return d;
}

double footprint_distance(const Obstacle& ob, const V2& a, const V2& b, double z_lo, double z_hi) {
  switch (ob.shape) {
    case Obstacle::Shape::Cylinder:
      return std::max(0.0, point_segment_distance(ob.center, a, b) - ob.radius);
    case Obstacle::Shape::Box: {
      const V2 h = 0.5 * ob.size.head<2>();
      std::vector<V2> poly;
      for (const V2& c :
           {V2(-h.x(), -h.y()), V2(h.x(), -h.y()), V2(h.x(), h.y()), V2(-h.x(), h.y())})
        poly.push_back(ob.center + rotate2(ob.yaw, c));
      return segment_polygon_distance(a, b, poly);
    }
    case Obstacle::Shape::Mesh: {
      double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
      for (const Eigen::Vector3d& v : ob.mesh_vertices) {
        zmin = std::min(zmin, v.z());
        zmax = std::max(zmax, v.z());
      }
      if (zmax < z_lo || zmin > z_hi) return std::numeric_limits<double>::infinity();
      double d = std::numeric_limits<double>::infinity();
      std::vector<V2> tri(3);
      for (const Eigen::Vector3i& t : ob.mesh_triangles) {
        for (int k = 0; k < 3; ++k)
          tri[static_cast<size_t>(k)] =
              ob.center + rotate2(ob.yaw, ob.mesh_vertices[static_cast<size_t>(t[k])].head<2>());
        d = std::min(d, segment_polygon_distance(a, b, tri));
        if (d == 0.0) break;
      }
      return d;
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace snake::geometry
