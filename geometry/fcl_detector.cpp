// The only translation unit that includes FCL.
#include "geometry/fcl_detector.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/math/bv/AABB.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "geometry/analytic_obstacle.hpp"
#include "geometry/box_contact.hpp"
#include "geometry/contact_frame.hpp"
#include "geometry/convex_mesh_distance.hpp"
#include "geometry/convex_min.hpp"
#include "geometry/cylinder_contact.hpp"
#include "geometry/terrain_contact.hpp"

namespace snake::geometry {
namespace {

constexpr double kCylinderHalfHeight = 50.0;  // obstacle cylinders span z in [-50, 50] m
// The obstacle candidate cache's slack [m] (the obstacles near a link, FclDetector::Impl): a link
// moving at 0.1 m/s keeps its list for ~200 steps of 1 ms, and the lists stay short.
constexpr double kSlack = 0.02;
// The terrain list's slack [m] (TriangleCache): a link resting on terrain touches it along its
// length, so every cm of slack adds a strip of triangles beside it to every call's cull
// (measured: docs/measurements.md).
constexpr double kTerrainSlack = 0.005;

// A CollisionObject whose world AABB we set ourselves (FCL's own is a loose cube when rotated).
class Object : public fcl::CollisionObjectd {
 public:
  using fcl::CollisionObjectd::CollisionObjectd;
  void set_aabb(const Vec3& lo, const Vec3& hi) { aabb = fcl::AABBd(lo, hi); }
};

// A box FCL's tree can take: finite, and small enough that sums and squares of its
// coordinates stay finite.
bool finite_box(const Vec3& lo, const Vec3& hi) {
  constexpr double kMax = 1e150;
  return (lo.array().abs() <= kMax).all() && (hi.array().abs() <= kMax).all();
}

// fcl::AABB::overlap, inline (it is out of line in libfcl, and the caches' filters call it for
// every cached candidate): the same comparisons, so the same answer.
bool overlap(const fcl::AABBd& a, const fcl::AABBd& b) {
  return !((a.min_.array() > b.max_.array()).any() || (a.max_.array() < b.min_.array()).any());
}

// Parameter t in [0, 1] of the point A + t (B - A) of segment [A, B] closest to p.
double segment_parameter(const Vec3& A, const Vec3& B, const Vec3& p) {
  const Vec3 D = B - A;
  const double dd = D.squaredNorm();
  return dd > 0.0 ? std::clamp((p - A).dot(D) / dd, 0.0, 1.0) : 0.0;
}

}  // namespace

struct FclDetector::Impl {
  struct Entry {
    Obstacle::Shape shape;
    AnalyticObstacle analytic;  // cylinders and boxes: the shared narrow phase
    double mu = 0.0;
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    std::vector<Eigen::Vector4d> planes;  // mesh face planes in I: (n, d), n.x - d <= 0 inside
    std::vector<Vec3> corners;            // mesh triangles in I, 3 corners each
  };
  // A terrain piece: its triangles (in I) in an fcl::BVHModel<AABB>, whose tree the link's
  // inflated AABB descends to find the triangles near it.
  struct TerrainEntry {
    std::shared_ptr<fcl::BVHModel<fcl::AABBd>> bvh;
    std::vector<Vec3> vertices;  // copies: the ContactWorld's views may not last
    std::vector<Eigen::Vector3i> triangles;
    std::vector<std::uint8_t> flat;     // flat_edges of the triangles
    std::vector<TriangleBound> bounds;  // the narrow phase's cull (triangle_bounds)
    TriangleSurface surface;
    double mu = 0.0;
  };
  // The triangles of one piece that may come within `reach` of one link's axis [A0, B0]: the
  // BVH's triangles whose box meets the axis' box grown by reach, less those whose
  // segment_triangle_bound b0 at [A0, B0] is beyond reach, by increasing b0. A triangle within
  // L_SC + margin of a later axis [A, B] whose ends moved at most `move` from A0, B0 is within
  // L_SC + margin + move of [A0, B0] (no point of the axis moved farther than its ends), so its
  // b0 is at most that: while L_SC + margin + move <= reach, the list's entries up to
  // b0 <= L_SC + margin + move hold every triangle that can give a contact, and
  // terrain_contacts' own cull at [A, B] leaves exactly those (the contacts do not depend on
  // which farther triangles it is given, nor on their order).
  struct TriangleCache {
    Vec3 A0 = Vec3::Zero(), B0 = Vec3::Zero();
    double reach = -1.0;  // < 0: empty
    struct Near {
      double b0;  // segment_triangle_bound at [A0, B0] [m]
      int t;
    };
    std::vector<Near> near;      // by increasing b0 (ties by t)
    std::vector<int> triangles;  // near's triangles, in its order
  };
  std::vector<TriangleCache> triangle_cache;  // link-major: [i * terrain.size() + k]
  // A link's last call on one piece that went through its TriangleCache: its axis [A1, B1], the
  // reach L_SC + margin of its cull, and the triangles terrain_contacts did not cull there, each
  // with the smallest distance of its features (TerrainScratch::examined). Every other triangle
  // was farther than the reach from [A1, B1]. A feature's distance moves no more than the axis'
  // ends, so a later call at [A, B], margin m, whose ends moved at most `move` from A1, B1 with
  // L_SC + m + move <= reach (the step end's re-check at margin 0, half a step on) can only get
  // contacts from the recorded triangles whose distance, less `move`, is within L_SC + m: often
  // none of them, where the TriangleCache would give the features of every triangle near the
  // link again (issue 29: the re-check was 21 % of a rubble step).
  struct LastCall {
    Vec3 A1 = Vec3::Zero(), B1 = Vec3::Zero();
    double reach = -INFINITY;  // none yet
    std::vector<TerrainScratch::Examined> examined;
  };
  std::vector<LastCall> last_call;  // as triangle_cache
  std::vector<int> recorded;        // the recorded triangles a call examines
  Options opt;
  std::vector<LinkShape> links;  // one per link
  const LinkShape& shape(int i) const { return links[static_cast<std::size_t>(i)]; }
  std::vector<TerrainEntry> terrain;
  std::vector<std::unique_ptr<Object>> terrain_objects;
  fcl::DynamicAABBTreeCollisionManagerd terrain_manager;  // 3D AABBs, static, built once
  std::vector<int> terrain_candidates;                    // piece indices of the current link
  std::vector<int> stack;                                 // BVH descent
  TerrainScratch scratch;
  int last_triangles = 0;
  bool has_ground = false;  // ContactWorld::has_ground: the plane's rows are not repeated
  Vec3 ground_normal = Vec3::UnitZ();  // the plane's unit normal
  std::vector<Entry> obstacles;
  std::vector<std::unique_ptr<Object>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::vector<std::shared_ptr<fcl::Capsuled>> capsules;  // one per link
  std::unique_ptr<Object> query;                         // the link being tested
  std::vector<int> candidates;                           // obstacle indices of the current link
  // The obstacles near each link, for a 2D box larger than its query box by kSlack: while a
  // later query box lies inside it, the candidates are those of the list whose AABB meets it,
  // the test FCL's tree makes at its leaves, so the same obstacles in the same order.
  struct CandidateCache {
    fcl::AABBd box;
    bool valid = false;
    std::vector<int> obstacles;  // increasing
  };
  std::vector<CandidateCache> candidate_cache;  // one per link
  int last_candidates = 0;
  long fallbacks = 0;

