#include "geometry/terrain_contact.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "geometry/box_contact.hpp"
#include "geometry/contact_frame.hpp"

namespace snake::geometry {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

std::vector<std::uint8_t> flat_edges(const std::vector<Vec3>& vertices,
                                     const std::vector<Eigen::Vector3i>& triangles) {
  const int nt = static_cast<int>(triangles.size());
  std::vector<std::uint8_t> flags(triangles.size(), 0);
  struct Edge {
    int v0, v1, t, k;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * triangles.size());
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int v0 = triangles[t](k), v1 = triangles[t]((k + 1) % 3);
      edges.push_back(Edge{std::min(v0, v1), std::max(v0, v1), t, k});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& l, const Edge& r) {
    return l.v0 != r.v0 ? l.v0 < r.v0 : l.v1 != r.v1 ? l.v1 < r.v1 : l.t < r.t;
  });
  // The corner of triangle t opposite edge k, and t's unit normal (zero if degenerate).
  auto third = [&](const Edge& e) { return vertices[triangles[e.t]((e.k + 2) % 3)]; };
  auto normal = [&](int t) -> Vec3 {
    const Eigen::Vector3i& tri = triangles[t];
    const Vec3 n = (vertices[tri(1)] - vertices[tri(0)]).cross(vertices[tri(2)] - vertices[tri(0)]);
    const double len = n.norm();
    return len > 0.0 ? Vec3(n / len) : Vec3(Vec3::Zero());
  };
  for (std::size_t a = 0; a < edges.size();) {
    std::size_t b = a + 1;
    while (b < edges.size() && edges[b].v0 == edges[a].v0 && edges[b].v1 == edges[a].v1) ++b;
    if (b == a + 2) {  // an edge of exactly two triangles (more: a non-manifold edge, a feature)
      const Edge &e = edges[a], &f = edges[a + 1];
      const Vec3 n_e = normal(e.t), n_f = normal(f.t);
      const Vec3& p = vertices[e.v0];
      const Vec3 ce = third(e), cf = third(f);
      // Coplanar: each third corner lies in the other triangle's plane (to rounding).
      constexpr double kRel = 1e-12;
      if (n_e.squaredNorm() > 0.0 && n_f.squaredNorm() > 0.0 &&
          std::abs(n_e.dot(cf - p)) <= kRel * (cf - p).norm() &&
          std::abs(n_f.dot(ce - p)) <= kRel * (ce - p).norm()) {
        flags[e.t] |= static_cast<std::uint8_t>(1u << e.k);
        flags[f.t] |= static_cast<std::uint8_t>(1u << f.k);
      }
    }
    a = b;
  }
  return flags;
}

std::vector<TriangleBound> triangle_bounds(const std::vector<Vec3>& vertices,
                                           const std::vector<Eigen::Vector3i>& triangles) {
  std::vector<TriangleBound> bounds(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Vec3 &a = vertices[triangles[t](0)], &b = vertices[triangles[t](1)],
               &c = vertices[triangles[t](2)];
    TriangleBound& tb = bounds[t];
    tb.centre = (a + b + c) / 3.0;
    tb.rho = std::sqrt(std::max({(a - tb.centre).squaredNorm(), (b - tb.centre).squaredNorm(),
                                 (c - tb.centre).squaredNorm()}));
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    tb.normal = len > 0.0 ? Vec3(n / len) : Vec3(Vec3::Zero());
    tb.offset = tb.normal.dot(a);
  }
  return bounds;
}

