// The scene's ground section (contract): absent, the paper's ground, the plane z = 0 with
// friction mu_T = 0.05; an object gives its fields; null means no ground at all.
#include "scene/scene_sections.hpp"

namespace snake::io {

void read_ground(ObjectReader& top, Errors& err, Model& model) {
  const json* gv = top.get("ground");
  model.has_ground = gv == nullptr || !gv->is_null();
  if (gv != nullptr && !gv->is_null() && !gv->is_object()) {
    err.add("ground", "must be an object or null");
    model.has_ground = false;
    return;
  }
  if (!model.has_ground) return;
  ObjectReader g(gv, "ground", err);  // gv == nullptr: the defaults
  g.number("friction", model.ground_friction.mu_T, Bound::NonNegative);
  double slope = 0.0, downhill = 0.0;
  if (g.number("slope_deg", slope, Bound::NonNegative) && !(slope < 90.0)) {
    g.fail("slope_deg", "must be < 90");
    slope = 0.0;
  }
  g.number("downhill_deg", downhill, Bound::Any);
  set_ground_slope(model, slope * kDegToRad, downhill * kDegToRad);
  // Anisotropic friction: friction_along and friction_across, both or neither, not with
  // friction (the ellipse's semi-axes; each > 0).
  const bool along = g.get("friction_along") != nullptr,
             across = g.get("friction_across") != nullptr;
  // Scales: friction_forward, friction_backward and friction_across, all three (forward is
  // toward the head), not with friction or friction_along.
  const bool forward = g.get("friction_forward") != nullptr,
             backward = g.get("friction_backward") != nullptr;
  FrictionLaw& law = model.ground_friction;
  if (forward || backward) {
    const bool ok_f = g.number("friction_forward", law.mu_along, Bound::Positive);
    const bool ok_b = g.number("friction_backward", law.mu_backward, Bound::Positive);
    const bool ok_c = across && g.number("friction_across", law.mu_across, Bound::Positive);
    if (!forward)
      g.fail("friction_forward", "must be given with ground.friction_backward");
    else if (!backward)
      g.fail("friction_backward", "must be given with ground.friction_forward");
    else if (!across)
      g.fail("friction_across", "must be given with ground.friction_forward and friction_backward");
    else if (along)
      g.fail("friction_along", "not together with ground.friction_forward and friction_backward");
    else if (g.get("friction") != nullptr)
      g.fail("friction", "not together with ground.friction_forward and friction_backward");
    else if (ok_f && ok_b && ok_c)
      law.kind = FrictionLaw::Kind::Scales;
  } else if (along || across) {
    const bool ok_a = g.number("friction_along", model.ground_friction.mu_along, Bound::Positive);
    const bool ok_c = g.number("friction_across", model.ground_friction.mu_across, Bound::Positive);
    if (!along)
      g.fail("friction_along", "must be given with ground.friction_across");
    else if (!across)
      g.fail("friction_across", "must be given with ground.friction_along");
    else if (g.get("friction") != nullptr)
      g.fail("friction", "not together with ground.friction_along and friction_across");
    else if (ok_a && ok_c)
      model.ground_friction.kind = FrictionLaw::Kind::Anisotropic;
  }
  g.finish();
}

}  // namespace snake::io
