#include "engine/contact.hpp"

namespace snake {

geometry::ContactWorld contact_world(const Model& model) {
  geometry::ContactWorld w;
  w.links.reserve(static_cast<std::size_t>(model.n));
  for (int i = 0; i < model.n; ++i) {
    const LinkBody& b = model.body(i);
    w.links.push_back(geometry::LinkShape{b.L_GS, b.L_SC});
  }
  w.obstacles = model.obstacles;
  w.terrain = model.terrain;
  w.has_ground = model.has_ground;
  w.ground_normal = model.ground_frame.col(2);
  return w;
}

}  // namespace snake