namespace {

// The plane part of segment_triangle_bound: the smaller plane distance of the segment's ends
// when both lie on one side (0 otherwise).
double plane_bound(const Vec3& A, const Vec3& D, const TriangleBound& tb) {
  const double dA = tb.normal.dot(A) - tb.offset, dB = dA + tb.normal.dot(D);
  return dA > 0.0 && dB > 0.0 ? std::min(dA, dB) : dA < 0.0 && dB < 0.0 ? -std::max(dA, dB) : 0.0;
}

// The separation part of segment_triangle_bound (DD = D . D).
double separation_bound(const Vec3& A, const Vec3& D, double DD, const Vec3& a, const Vec3& b,
                        const Vec3& c, const Vec3& centre) {
  const double s = DD > 0.0 ? std::clamp((centre - A).dot(D) / DD, 0.0, 1.0) : 0.0;
  const Vec3 X = A + s * D;
  const Vec3 w = centre - X;
  const double len = w.norm();
  if (!(len > 0.0)) return 0.0;
  return std::min({w.dot(a - X), w.dot(b - X), w.dot(c - X)}) / len;
}

// The cull of terrain_contacts without a division or a square root: whether the separation
// part of segment_triangle_bound exceeds `cull` (> 0), and in far_edges the edges whose corners'
// smaller separation u . (v - X) does, a lower bound of the axis' distance to that edge
// (inv_DD = 1 / D . D, or 0 when D = 0). With u = w / |w|: w . (v - X) > cull |w| compared
// squared, both sides positive.
bool separated_beyond(const Vec3& A, const Vec3& D, double inv_DD, const Vec3& a, const Vec3& b,
                      const Vec3& c, const Vec3& centre, double cull, unsigned& far_edges) {
  const double s = std::clamp((centre - A).dot(D) * inv_DD, 0.0, 1.0);
  const Vec3 X = A + s * D;
  const Vec3 w = centre - X;
  const double lim = cull * cull * w.squaredNorm();
  const double sep[3] = {w.dot(a - X), w.dot(b - X), w.dot(c - X)};
  auto beyond = [lim](double x) { return x > 0.0 && x * x > lim; };
  far_edges = 0u;
  for (int e = 0; e < 3; ++e)
    if (beyond(std::min(sep[e], sep[(e + 1) % 3]))) far_edges |= 1u << e;
  return far_edges == 7u;
}

}  // namespace

double segment_triangle_bound(const Vec3& A, const Vec3& D, const Vec3& a, const Vec3& b,
                              const Vec3& c, const TriangleBound& tb) {
  return std::max(plane_bound(A, D, tb),
                  separation_bound(A, D, D.squaredNorm(), a, b, c, tb.centre));
}

