#include "engine/controller.hpp"

#include "engine/gait.hpp"

namespace snake {

void GaitController::command(const ControlInput& in, JointCommand* out) {
  const GaitParams& gait = in.model.gait;
  const int nj = in.model.n - 1;
  if (gait.type == GaitParams::Type::Reference) {
    const TableSpan s = table_span(gait, nj, in.t);  // one search for all joints
    for (int j = 0; j < nj; ++j) out[j] = JointCommand{s.value(j), s.value(nj + j)};
    return;
  }
  for (int j = 0; j < nj; ++j)
    out[j] = JointCommand{alpha_h_ref(gait, j, in.t), alpha_v_ref(gait, j, in.t)};
}

}  // namespace snake
