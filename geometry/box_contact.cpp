#include "geometry/box_contact.hpp"

#include <Eigen/Geometry>  // cross(): declared in Core, defined in Geometry
#include <algorithm>
#include <cmath>

#include "geometry/contact_frame.hpp"
#include "geometry/convex_min.hpp"

namespace snake::geometry {

BoxShape box_shape(const Obstacle& box) {
  BoxShape B;
  const double top = box.size.z();
  const double bottom = -kBoxBelowFloor;
  B.center = Vec3(box.center.x(), box.center.y(), 0.5 * (top + bottom));
  B.half = Vec3(0.5 * box.size.x(), 0.5 * box.size.y(), 0.5 * (top - bottom));
  B.cos_yaw = std::cos(box.yaw);
  B.sin_yaw = std::sin(box.yaw);
  return B;
}

double box_signed_distance(const BoxShape& B, const Vec3& x, Vec3* grad) {
  // To the box frame: x_B = Rz(-yaw) (x - c).
  const Vec3 r = x - B.center;
  const Vec3 xb(B.cos_yaw * r.x() + B.sin_yaw * r.y(), -B.sin_yaw * r.x() + B.cos_yaw * r.y(),
                r.z());
  const Vec3 q = xb.cwiseAbs() - B.half;
  const Vec3 qp = q.cwiseMax(0.0);
  const double out = qp.norm();
  double phi;
  Vec3 gb;  // gradient in the box frame
  if (out > 0.0) {
    phi = out;
    gb = qp / out;
  } else {
    int k = 0;  // nearest face: the largest (least negative) q_k; ties -> the lowest k
    for (int j = 1; j < 3; ++j)
      if (q(j) > q(k)) k = j;
    phi = q(k);
    gb = Vec3::Zero();
    gb(k) = 1.0;
  }
  if (grad) {
    for (int j = 0; j < 3; ++j)
      if (xb(j) < 0.0) gb(j) = -gb(j);
    *grad = Vec3(B.cos_yaw * gb.x() - B.sin_yaw * gb.y(), B.sin_yaw * gb.x() + B.cos_yaw * gb.y(),
                 gb.z());
  }
  return phi;
}

namespace {

// Golden-section minimisation of the convex phi(S_R + t (S_F - S_R)) over t in [0, 1]; returns t*.
double deepest_t(const LinkPose& P, const LinkShape& L, const BoxShape& B) {
  const Vec3 A = P.r_G - L.L_GS * P.e_z;
  const Vec3 D = 2.0 * L.L_GS * P.e_z;
  auto f = [&](double t) { return box_signed_distance(B, A + t * D, nullptr); };
  return minimize_convex_unit(f, kBoxIterations);
}

}  // namespace

ContactPoint sphere_contact(const LinkPose& P, const LinkShape& L, const Vec3& x, double phi,
                            const Vec3& n, int link_index, int target, double mu, int feature) {
  ContactPoint c;
  c.link = link_index;
  c.target = target;
  c.feature = feature;
  c.mu = mu;
  c.g = phi - L.L_SC;
  set_axis_point(P, x, c);
  set_contact_frame(x - L.L_SC * n, n, c);
  return c;
}

bool nearest_is_distinct(double t, double g, double g_rear, double g_front) {
  const bool at_end = t <= kFeatureEndTol || t >= 1.0 - kFeatureEndTol;
  return !at_end && g < std::min(g_rear, g_front) - kFeatureGapTol;
}

void append_link_features(const ContactPoint& nearest, bool keep_nearest, const ContactPoint& rear,
                          const ContactPoint& front, double margin,
                          std::vector<ContactPoint>& out) {
  if (keep_nearest && nearest.g <= margin) out.push_back(nearest);
  if (rear.g <= margin) out.push_back(rear);
  if (front.g <= margin) out.push_back(front);
}

void box_contacts(const LinkPose& P, const LinkShape& L, const BoxShape& B, int link_index,
                  int target, double mu, double margin, std::vector<ContactPoint>& out) {
  const double t = deepest_t(P, L, B);
  const Vec3 x = P.r_G + (2.0 * t - 1.0) * L.L_GS * P.e_z;
  Vec3 n;
  const double phi = box_signed_distance(B, x, &n);
  if (phi - L.L_SC > margin) return;  // the ends are at least as far
  const ContactPoint nearest = sphere_contact(P, L, x, phi, n, link_index, target, mu, 0);
  const Vec3 S_R = P.r_G - L.L_GS * P.e_z, S_F = P.r_G + L.L_GS * P.e_z;
  Vec3 n_R, n_F;
  const double phi_R = box_signed_distance(B, S_R, &n_R);
  const double phi_F = box_signed_distance(B, S_F, &n_F);
  append_link_features(nearest, nearest_is_distinct(t, nearest.g, phi_R - L.L_SC, phi_F - L.L_SC),
                       sphere_contact(P, L, S_R, phi_R, n_R, link_index, target, mu, 1),
                       sphere_contact(P, L, S_F, phi_F, n_F, link_index, target, mu, 2), margin,
                       out);
}

double box_gap(const LinkPose& P, const LinkShape& L, const BoxShape& B) {
  const double t = deepest_t(P, L, B);
  return box_signed_distance(B, P.r_G + (2.0 * t - 1.0) * L.L_GS * P.e_z, nullptr) - L.L_SC;
}

ContactPoint box_contact(const LinkPose& P, const LinkShape& L, const BoxShape& B, int link_index,
                         int target, double mu) {
  const double t = deepest_t(P, L, B);
  const Vec3 x = P.r_G + (2.0 * t - 1.0) * L.L_GS * P.e_z;  // deepest point of the axis
  Vec3 n;
  const double phi = box_signed_distance(B, x, &n);
  return sphere_contact(P, L, x, phi, n, link_index, target, mu, 0);
}

}  // namespace snake::geometry