void closest_segment_segment(const Vec3& P0, const Vec3& P1, const Vec3& Q0, const Vec3& Q1,
                             double& s, double& u) {
  const Vec3 d1 = P1 - P0, d2 = Q1 - Q0, r = P0 - Q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double eps = 1e-300;
  if (a <= eps && e <= eps) {
    s = u = 0.0;
    return;
  }
  if (a <= eps) {
    s = 0.0;
    u = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= eps) {
    u = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  u = (b * s + f) / e;
  if (u < 0.0) {
    u = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (u > 1.0) {
    u = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

namespace {

struct Feature {
  double d = INFINITY;  // distance of the axis point to the triangle [m]
  Vec3 x, q;            // axis point, triangle point (set where d < INFINITY)
};

// Whether the nearest point q of triangle abc to the sphere centre p is no feature of the surface:
// q is on the triangle's boundary (p is not over the face: p - q is not along the face normal)
// and every edge q lies on is flat (TriangleSurface::flat_edges). Then the coplanar neighbour
// across that edge is as near to p (it contains q) and gives the surface's contact there: its
// face's, or its own boundary's. Kept, the triangle's contact would be a look-ahead one with a
// tilted normal (the next cell of a flat heightfield: 11 deg, 1.4 mm away), a constraint the
// flat surface does not have, which brakes a sliding link and launches a fast one (issue 25).
bool on_flat_boundary_only(const Vec3& p, const Vec3& q, const Vec3* corners[3], unsigned flat) {
  if (flat == 0u) return false;
  const Vec3 e1 = *corners[1] - *corners[0], e2 = *corners[2] - *corners[0];
  const Vec3 n = e1.cross(e2);
  const Vec3 d = p - q;
  const double dn = d.norm() * n.norm();
  if (!(dn > 0.0) || std::abs(n.dot(d)) >= (1.0 - 1e-12) * dn) return false;  // over the face
  bool on_any = false;
  for (int k = 0; k < 3; ++k) {
    const Vec3& v0 = *corners[k];
    const Vec3 e = *corners[(k + 1) % 3] - v0;
    const double ee = e.squaredNorm();
    if (!(ee > 0.0)) continue;
    const double t = std::clamp((q - v0).dot(e) / ee, 0.0, 1.0);
    const double dist = (v0 + t * e - q).norm();
    if (dist > 1e-12 * std::sqrt(ee)) continue;  // q is not on edge k
    if (!(flat & (1u << k))) return false;       // on a feature edge (or its end): a feature
    on_any = true;
  }
  return on_any;
}

// Whether the end sphere centred at S is surely farther than `far` from the triangle of tb:
// its plane distance, or its distance to the bounding sphere, is.
bool sphere_beyond(const Vec3& S, const TriangleBound& tb, double far) {
  if (std::abs(tb.normal.dot(S) - tb.offset) > far) return true;
  const double r = far + tb.rho;
  return (S - tb.centre).squaredNorm() > r * r;
}

// The three features of the link axis [A, B] against triangle abc (d = INFINITY: none). With tb
// (the triangle's TriangleBound), an end sphere surely farther than reach + kFeatureGapTol is
// none without its exact distance: neither its contact (beyond the reach) nor the side test
// (which compares the side's distance, at most reach when it is a contact, with the spheres'
// less kFeatureGapTol) can tell it from INFINITY. The edges of `far_edges` (bit k: edge k
// surely farther than the reach) are left out of the side's minimum: if one of them were the
// nearest edge, the side would be beyond the reach, no contact, with or without it. `nearest`
// (if not null) gets the smallest distance computed (end spheres and edges, before the side's
// and the flat edges' rules; INFINITY for what was left out, all of it beyond the reach).
void triangle_features(const Vec3& A, const Vec3& B, const Vec3& a, const Vec3& b, const Vec3& c,
                       unsigned flat, unsigned far_edges, const TriangleBound* tb, double reach,
                       Feature f[3], double* nearest = nullptr) {
  const Vec3* corners[3] = {&a, &b, &c};
  const double far = reach + kFeatureGapTol + kTerrainCullTol;
  f[1].x = A;
  f[2].x = B;
  if (tb != nullptr && sphere_beyond(A, *tb, far)) {
    f[1].d = INFINITY;
  } else {
    f[1].q = closest_point_on_triangle(A, a, b, c);
    f[1].d = (A - f[1].q).norm();
  }
  if (tb != nullptr && sphere_beyond(B, *tb, far)) {
    f[2].d = INFINITY;
  } else {
    f[2].q = closest_point_on_triangle(B, a, b, c);
    f[2].d = (B - f[2].q).norm();
  }
  f[0].d = INFINITY;
  double best = INFINITY, best_dd = INFINITY, t_best = 0.0;
  Vec3 x_best = A, q_best = a;
  for (int k = 0; k < 3; ++k) {
    if ((flat | far_edges) & (1u << k)) continue;  // flat (no feature of the surface) or far
    const Vec3& e0 = *corners[k];
    const Vec3& e1 = *corners[(k + 1) % 3];
    double s, u;
    closest_segment_segment(A, B, e0, e1, s, u);
    const Vec3 x = A + s * (B - A), q = e0 + u * (e1 - e0);
    // d < best needs d^2 < best^2 (the rounded square root is monotone): the root only then.
    const double dd = (x - q).squaredNorm();
    if (!(dd < best_dd)) continue;
    const double d = std::sqrt(dd);
    if (d < best) {
      best = d;
      best_dd = dd;
      t_best = s;
      x_best = x;
      q_best = q;
    }
  }
  if (nearest != nullptr) *nearest = std::min({f[1].d, f[2].d, best});
  // A strict interior minimum of the axis' distance to the triangle (see the header); the axis
  // crossing the triangle (distance 0: penetration deeper than L_SC) gives none; nor does a side
  // beyond the reach (no contact).
  if (t_best > kFeatureEndTol && t_best < 1.0 - kFeatureEndTol && best > 1e-12 && best <= far &&
      best < std::min(f[1].d, f[2].d) - kFeatureGapTol) {
    // The edge point must be the triangle's nearest point to x (it is when best is the global
    // minimum of the segment-triangle distance, i.e. the axis does not cross the face).
    const Vec3 q = closest_point_on_triangle(x_best, a, b, c);
    if ((x_best - q).norm() >= best - 1e-12) {
      f[0].d = best;
      f[0].x = x_best;
      f[0].q = q_best;
    }
  }
  // An end sphere's look-ahead contact on a flat edge is none (after the side test, which
  // compares with the spheres' true distances).
  for (int j = 1; j <= 2; ++j)
    if (f[j].d < INFINITY && on_flat_boundary_only(f[j].x, f[j].q, corners, flat))
      f[j].d = INFINITY;
}

}  // namespace

int terrain_contacts(const LinkPose& P, const LinkShape& link, const TriangleSurface& S,
                     const int* tri_ids, int n_ids, int link_index, int target, double mu,
                     double margin, TerrainScratch& scratch, std::vector<ContactPoint>& out,
                     const Vec3* ground_normal) {
  const Vec3 A = P.r_G - link.L_GS * P.e_z, B = P.r_G + link.L_GS * P.e_z;
  // Every feature within the margin as a light candidate first (gap, normal, points); the merge
  // below keeps few of them, and only those become ContactPoints (force directions, frame).
  auto& cand = scratch.candidates;
  cand.clear();
  scratch.examined.clear();
  const Vec3 D = B - A;
  const double DD = D.squaredNorm(), inv_DD = DD > 0.0 ? 1.0 / DD : 0.0;
  const double reach = link.L_SC + margin, cull = reach + kTerrainCullTol;
  int n_near = 0;  // triangles with a feature within the margin
  for (int k = 0; k < n_ids; ++k) {
    const int t = tri_ids[k];
    const Eigen::Vector3i& tri = S.triangles[t];
    const Vec3 &a = S.vertices[tri(0)], &b = S.vertices[tri(1)], &cc = S.vertices[tri(2)];
    const TriangleBound* tb = S.bounds ? &S.bounds[t] : nullptr;
    // The cull: a triangle all of whose points are farther than L_SC + margin from the axis
    // gives no contact (segment_triangle_bound; the same result, much cheaper).
    unsigned far_edges = 0u;
    if (tb != nullptr) {
      if (plane_bound(A, D, *tb) > cull ||
          separated_beyond(A, D, inv_DD, a, b, cc, tb->centre, cull, far_edges))
        continue;
    }
    Feature f[3];
    double nearest;
    triangle_features(A, B, a, b, cc, S.flat_edges ? S.flat_edges[t] : 0u, far_edges, tb, reach, f,
                      &nearest);
    scratch.examined.push_back({nearest, t});
    const std::size_t n_before = cand.size();
    for (int j = 0; j < 3; ++j) {
      if (!(f[j].d - link.L_SC <= margin) || f[j].d <= 0.0) continue;
      TerrainScratch::Candidate c;
      c.g = f[j].d - link.L_SC;
      c.feature = j;
      c.element = t;
      c.x = f[j].x;
      c.normal = (f[j].x - f[j].q) / f[j].d;
      c.point = f[j].x - link.L_SC * c.normal;
      cand.push_back(c);
    }
    n_near += cand.size() > n_before ? 1 : 0;
  }
  const double cos_merge = std::cos(kTerrainNormalAngle);
  // The candidates by index (the candidates themselves stay put): those the ground's rule keeps.
  auto& order = scratch.order;
  order.clear();
  const int n_cand = static_cast<int>(cand.size());
  if (ground_normal != nullptr) {
    const Vec3& n_g = *ground_normal;
    const double g_ground[3] = {0.0, n_g.dot(A) - link.L_SC, n_g.dot(B) - link.L_SC};  // (13)
    for (int k = 0; k < n_cand; ++k) {
      const TerrainScratch::Candidate& c = cand[static_cast<std::size_t>(k)];
      if (!(c.feature != 0 && c.normal.dot(n_g) > cos_merge &&
            c.g >= g_ground[c.feature] - kFeatureGapTol))
        order.push_back(k);
    }
  } else {
    for (int k = 0; k < n_cand; ++k) order.push_back(k);
  }
  // All of the link's candidates (every feature) by gap, ties by feature and triangle
  // (deterministic); one is kept unless a kept one (of smaller gap) is about the same row.
  std::sort(order.begin(), order.end(), [&cand](int li, int ri) {
    const TerrainScratch::Candidate &l = cand[static_cast<std::size_t>(li)],
                                    &r = cand[static_cast<std::size_t>(ri)];
    if (l.g != r.g) return l.g < r.g;
    if (l.feature != r.feature) return l.feature < r.feature;
    return l.element < r.element;
  });
  const double merge_distance = kTerrainSideMergeDistance * link.L_GS;
  auto& kept = scratch.kept;
  kept.clear();
  for (const int ci : order) {
    const TerrainScratch::Candidate& c = cand[static_cast<std::size_t>(ci)];
    bool merged = false;
    for (std::size_t k = 0; k < kept.size() && !merged; ++k) {
      const TerrainScratch::Candidate& o = cand[static_cast<std::size_t>(kept[k])];
      if (o.normal.dot(c.normal) <= cos_merge) continue;
      // One end sphere's contacts all act at its centre: about the same normal is about the same
      // row. Side contacts act at their own points along the axis, so a side contact is the same
      // row as another contact only next to it: two apart (a link across two vertices of a bump,
      // a seesaw) differ in the moment, and merging them would let the link turn about the kept
      // one into the other.
      merged =
          (o.feature == c.feature && c.feature != 0) || (o.point - c.point).norm() < merge_distance;
    }
    if (!merged) kept.push_back(ci);
  }
  // Spheres first (feature 1, 2, 0), each by increasing gap.
  for (const int j : {1, 2, 0})
    for (const int ki : kept) {
      const TerrainScratch::Candidate& k = cand[static_cast<std::size_t>(ki)];
      if (k.feature != j) continue;
      ContactPoint c;
      c.link = link_index;
      c.target = target;
      c.feature = j;
      c.element = k.element;
      c.mu = mu;
      c.g = k.g;
      set_contact_frame(k.point, k.normal, c);
      c.axis_point = k.x;
      // The end spheres' centres; a side contact's axis point from the touching point (the axial
      // coordinate the skin's friction law acts at, engine/force_directions.cpp).
      c.axis_s = j == 1   ? -link.L_GS
                 : j == 2 ? link.L_GS
                          : P.e_z.dot(k.point + link.L_SC * k.normal - P.r_G);
      out.push_back(c);
    }
  return n_near;
}

double terrain_gap(const LinkPose& P, const LinkShape& link, const TriangleSurface& S,
                   const int* tri_ids, int n_ids) {
  const Vec3 A = P.r_G - link.L_GS * P.e_z, B = P.r_G + link.L_GS * P.e_z;
  double g = INFINITY;
  for (int k = 0; k < n_ids; ++k) {
    const Eigen::Vector3i& tri = S.triangles[tri_ids[k]];
    Feature f[3];
    triangle_features(A, B, S.vertices[tri(0)], S.vertices[tri(1)], S.vertices[tri(2)],
                      S.flat_edges ? S.flat_edges[tri_ids[k]] : 0u, 0u, nullptr, INFINITY, f);
    g = std::min({g, f[0].d, f[1].d, f[2].d});
  }
  return g - link.L_SC;
}

}  // namespace snake::geometry
