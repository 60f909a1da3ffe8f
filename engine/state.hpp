// State: what changes during a run (t, q, u). Eq. (1)-(2).
#pragma once

#include <Eigen/Core>

namespace snake {

/// q = [q_1 .. q_n], q_i = (r_Gi in I, p_i = (e0, e1, e2, e3)): 7 numbers a link.
/// u = [u_1 .. u_n], u_i = (v_Gi in I, omega_i in B_i): 6 numbers a link.
struct State {
  double t = 0.0;     // time [s]
  Eigen::VectorXd q;  // 7n generalised coordinates [m, -]
  Eigen::VectorXd u;  // 6n velocities [m/s, rad/s]
};

}  // namespace snake