  static bool collect(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto* self = static_cast<Impl*>(data);
    fcl::CollisionObjectd* obs = o1->getUserData() ? o1 : o2;
    const auto j = reinterpret_cast<std::intptr_t>(obs->getUserData()) - 1;
    self->candidates.push_back(static_cast<int>(j));
    return false;  // keep going
  }

  static bool collect_terrain(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto* self = static_cast<Impl*>(data);
    fcl::CollisionObjectd* obs = o1->getUserData() ? o1 : o2;
    self->terrain_candidates.push_back(
        static_cast<int>(reinterpret_cast<std::intptr_t>(obs->getUserData()) - 1));
    return false;
  }
  // The link's contacts with terrain piece k: the cached triangles near it (TriangleCache).
  void terrain_narrow(const LinkPose& P, int i, int k, double margin,
                      std::vector<ContactPoint>& out);
  void terrain_link(const LinkPose& P, int i, double margin, const int* pieces, int n_pieces,
                    std::vector<ContactPoint>& out);
  void mesh_contact(const LinkPose& P, int i, int j, double margin, std::vector<ContactPoint>& out);
  // The narrow phase of link i against obstacle j.
  void narrow(const LinkPose& P, int i, int j, double margin, std::vector<ContactPoint>& out);
  static double mesh_signed_distance(const Entry& e, const Vec3& p, Vec3* grad) {
    return convex_mesh_signed_distance(e.planes, e.corners, p, grad);
  }
};

FclDetector::FclDetector(const ContactWorld& world) : FclDetector(world, Options{}) {}

FclDetector::FclDetector(const ContactWorld& world, const Options& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.opt = options;
  m.links = world.links;
  m.has_ground = world.has_ground;
  m.ground_normal = world.ground_normal;
  const std::size_t nu = world.obstacles.size();
  m.obstacles.resize(nu);
  m.objects.reserve(nu);
  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(nu);
  for (std::size_t j = 0; j < nu; ++j) {
    const Obstacle& o = world.obstacles[j];
    Impl::Entry& e = m.obstacles[j];
    e.shape = o.shape;
    e.mu = o.friction;
    Vec3 lo, hi;
    if (is_analytic(o)) e.analytic = make_analytic(o);
    switch (o.shape) {
      case Obstacle::Shape::Cylinder: {
        e.geometry = std::make_shared<fcl::Cylinderd>(o.radius, 2.0 * kCylinderHalfHeight);
        e.tf.translation() = Vec3(o.center.x(), o.center.y(), 0.0);
        lo = Vec3(o.center.x() - o.radius, o.center.y() - o.radius, -kCylinderHalfHeight);
        hi = Vec3(o.center.x() + o.radius, o.center.y() + o.radius, kCylinderHalfHeight);
        break;
      }
      case Obstacle::Shape::Box: {
        const BoxShape& box = e.analytic.box;
        e.geometry = std::make_shared<fcl::Boxd>(2.0 * box.half);
        e.tf.linear() = Eigen::AngleAxisd(o.yaw, Vec3::UnitZ()).toRotationMatrix();
        e.tf.translation() = box.center;
        const double ex =
            std::abs(box.cos_yaw) * box.half.x() + std::abs(box.sin_yaw) * box.half.y();
        const double ey =
            std::abs(box.sin_yaw) * box.half.x() + std::abs(box.cos_yaw) * box.half.y();
        lo = box.center - Vec3(ex, ey, box.half.z());
        hi = box.center + Vec3(ex, ey, box.half.z());
        break;
      }
      case Obstacle::Shape::Mesh: {
        if (o.mesh_vertices.size() < 4 || o.mesh_triangles.empty())
          throw std::invalid_argument("FclDetector: mesh obstacle " + std::to_string(j + 1) +
                                      " has no vertices/triangles (" + o.mesh + ")");
        auto verts = std::make_shared<std::vector<fcl::Vector3d>>(o.mesh_vertices.begin(),
                                                                  o.mesh_vertices.end());
        auto faces = std::make_shared<std::vector<int>>();
        faces->reserve(4 * o.mesh_triangles.size());
        for (const Eigen::Vector3i& t : o.mesh_triangles) {
          for (int k = 0; k < 3; ++k)
            if (t(k) < 0 || t(k) >= static_cast<int>(verts->size()))
              throw std::invalid_argument("FclDetector: mesh obstacle " + std::to_string(j + 1) +
                                          " has a triangle index out of range");
          faces->insert(faces->end(), {3, t(0), t(1), t(2)});
        }
        e.geometry =
            std::make_shared<fcl::Convexd>(verts, static_cast<int>(o.mesh_triangles.size()), faces);
        e.tf.linear() = Eigen::AngleAxisd(o.yaw, Vec3::UnitZ()).toRotationMatrix();
        e.tf.translation() = Vec3(o.center.x(), o.center.y(), 0.0);
        for (const Eigen::Vector3i& t : o.mesh_triangles) {
          const Vec3 a = e.tf * o.mesh_vertices[t(0)], b = e.tf * o.mesh_vertices[t(1)],
                     c = e.tf * o.mesh_vertices[t(2)];
          const Vec3 nf = (b - a).cross(c - a);
          if (nf.norm() <= 1e-14) continue;  // degenerate triangle
          const Vec3 u = nf.normalized();
          e.planes.emplace_back(u.x(), u.y(), u.z(), u.dot(a));
          e.corners.insert(e.corners.end(), {a, b, c});
        }
        lo = Vec3::Constant(INFINITY);
        hi = Vec3::Constant(-INFINITY);
        for (const Vec3& v : o.mesh_vertices) {
          const Vec3 w = e.tf * v;
          lo = lo.cwiseMin(w);
          hi = hi.cwiseMax(w);
        }
        break;
      }
    }
    e.geometry->computeLocalAABB();
    auto obj = std::make_unique<Object>(e.geometry, e.tf);
    // 2D broad phase: every AABB is flattened to z = 0 (see the header): with the tall cylinders'
    // z extent the top-down tree splits along z, where all obstacles are alike, and degenerates
    // to a list (measured: cost linear in the number of obstacles).
    lo.z() = hi.z() = 0.0;
    obj->set_aabb(lo, hi);
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(j + 1)));
    // FCL's tree arithmetic on non-finite (or overflowing, beyond ~1e150) boxes crashes: such
    // an obstacle can touch nothing and stays out of the tree (the scene validator bounds
    // coordinates to 1e6 m; this guards direct users of the detector).
    if (finite_box(lo, hi)) raw.push_back(obj.get());
    m.objects.push_back(std::move(obj));
  }
  if (!raw.empty()) m.manager.registerObjects(raw);
  m.manager.setup();
  // Terrain: one BVHModel per piece, registered once in its own manager (3D AABBs).
  std::vector<fcl::CollisionObjectd*> raw_terrain;
  m.terrain.resize(world.terrain.size());
  for (std::size_t k = 0; k < world.terrain.size(); ++k) {
    const TerrainPiece& piece = world.terrain[k];
    Impl::TerrainEntry& e = m.terrain[k];
    e.mu = piece.friction;
    e.vertices = piece.vertices;
    e.triangles = piece.triangles;
    e.surface.vertices = e.vertices.data();
    e.surface.triangles = e.triangles.data();
    e.surface.n_triangles = static_cast<int>(e.triangles.size());
    if (piece.triangles.empty()) continue;
    std::vector<fcl::Vector3d> pts(piece.vertices.begin(), piece.vertices.end());
    std::vector<fcl::Triangle> tris;
    tris.reserve(piece.triangles.size());
    for (const Eigen::Vector3i& t : piece.triangles) {
      for (int c = 0; c < 3; ++c)
        if (t(c) < 0 || t(c) >= static_cast<int>(pts.size()))
          throw std::invalid_argument("FclDetector: terrain piece " + std::to_string(k + 1) +
                                      " has a triangle index out of range");
      tris.emplace_back(t(0), t(1), t(2));
    }
    e.flat = flat_edges(e.vertices, e.triangles);
    e.surface.flat_edges = e.flat.data();
    e.bounds = triangle_bounds(e.vertices, e.triangles);
    e.surface.bounds = e.bounds.data();
    e.bvh = std::make_shared<fcl::BVHModel<fcl::AABBd>>();
    e.bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(pts.size()));
    e.bvh->addSubModel(pts, tris);
    e.bvh->endModel();
    e.bvh->computeLocalAABB();
    auto obj = std::make_unique<Object>(e.bvh, fcl::Transform3d::Identity());
    obj->computeAABB();
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(k + 1)));
    raw_terrain.push_back(obj.get());
    m.terrain_objects.push_back(std::move(obj));
  }
  if (!raw_terrain.empty()) m.terrain_manager.registerObjects(raw_terrain);
  m.terrain_manager.setup();
  m.triangle_cache.resize(m.links.size() * m.terrain.size());
  m.last_call.resize(m.triangle_cache.size());
  for (Impl::LastCall& c : m.last_call) c.examined.reserve(256);
  m.recorded.reserve(256);
  m.scratch.examined.reserve(256);
  for (std::size_t c = 0; c < m.triangle_cache.size(); ++c) {
    const std::size_t n =
        std::min<std::size_t>(1024, m.terrain[c % m.terrain.size()].triangles.size());
    m.triangle_cache[c].near.reserve(n);
    m.triangle_cache[c].triangles.reserve(n);
  }
  m.terrain_candidates.reserve(world.terrain.size());
  m.stack.reserve(128);
  m.scratch.candidates.reserve(1024);
  m.scratch.kept.reserve(64);
  m.scratch.order.reserve(1024);
  for (const LinkShape& l : m.links) {
    m.capsules.push_back(std::make_shared<fcl::Capsuled>(l.L_SC, 2.0 * l.L_GS));
    m.capsules.back()->computeLocalAABB();
  }
  // The query object's geometry is never used (its AABB is set by hand each call).
  m.query = std::make_unique<Object>(
      m.capsules.empty() ? std::make_shared<fcl::Capsuled>(LinkShape{}.L_SC, 2.0 * LinkShape{}.L_GS)
                         : m.capsules.front());
  m.candidates.reserve(nu);
  // Sized once, so that no step allocates (tests/engine_alloc_test.cpp): every obstacle may be
  // a link's candidate; a terrain list (up to 1024 triangles reserved) grows only in a step that
  // needs more.
  m.candidate_cache.resize(m.links.size());
  for (Impl::CandidateCache& c : m.candidate_cache) c.obstacles.reserve(nu);
}

