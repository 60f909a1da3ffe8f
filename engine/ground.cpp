#include "engine/ground.hpp"

#include <algorithm>
#include <cmath>

namespace snake {

double ground_gap(const Model& model, const LinkPose& P, int link, bool front) {
  const LinkBody& body = model.body(link);
  const double s = front ? body.L_GS : -body.L_GS;
  if (model.ground_slope == 0.0) return P.r_G.z() + s * P.e_z.z() - body.L_SC;  // (13)
  // The inclined plane through the origin: the sphere centre's distance along n, less L_SC.
  return model.ground_frame.col(2).dot(P.r_G + s * P.e_z) - body.L_SC;
}

namespace {

// The paper's ground z = 0 (the closed forms of the directions).
ContactPoint flat_contact(const Model& model, FrictionPoint fp, const LinkPose& P, int link,
                          bool front) {
  ContactPoint c;
  c.link = link;
  c.target = front ? kGroundFront : kGroundRear;
  const LinkBody& body = model.body(link);
  const double L_SC = body.L_SC;
  const double s = front ? body.L_GS : -body.L_GS;  // r_GiSQi = s e_z in B_i
  c.g = ground_gap(model, P, link, front);
  c.mu = model.mu_T;
  // The velocity of S is v_G - R r_GS~ omega_B, so a force direction v in I has the
  // rotational part (-R r_GS~)^T v = r_GS x (R^T v) = s (-(R^T v)_y, (R^T v)_x, 0)   (32), (35).
  const Mat3& R = P.R;
  auto lever = [&](int row) { return Vec3(-s * R(row, 1), s * R(row, 0), 0.0); };  // v = e_row
  c.w_N << Vec3::UnitZ(), lever(2);                                                // (32)
  Vec3 rot_x = lever(0), rot_y = lever(1);
  if (fp == FrictionPoint::ContactPoint) {
    // Touching point C = S - L_SC e_z^I: v_C = v_S + omega_I x (-L_SC e_z^I), omega_I = R omega_B,
    // which adds -L_SC R^T (e_z x v): -L_SC R^T e_y for v = e_x, +L_SC R^T e_x for v = e_y.
    rot_x -= L_SC * R.row(1).transpose();
    rot_y += L_SC * R.row(0).transpose();
  }
  c.w_T1 << Vec3::UnitX(), rot_x;  // (35)/(36), zeta = x
  c.w_T2 << Vec3::UnitY(), rot_y;  // zeta = y
  c.point = P.r_G + s * P.e_z - L_SC * Vec3::UnitZ();
  c.normal = Vec3::UnitZ();
  c.t1 = Vec3::UnitX();
  c.t2 = Vec3::UnitY();
  if (model.anisotropic) {
    // The tangent frame along and across the link's axis projected on the ground; the force
    // directions are linear in the tangent, so w_T(t) = t_x w_T1 + t_y w_T2.
    const double ax = P.e_z.x(), ay = P.e_z.y(), len = std::hypot(ax, ay);
    if (len > 1e-12) {
      const double cx = ax / len, cy = ay / len;  // along; across = e_z x along = (-cy, cx)
      const Vec6 w_x = c.w_T1, w_y = c.w_T2;
      c.w_T1 = cx * w_x + cy * w_y;
      c.w_T2 = -cy * w_x + cx * w_y;
      c.t1 = Vec3(cx, cy, 0.0);
      c.t2 = Vec3(-cy, cx, 0.0);
    }  // a vertical link: no axis in the plane, e_x and e_y (a measure-zero case)
    const double mu_back = model.scales ? model.mu_backward : model.mu_along;
    c.mu = std::max({model.mu_along, mu_back, model.mu_across});
    if (c.mu > 0.0) {
      c.friction_scale = Eigen::Vector2d(model.mu_along / c.mu, model.mu_across / c.mu);
      if (model.scales) c.friction_scale_backward = mu_back / c.mu;  // t1 points to the head
    }
  }
  return c;
}

}  // namespace

ContactPoint ground_contact(const Model& model, FrictionPoint fp, const LinkPose& P, int link,
                            bool front) {
  if (model.ground_slope == 0.0) return flat_contact(model, fp, P, link, front);
  // The inclined plane: (32), (35), (36) with e_z^I, e_x^I, e_y^I replaced by the plane's
  // normal n and tangents t1, t2 (ground_frame's columns).
  ContactPoint c;
  c.link = link;
  c.target = front ? kGroundFront : kGroundRear;
  const LinkBody& body = model.body(link);
  const double L_SC = body.L_SC;
  const double s = front ? body.L_GS : -body.L_GS;
  c.g = ground_gap(model, P, link, front);
  c.mu = model.mu_T;
  const Mat3& R = P.R;
  const Vec3 n = model.ground_frame.col(2), t1 = model.ground_frame.col(0),
             t2 = model.ground_frame.col(1);
  auto lever = [&](const Vec3& v) {
    const Vec3 b = R.transpose() * v;
    return Vec3(-s * b.y(), s * b.x(), 0.0);
  };
  c.w_N << n, lever(n);
  Vec3 rot_1 = lever(t1), rot_2 = lever(t2);
  if (fp == FrictionPoint::ContactPoint) {
    // C = S - L_SC n: v_C . v = v_S . v - L_SC omega_B . R^T (n x v).
    rot_1 -= L_SC * (R.transpose() * n.cross(t1));
    rot_2 -= L_SC * (R.transpose() * n.cross(t2));
  }
  c.w_T1 << t1, rot_1;
  c.w_T2 << t2, rot_2;
  c.point = P.r_G + s * P.e_z - L_SC * n;
  c.normal = n;
  c.t1 = t1;
  c.t2 = t2;
  return c;
}

}  // namespace snake
