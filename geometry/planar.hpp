// Geometry in the ground plane (x, y): distances between points, segments and convex polygons,
// and how close a segment comes to an obstacle's footprint. Used where a scene is checked or
// generated before any contact exists (a snake starting inside an obstacle, the spacing of an
// obstacle field); the contacts themselves are three-dimensional (cylinder_contact, box_contact).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/shapes.hpp"

namespace snake::geometry {

using V2 = Eigen::Vector2d;

/// The z component of the cross product of two plane vectors.
double cross2(const V2& a, const V2& b);
/// The plane vector v turned by yaw [rad] about e_z.
V2 rotate2(double yaw, const V2& v);
/// Distance from point p to the segment ab (a point when a = b).
double point_segment_distance(const V2& p, const V2& a, const V2& b);
/// Whether the segments ab and cd cross at a point inside both (touching does not count).
bool segments_intersect(const V2& a, const V2& b, const V2& c, const V2& d);
/// Distance between the segments ab and cd (0 when they cross).
double segment_segment_distance(const V2& a, const V2& b, const V2& c, const V2& d);
/// The convex hull of the points, counter-clockwise, without repeating the first point (Andrew's
/// monotone chain); fewer than three distinct points are returned as they are, sorted.
std::vector<V2> convex_hull(std::vector<V2> points);
/// Whether p is inside (or on) the convex polygon `poly`, of either orientation, area non-zero.
bool inside_convex(const V2& p, const std::vector<V2>& poly);
/// Distance from the segment ab to the filled convex polygon `poly` (0 when they overlap).
double segment_polygon_distance(const V2& a, const V2& b, const std::vector<V2>& poly);

/// Distance in the ground plane from the segment ab to obstacle `ob`'s footprint, or +inf when
/// the obstacle cannot touch a body lying in the height band [z_lo, z_hi]. Cylinders are
/// infinitely tall (paper, section II-A) and boxes are vertical prisms of unlimited height
/// (conservative). Meshes: the exact footprint of their triangles, +inf when the mesh's z range
/// misses the band.
double footprint_distance(const Obstacle& ob, const V2& a, const V2& b, double z_lo, double z_hi);

}  // namespace snake::geometry