FclDetector::~FclDetector() = default;

int FclDetector::last_candidate_count() const { return impl_->last_candidates; }
int FclDetector::last_terrain_triangle_count() const { return impl_->last_triangles; }

void FclDetector::Impl::terrain_narrow(const LinkPose& P, int i, int k, double margin,
                                       std::vector<ContactPoint>& out) {
  const TerrainEntry& e = terrain[k];
  if (!e.bvh) return;
  const LinkShape& link = shape(i);
  const Vec3 A = P.r_G - link.L_GS * P.e_z, B = P.r_G + link.L_GS * P.e_z;
  const double need = link.L_SC + std::max(margin, 0.0);
  const std::size_t slot =
      static_cast<std::size_t>(i) * terrain.size() + static_cast<std::size_t>(k);
  LastCall& last = last_call[slot];
  {
    const double move = std::max((A - last.A1).norm(), (B - last.B1).norm());
    // closest_segment_segment's nearest points of nearly parallel segments (sin < 1e-7) may be
    // off by up to 1e-7 of the axis' length: so much more slack for the recorded distances.
    const double slack = kTerrainCullTol + 1e-7 * (B - A).norm();
    const double reach = link.L_SC + margin;
    if (reach + move + slack <= last.reach) {
      recorded.clear();
      for (const TerrainScratch::Examined& x : last.examined)
        if (std::min(x.nearest, last.reach) - move <= reach + slack) recorded.push_back(x.t);
      last_triangles += terrain_contacts(
          P, link, e.surface, recorded.data(), static_cast<int>(recorded.size()), i,
          terrain_target(k), e.mu, margin, scratch, out, has_ground ? &ground_normal : nullptr);
      return;
    }
  }
  TriangleCache& cache = triangle_cache[slot];
  const double move = std::max((A - cache.A0).norm(), (B - cache.B0).norm());
  if (!(need + move <= cache.reach)) {
    // Refill at this axis, with kTerrainSlack to spare: the BVH's triangles near the axis' grown
    // box, less those the cull puts beyond the reach, by their bound.
    cache.A0 = A;
    cache.B0 = B;
    cache.reach = need + kTerrainSlack;
    const Vec3 grow = Vec3::Constant(cache.reach + kTerrainCullTol);
    const fcl::AABBd box(A.cwiseMin(B) - grow, A.cwiseMax(B) + grow);
    const Vec3 D = B - A;
    cache.near.clear();
    stack.clear();
    stack.push_back(0);
    while (!stack.empty()) {
      const int id = stack.back();
      stack.pop_back();
      const fcl::BVNode<fcl::AABBd>& node = e.bvh->getBV(id);
      if (!overlap(node.bv, box)) continue;
      if (node.isLeaf()) {
        const int t = node.primitiveId();
        const Eigen::Vector3i& tri = e.triangles[static_cast<std::size_t>(t)];
        const double b0 =
            segment_triangle_bound(A, D, e.vertices[tri(0)], e.vertices[tri(1)], e.vertices[tri(2)],
                                   e.bounds[static_cast<std::size_t>(t)]);
        if (b0 <= cache.reach + kTerrainCullTol) cache.near.push_back({b0, t});
      } else {
        stack.push_back(node.rightChild());
        stack.push_back(node.leftChild());
      }
    }
    std::sort(cache.near.begin(), cache.near.end(),
              [](const TriangleCache::Near& l, const TriangleCache::Near& r) {
                return l.b0 != r.b0 ? l.b0 < r.b0 : l.t < r.t;
              });
    cache.triangles.clear();
    for (const TriangleCache::Near& n : cache.near) cache.triangles.push_back(n.t);
  }
  // The entries that may be within L_SC + margin now (see TriangleCache).
  const double within = need + move + kTerrainCullTol;
  int n_near = 0;
  const int n_list = static_cast<int>(cache.near.size());
  while (n_near < n_list && cache.near[static_cast<std::size_t>(n_near)].b0 <= within) ++n_near;
  last_triangles +=
      terrain_contacts(P, link, e.surface, cache.triangles.data(), n_near, i, terrain_target(k),
                       e.mu, margin, scratch, out, has_ground ? &ground_normal : nullptr);
  last.A1 = A;
  last.B1 = B;
  last.reach = link.L_SC + margin;
  last.examined.assign(scratch.examined.begin(), scratch.examined.end());
}

