#include "geometry/cylinder_contact.hpp"

#include <Eigen/Geometry>  // cross(): declared in Core, defined in Geometry
#include <cmath>

#include "geometry/contact_frame.hpp"

namespace snake::geometry {
namespace {

// What both cylinder_gap and cylinder_contact need: the branch and its quantities.
struct Branch {
  CylinderFeature feature = CylinderFeature::SphereRear;
  bool vertical = false;
  Vec3 n_ij = Vec3::UnitX();  // (5), valid when !vertical
  double s = 0.0;             // |e_z^I x e_z^B|
  double d_ij = 0.0;          // (6)
  double a = 0.0;             // (r_G - r_H) . m, m = n_ij x e_z^I: along the projected axis [m]
  double lambda = 0.0;        // axial coordinate of the foot of H on the link axis [m]
};

Branch classify(const LinkPose& P, const LinkShape& L, const VerticalCylinder& H) {
  Branch b;
  const Vec3 e = P.e_z;
  const Vec3 ez_I = Vec3::UnitZ();
  const Vec3 cross = ez_I.cross(e);  // e_z^I x e_z^B, horizontal
  b.s = cross.norm();
  const Vec3 r_GH(P.r_G.x() - H.r_H.x(), P.r_G.y() - H.r_H.y(), P.r_G.z());  // r_G - r_H
  if (b.s <= kVerticalTol) {
    b.vertical = true;
    // Both spheres project to the same point: take the lower one.
    b.feature = e.z() >= 0.0 ? CylinderFeature::SphereRear : CylinderFeature::SphereFront;
    return b;
  }
  b.n_ij = cross / b.s;               // (5)
  b.d_ij = r_GH.dot(b.n_ij);          // (6)
  const Vec3 m = b.n_ij.cross(ez_I);  // unit, = A_xy e_z^B / s
  b.a = r_GH.dot(m);
  // The foot of H on the projected axis is r_G,xy - a m = A_xy (r_G + lambda e_z^B).
  b.lambda = -b.a / b.s;
  if (std::abs(b.lambda) < L.L_GS)
    b.feature = CylinderFeature::Cylinder;
  else
    b.feature = b.lambda > 0.0 ? CylinderFeature::SphereFront : CylinderFeature::SphereRear;
  return b;
}

}  // namespace

double cylinder_gap(const LinkPose& P, const LinkShape& L, const VerticalCylinder& H) {
  const Branch b = classify(P, L, H);
  if (b.feature == CylinderFeature::Cylinder) return std::abs(b.d_ij) - (H.L_H + L.L_SC);  // (7)
  const double sgn = b.feature == CylinderFeature::SphereFront ? 1.0 : -1.0;
  const Vec3 S = P.r_G + sgn * L.L_GS * P.e_z;
  return std::hypot(S.x() - H.r_H.x(), S.y() - H.r_H.y()) - (H.L_H + L.L_SC);  // (8), (10)/(11)
}

ContactPoint cylinder_contact(const LinkPose& P, const LinkShape& L, const VerticalCylinder& H,
                              int link_index, int target, double mu, CylinderFeature* feature) {
  const Branch b = classify(P, L, H);
  if (feature) *feature = b.feature;
  ContactPoint c;
  c.link = link_index;
  c.target = target;
  c.mu = mu;
  Vec3 normal;  // unit, horizontal, obstacle -> link
  Vec3 p_axis;  // nearest point on the link's axis segment [m]
  if (b.feature == CylinderFeature::Cylinder) {
    // 1) Cylinder-cylinder contact.
    const double sign_d = b.d_ij >= 0.0 ? 1.0 : -1.0;  // sign(d_ij), sign(0) := +1
    c.g = std::abs(b.d_ij) - (H.L_H + L.L_SC);         // (7)
    // (21): c_ij^T = (r_G - r_H)^T / s (n_ij e_z^B^T A_xy / s - e_z^I~). Writing
    // r_G - r_H = d n + a m + z e_z^I (m = n x e_z^I) and using n = e_z^I x m, this is exactly
    // c_ij = (a / s) n_ij. The literal form cancels two terms of size |r_GH| / s, so we use the
    // simplified one (tests compare both). |a / s| < L_GS on this branch, so c_ij stays bounded.
    // c_ij = -lambda n_ij: w_N of (20) is built from the axis coordinate lambda and the normal
    // (engine/force_directions.cpp).
    normal = sign_d * b.n_ij;
    p_axis = P.r_G + b.lambda * P.e_z;  // nearest point of the link axis to the obstacle axis
    c.axis_s = b.lambda;
    c.normal_form = NormalForm::CylinderSide;
  } else {
    // 2) Cylinder-sphere contact.
    const double sgn = b.feature == CylinderFeature::SphereFront ? 1.0 : -1.0;
    const Vec3 r_GS_B(0.0, 0.0, sgn * L.L_GS);  // r_GS in B_i, (26)
    const Vec3 S = P.r_G + P.R * r_GS_B;
    const Vec3 r_HS(S.x() - H.r_H.x(), S.y() - H.r_H.y(), 0.0);  // (10)/(11): A_xy r_S - r_H
    const double rho = r_HS.norm();
    c.g = rho - (H.L_H + L.L_SC);  // (8)
    if (rho > 0.0)
      normal = r_HS / rho;
    else
      normal = b.vertical ? Vec3(Vec3::UnitX()) : b.n_ij;  // r_HS = 0: a fixed choice
    // (25): w_H^T = r_HS^T / |r_HS| [A_xy, -A_xy R r_GS~], at the sphere centre r_GS = s e_z^B
    // (engine/force_directions.cpp).
    p_axis = S;
    c.axis_s = r_GS_B.z();
    c.normal_form = NormalForm::EndSphere;
  }
  c.axis_point = p_axis;
  set_contact_frame(p_axis - L.L_SC * normal, normal, c);
  return c;
}

}  // namespace snake::geometry
