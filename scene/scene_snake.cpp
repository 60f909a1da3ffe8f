// The scene's snake section: links, bodies (uniform or per link) and start; and the check that
// the snake does not start inside an obstacle.
#include <cmath>

#include "engine/kinematics.hpp"
#include "geometry/planar.hpp"
#include "scene/scene_limits.hpp"
#include "scene/scene_sections.hpp"

namespace snake::io {
namespace {

// Bounds that keep a scene runnable: 10000 links is far beyond any snake robot; larger values
// only arise from typos or fuzzing (they hung or ran out of memory). The other limits:
// scene/scene_limits.hpp.
constexpr int kMaxLinks = 10000;

// Model::bodies from the per-link arrays read (empty: that key was one number, the model's
// scalar). No array, or arrays that give every link the same body: uniform links (the scalars;
// the paper's arithmetic).
void set_link_bodies(Model& model, const std::vector<double>& L, const std::vector<double>& L_SC,
                     const std::vector<double>& L_GS, const std::vector<double>& m,
                     const std::vector<double>& Theta1, const std::vector<double>& Theta3) {
  model.bodies.clear();
  if (L.empty() && L_SC.empty() && L_GS.empty() && m.empty() && Theta1.empty() && Theta3.empty())
    return;
  auto pick = [](const std::vector<double>& v, double uniform, int i) {
    return v.empty() ? uniform : v[static_cast<size_t>(i)];
  };
  std::vector<LinkBody> bodies(static_cast<size_t>(model.n));
  bool same = true;
  for (int i = 0; i < model.n; ++i) {
    LinkBody& b = bodies[static_cast<size_t>(i)];
    b.L = pick(L, model.link.L, i);
    b.L_SC = pick(L_SC, model.link.L_SC, i);
    b.L_GS = pick(L_GS, model.link.L_GS, i);
    b.m = pick(m, model.link.m, i);
    b.Theta1 = pick(Theta1, model.link.Theta1, i);
    b.Theta3 = pick(Theta3, model.link.Theta3, i);
    const LinkBody& f = bodies.front();
    same = same && b.L == f.L && b.L_SC == f.L_SC && b.L_GS == f.L_GS && b.m == f.m &&
           b.Theta1 == f.Theta1 && b.Theta3 == f.Theta3;
  }
  if (same && !bodies.empty()) {
    model.link = bodies.front();
    return;
  }
  model.bodies = std::move(bodies);
}

}  // namespace

bool read_snake(ObjectReader& top, Model& model, StartParams& start) {
  bool geometry_ok = true;
  ObjectReader s = top.object("snake", &geometry_ok);
  const bool links_ok = s.integer("links", model.n, 1, kMaxLinks);
  geometry_ok = links_ok && geometry_ok;
  // Each body key: a number (every link) or an array of n (per-link bodies, beyond the paper).
  std::vector<double> L, L_SC, L_GS, m, Theta1, Theta3;
  const int n = links_ok ? model.n : 0;
  geometry_ok =
      s.number_or_links("link_length", model.link.L, L, n, Bound::Positive) && geometry_ok;
  geometry_ok =
      s.number_or_links("radius", model.link.L_SC, L_SC, n, Bound::Positive) && geometry_ok;
  geometry_ok =
      s.number_or_links("half_length", model.link.L_GS, L_GS, n, Bound::NonNegative) && geometry_ok;
  geometry_ok = s.number_or_links("mass", model.link.m, m, n, Bound::Positive) && geometry_ok;
  s.number_or_links("inertia_transverse", model.link.Theta1, Theta1, n, Bound::Positive);
  s.number_or_links("inertia_axial", model.link.Theta3, Theta3, n, Bound::Positive);
  set_link_bodies(model, L, L_SC, L_GS, m, Theta1, Theta3);
  bool start_ok = true;
  ObjectReader st = s.object("start", &start_ok);
  geometry_ok = start_ok && geometry_ok;
  geometry_ok = st.vector<2>("position", start.position) && geometry_ok;
  geometry_ok = st.number("heading_deg", start.heading, Bound::Any, kDegToRad) && geometry_ok;
  geometry_ok = st.number("height", start.height, Bound::Any) && geometry_ok;
  st.vector<3>("velocity", start.velocity);
  st.finish();
  s.finish();
  return geometry_ok;
}

// The snake of the contract's `start`: straight along the heading, link i (0-based, link n-1
// the head) centred at position + s_i heading (start_offsets: (i - (n-1)/2) L for uniform
// links), its axis at height + max L_SC. Reports every obstacle whose footprint comes closer
// than L_SC,i to some link's axis segment (S_R to S_F).
void check_start_overlap(const Model& model, const StartParams& start,
                         const std::vector<bool>& valid, Errors& err) {
  using geometry::V2;
  const V2 h(std::cos(start.heading), std::sin(start.heading));
  const std::vector<double> s_link = start_offsets(model);
  const double axis = start.height + model.max_radius();
  for (size_t j = 0; j < model.obstacles.size(); ++j) {
    if (!valid[j]) continue;
    for (int i = 0; i < model.n; ++i) {
      const LinkBody body = model.body(i);
      const double z_lo = axis - body.L_SC, z_hi = axis + body.L_SC;
      const V2 c = start.position + s_link[static_cast<size_t>(i)] * h;
      const V2 a = c - body.L_GS * h, b = c + body.L_GS * h;
      if (geometry::footprint_distance(model.obstacles[j], a, b, z_lo, z_hi) < body.L_SC) {
        err.add("obstacles[" + std::to_string(j) + "].center", "snake starts inside this obstacle");
        break;
      }
    }
  }
}

}  // namespace snake::io