void FclDetector::Impl::terrain_link(const LinkPose& P, int i, double margin, const int* pieces,
                                     int n_pieces, std::vector<ContactPoint>& out) {
  const LinkShape& link = shape(i);
  const double r = link.L_SC + std::max(margin, 0.0);
  const Vec3 A = P.r_G - link.L_GS * P.e_z, B = P.r_G + link.L_GS * P.e_z;
  const Vec3 lo = A.cwiseMin(B) - Vec3::Constant(r), hi = A.cwiseMax(B) + Vec3::Constant(r);
  if (pieces) {
    for (int k = 0; k < n_pieces; ++k) terrain_narrow(P, i, pieces[k], margin, out);
    return;
  }
  query->setTransform(P.R, P.r_G);
  query->set_aabb(lo, hi);
  terrain_candidates.clear();
  terrain_manager.collide(query.get(), this, &Impl::collect_terrain);
  std::sort(terrain_candidates.begin(), terrain_candidates.end());
  for (const int k : terrain_candidates) terrain_narrow(P, i, k, margin, out);
}
long FclDetector::fallback_count() const { return impl_->fallbacks; }

void FclDetector::Impl::mesh_contact(const LinkPose& P, int i, int j, double margin,
                                     std::vector<ContactPoint>& out) {
  const Entry& e = obstacles[j];
  const LinkShape& link = shape(i);
  const fcl::Capsuled* capsule = capsules[static_cast<std::size_t>(i)].get();
  fcl::Transform3d tf_link = fcl::Transform3d::Identity();
  tf_link.linear() = P.R;
  tf_link.translation() = P.r_G;
  const Vec3 A = P.r_G - link.L_GS * P.e_z, B = P.r_G + link.L_GS * P.e_z;

  fcl::DistanceRequestd req(true, false, 0.0, 0.0, opt.gjk_tolerance, fcl::GST_LIBCCD);
  fcl::DistanceResultd res;
  fcl::distance(capsule, tf_link, e.geometry.get(), e.tf, req, res);
  double g = res.min_distance;
  if (g > margin) return;  // GJK distance: accurate to 1e-6 m (fcl_detector.hpp)

  Vec3 p_obs = res.nearest_points[1];
  double t = segment_parameter(A, B, p_obs);
  Vec3 x = A + t * (B - A);
  Vec3 dx = x - p_obs;
  double len = dx.norm();
  Vec3 n;
  // Unsigned result trusted when well apart and self-consistent: |x - p_obs| - L_SC = g.
  const bool ok = g > opt.touch_tolerance && std::abs(len - link.L_SC - g) <= 1e-6 + 1e-3 * g;
  if (ok) {
    n = dx / len;
  } else {
    // FCL's libccd signed distance (EPA) aborts on an assert for some Convex penetrations, so the
    // fallback is geometric: the exact signed distance sd of a point to the convex mesh is
    // convex, so g = min over the link axis of sd - L_SC (golden section, as for boxes).
    ++fallbacks;
    auto phi = [&](const Vec3& p, Vec3* grad) { return mesh_signed_distance(e, p, grad); };
    const Vec3 D = B - A;
    auto f = [&](double s) { return phi(A + s * D, nullptr); };
    t = minimize_convex_unit(f, kBoxIterations);
    x = A + t * D;
    g = phi(x, &n) - link.L_SC;
    if (g > margin) return;
  }
  ContactPoint c;
  c.link = i;
  c.target = j;
  c.mu = e.mu;
  c.g = g;
  set_axis_point(P, x, c);
  set_contact_frame(x - link.L_SC * n, n, c);
  // The end spheres (features 1, 2), exact: sphere-to-convex distance = sd(centre) - L_SC.
  // Feature 0 is told from them with exact gaps: GJK's g is accurate to 1e-6 m only
  // (fcl_detector.hpp), so when it was trusted the comparison uses sd(x) - L_SC at its axis point x
  // instead.
  Vec3 n_R, n_F;
  const double sd_R = mesh_signed_distance(e, A, &n_R), sd_F = mesh_signed_distance(e, B, &n_F);
  const double g_x = ok ? mesh_signed_distance(e, x, nullptr) - link.L_SC : g;
  append_link_features(c, nearest_is_distinct(t, g_x, sd_R - link.L_SC, sd_F - link.L_SC),
                       sphere_contact(P, link, A, sd_R, n_R, i, j, e.mu, 1),
                       sphere_contact(P, link, B, sd_F, n_F, i, j, e.mu, 2), margin, out);
}

