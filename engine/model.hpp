// Model: the parameters of a run, constant while it runs (section VII of the paper).
// SI units throughout; angles in radians (the scene file's *_deg keys are converted on load).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/friction_law.hpp"
#include "geometry/shapes.hpp"  // Obstacle, TerrainPiece, LinkShape

namespace snake {

/// PD joint control gains of eqs. (61)-(62).
struct ControlParams {
  double K_hp = 400.0;  // horizontal proportional gain [N m / rad]
  double K_hd = 20.0;   // horizontal derivative gain [N m s / rad]
  double K_vp = 200.0;  // vertical proportional gain [N m / rad]
  double K_vd = 10.0;   // vertical derivative gain [N m s / rad]
  // What the derivative gains damp (beyond the paper): the body rates of (61)-(62),
  // -K_hd (omega_i)_2 and +K_vd (omega_(i+1))_1, or the joints' relative rates, -K_hd rate_h
  // and -K_vd rate_v (rate_h = (omega_i)_2 - (R_rel omega_(i+1))_2, rate_v = (R_rel^T omega_i)_1
  // - (omega_(i+1))_1, the rates the torques (52) do work on): passive, it only dissipates.
  enum class Damping { Body, Joint };
  Damping damping = Damping::Body;
  // Damping at the step's end velocity u_E instead of u_A (beyond the paper): the derivative
  // torques become a soft joint constraint of compliance 1 / (K_d dt), in the joint stage and
  // inside the contact problem (engine/joint_damping.hpp, engine/chain_delassus.hpp), stable at
  // any K_d dt.
  bool implicit_damping = false;
};

/// Reference joint angles (section V-B): serpenoid waves in both planes, or a table.
///   alpha_h_i,r = A_h sin(omega_h t + i delta_h) + psi_h                (eq. 63)
///   alpha_v_i,r = A_v sin(omega_v t + i delta_v + phi_v) + psi_v         (the vertical wave)
/// with i the 0-based joint index (the paper's i - 1). `LateralUndulation` has A_v = 0
/// whatever the vertical fields hold; `None` is all zeros; `Reference` interpolates `table`.
struct GaitParams {
  enum class Type { LateralUndulation, Sidewinding, Rolling, None, Reference };
  Type type = Type::LateralUndulation;
  double A_h = 30.0 * 3.14159265358979323846 / 180.0;      // amplitude A_h [rad]
  double omega_h = 60.0 * 3.14159265358979323846 / 180.0;  // angular frequency omega_h [rad/s]
  double delta_h = 50.0 * 3.14159265358979323846 / 180.0;  // phase offset delta_h [rad]
  double psi_h = 0.0;                                      // direction offset psi_h [rad]
  double A_v = 0.0;                                        // vertical amplitude A_v [rad]
  double omega_v = 60.0 * 3.14159265358979323846 / 180.0;  // vertical frequency omega_v [rad/s]
  double delta_v = 50.0 * 3.14159265358979323846 / 180.0;  // vertical phase offset delta_v [rad]
  double psi_v = 0.0;                                      // vertical direction offset psi_v [rad]
  double phi_v = 0.0;      // phase of the vertical wave relative to the horizontal one [rad]
  double ramp_time = 0.0;  // amplitudes ramp linearly from 0 over this time; 0 = off [s]
  // Reference: rows of (t, alpha_h_1..alpha_h_{n-1}, alpha_v_1..alpha_v_{n-1}) [s, rad], t
  // strictly increasing; linear interpolation in t, the first row held before it, the last after.
  std::vector<double> table_t;       // row times
  std::vector<double> table_values;  // row-major, 2 (n-1) values a row
  std::string file;                  // where the table came from (display only)
};

/// The body of one link (section II; the paper's links are all alike, section VII).
struct LinkBody {
  double L = 0.269;        // L_i, joint-to-joint length of the link [m]
  double L_SC = 0.0795;    // radius of the link capsule [m]
  double L_GS = 0.1016;    // distance from G_i to the sphere centres S_F, S_R [m]
  double m = 7.0;          // link mass m_i [kg]
  double Theta1 = 0.0450;  // transverse moment of inertia Theta_1 [kg m^2]
  double Theta3 = 0.0055;  // axial moment of inertia Theta_3 [kg m^2]
};

/// The snake and its world. Links are uniform, as in the paper's section VII, unless
/// `bodies` holds one LinkBody per link (beyond the paper). Every user of a link's
/// parameters reads them through body(i).
struct Model {
  int n = 11;  // number of links n [-]
  // The uniform link: every link's body while `bodies` is empty, unused otherwise (the
  // paper's section VII values). Set it here; read any link's parameters through body(i).
  LinkBody link;
  // Per-link bodies, index i = 0 (link 1, the tail) .. n-1 (link n, the head); empty: uniform.
  std::vector<LinkBody> bodies;

  bool uniform() const { return bodies.empty(); }
  /// The body of link i (0-based).
  const LinkBody& body(int i) const {
    return bodies.empty() ? link : bodies[static_cast<std::size_t>(i)];
  }
  /// The largest capsule radius max_i L_SC,i [m].
  double max_radius() const;
  /// sum_i m_i [kg].
  double total_mass() const;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // acceleration of gravity [m/s^2]
  bool has_ground = true;  // ground plane present: z = 0, or the inclined plane below
  // The snake's friction law on the ground and the terrain (engine/friction_law.hpp): the
  // paper's isotropic mu_T = 0.05 by default, or the anisotropic ellipse (beyond the paper; the
  // paper's (58) allows it).
  FrictionLaw ground_friction;
  // Inclined ground (beyond the paper): the plane through the origin with unit normal
  // ground_frame.col(2), tangents ground_frame.col(0), col(1) (the friction directions). It is
  // the identity (the paper's z = 0 plane, tangents e_x, e_y) unless ground_slope != 0; see
  // set_ground_slope(). Gravity is not tilted with it.
  double ground_slope = 0.0;     // angle of the plane to the horizontal [rad]
  double ground_downhill = 0.0;  // direction of steepest descent, from e_x^I about e_z^I [rad]
  Eigen::Matrix3d ground_frame = Eigen::Matrix3d::Identity();
  std::vector<Obstacle> obstacles;    // nu obstacles, index j = 0..nu-1 (1-based in outputs)
  std::vector<TerrainPiece> terrain;  // static ground pieces, k = 0.. (terrain_K in outputs)
  ControlParams control;
  GaitParams gait;
};

/// Sets ground_slope, ground_downhill and ground_frame: the rotation about the horizontal axis
/// e_z x d (d = the downhill direction) by the slope angle, which takes e_z to the normal
/// n = sin(slope) d + cos(slope) e_z and e_x, e_y to the plane's tangents.
void set_ground_slope(Model& model, double slope, double downhill);

/// Where the snake starts (contract: straight along the heading, lowest points at `height`).
struct StartParams {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // centre of gravity (x, y) [m]
  double heading = 0.0;                                // direction of the head [rad]
  double height = 0.0;                                 // z of the lowest points [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // translational velocity, every link [m/s]
};

}  // namespace snake
