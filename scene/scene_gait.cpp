// The scene's control and gait sections: PD gains (61)-(62), and the joint reference (63) with
// its vertical wave, or a table of joint angles (scene/gait_table.hpp).
#include <algorithm>

#include "scene/gait_table.hpp"
#include "scene/scene_sections.hpp"

namespace snake::io {
namespace {

// Defaults that depend on the gait type (README, "Gaits"): sidewinding adds a vertical wave a
// quarter period behind the horizontal one; rolling bends every joint alike (no phase offset)
// in both planes a quarter period apart, so the bend turns about the snake's axis.
void apply_gait_defaults(GaitParams& gait) {
  constexpr double kQuarter = 90.0 * kDegToRad;
  if (gait.type == GaitParams::Type::Sidewinding) {
    gait.A_v = 15.0 * kDegToRad;
    gait.phi_v = kQuarter;
  } else if (gait.type == GaitParams::Type::Rolling) {
    gait.A_h = 10.0 * kDegToRad;
    gait.delta_h = 0.0;
    gait.phi_v = kQuarter;
  }
}

// The gait object: the type sets the defaults of the fields it uses (the vertical wave's, and
// rolling's zero phase offsets), then the fields are read over them.
void read_gait_object(const json* obj, const std::string& base_dir, int n, Errors& err,
                      GaitParams& gait) {
  ObjectReader g(obj, "gait", err);
  std::string type;
  bool present = false;
  if (g.string("type", type, &present) && present) {
    if (type == "lateral_undulation") {
      gait.type = GaitParams::Type::LateralUndulation;
    } else if (type == "sidewinding") {
      gait.type = GaitParams::Type::Sidewinding;
    } else if (type == "rolling") {
      gait.type = GaitParams::Type::Rolling;
    } else if (type == "none") {
      gait.type = GaitParams::Type::None;
    } else if (type == "reference") {
      gait.type = GaitParams::Type::Reference;
    } else {
      g.fail("type", "unknown gait type " + in_quotes(type) +
                         " (expected lateral_undulation, sidewinding, rolling, none, reference)");
    }
  }
  apply_gait_defaults(gait);
  g.number("amplitude_deg", gait.A_h, Bound::Any, kDegToRad);
  g.number("frequency_deg_per_s", gait.omega_h, Bound::Any, kDegToRad);
  g.number("phase_offset_deg", gait.delta_h, Bound::Any, kDegToRad);
  g.number("direction_deg", gait.psi_h, Bound::Any, kDegToRad);
  g.number("ramp_time", gait.ramp_time, Bound::NonNegative);
  // The vertical wave's frequency and phase offset follow the horizontal one's unless given.
  gait.omega_v = gait.omega_h;
  gait.delta_v = gait.delta_h;
  if (gait.type == GaitParams::Type::Rolling) gait.A_v = gait.A_h;  // a circular bend by default
  g.number("vertical_amplitude_deg", gait.A_v, Bound::Any, kDegToRad);
  g.number("vertical_frequency_deg_per_s", gait.omega_v, Bound::Any, kDegToRad);
  g.number("vertical_phase_offset_deg", gait.delta_v, Bound::Any, kDegToRad);
  g.number("vertical_direction_deg", gait.psi_v, Bound::Any, kDegToRad);
  g.number("vertical_phase_deg", gait.phi_v, Bound::Any, kDegToRad);
  std::string file;
  bool file_present = false;
  const bool file_ok = g.string("file", file, &file_present);
  if (gait.type == GaitParams::Type::Reference) {
    if (!file_present) {
      g.fail("file", "required field missing (gait.type reference)");
    } else if (file_ok && file.empty()) {
      g.fail("file", "must not be empty");
    } else if (file_ok) {
      std::string message;
      if (g.existing_file("file", file, base_dir, gait.file) &&
          !load_gait_table(gait.file, file, std::max(n - 1, 0), gait, message))
        g.fail("file", message);
    }
  } else if (file_present) {
    g.fail("file", "only for gait.type reference");
  }
  g.finish();
}

}  // namespace

void read_control(ObjectReader& top, ControlParams& control) {
  ObjectReader c = top.object("control");
  c.number("kp_h", control.K_hp, Bound::NonNegative);
  c.number("kd_h", control.K_hd, Bound::NonNegative);
  c.number("kp_v", control.K_vp, Bound::NonNegative);
  c.number("kd_v", control.K_vd, Bound::NonNegative);
  std::string damping;
  bool present = false;
  if (c.string("damping", damping, &present) && present) {
    if (damping == "body") {
      control.damping = ControlParams::Damping::Body;
    } else if (damping == "joint") {
      control.damping = ControlParams::Damping::Joint;
    } else {
      c.fail("damping", "unknown damping " + in_quotes(damping) + " (expected body, joint)");
    }
  }
  c.boolean("implicit_damping", control.implicit_damping);
  c.finish();
}

void read_gait(ObjectReader& top, const std::string& base_dir, int n, Errors& err,
               GaitParams& gait) {
  const json* gv = top.get("gait");
  read_gait_object(gv != nullptr && gv->is_object() ? gv : nullptr, base_dir, n, err, gait);
  if (gv != nullptr && !gv->is_object()) err.add("gait", "must be an object");
}

}  // namespace snake::io
