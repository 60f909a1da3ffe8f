#include "engine/ground.hpp"

namespace snake {

ContactPoint ground_contact(const Model& model, const LinkPose& P, int link, bool front) {
  ContactPoint c;
  set_ground_contact(model, P, link, front, c);
  return c;
}

}  // namespace snake