void FclDetector::detect(const LinkPose* poses, double margin, double terrain_margin,
                         std::vector<ContactPoint>& out) {
  Impl& m = *impl_;
  m.last_candidates = 0;
  m.last_triangles = 0;
  const int n = static_cast<int>(m.links.size());
  assert(poses != nullptr || n == 0);
  for (int i = 0; i < n; ++i) {
    const LinkShape& link = m.shape(i);
    const double r = link.L_SC + std::max(margin, 0.0);
    const LinkPose& P = poses[i];
    const Vec3 A = P.r_G - link.L_GS * P.e_z, B = P.r_G + link.L_GS * P.e_z;
    Vec3 lo = A.cwiseMin(B) - Vec3::Constant(r), hi = A.cwiseMax(B) + Vec3::Constant(r);
    lo.z() = hi.z() = 0.0;              // 2D broad phase
    if (!finite_box(lo, hi)) continue;  // a non-finite pose: nothing to ask FCL (see above)
    const fcl::AABBd box(lo, hi);
    Impl::CandidateCache& cache = m.candidate_cache[static_cast<std::size_t>(i)];
    if (!cache.valid || !cache.box.contain(box)) {
      const Vec3 slack(kSlack, kSlack, 0.0);
      m.query->setTransform(P.R, P.r_G);  // only the tree query needs it (not a cache hit)
      m.query->set_aabb(lo - slack, hi + slack);
      m.candidates.clear();
      m.manager.collide(m.query.get(), &m, &Impl::collect);
      std::sort(m.candidates.begin(), m.candidates.end());
      cache.box = m.query->getAABB();
      cache.valid = true;
      cache.obstacles.assign(m.candidates.begin(), m.candidates.end());
    }
    m.candidates.clear();
    for (const int j : cache.obstacles)
      if (overlap(m.objects[static_cast<std::size_t>(j)]->getAABB(), box))
        m.candidates.push_back(j);
    m.last_candidates += static_cast<int>(m.candidates.size());
    for (const int j : m.candidates) m.narrow(P, i, j, margin, out);
    if (!m.terrain_objects.empty()) m.terrain_link(P, i, terrain_margin, nullptr, 0, out);
  }
}

void FclDetector::Impl::narrow(const LinkPose& P, int i, int j, double margin,
                               std::vector<ContactPoint>& out) {
  const Entry& e = obstacles[j];
  if (e.shape == Obstacle::Shape::Mesh)
    mesh_contact(P, i, j, margin, out);
  else
    analytic_contacts(e.analytic, P, shape(i), i, j, margin, out);
}

void FclDetector::detect_pair(const LinkPose& P, int link, int target, double margin,
                              std::vector<ContactPoint>& out) {
  Impl& m = *impl_;
  assert(link >= 0 && static_cast<std::size_t>(link) < m.links.size());
  if (is_terrain_target(target)) {
    const int piece = terrain_index(target);
    if (piece < static_cast<int>(m.terrain.size())) m.terrain_link(P, link, margin, &piece, 1, out);
  } else if (is_obstacle_target(target) && target < static_cast<int>(m.obstacles.size())) {
    m.narrow(P, link, target, margin, out);
  }
}

}  // namespace snake::geometry
