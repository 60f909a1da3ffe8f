#include "output/joint_writer.hpp"

#include "base/csv_number.hpp"
#include "engine/control.hpp"
#include "engine/gait.hpp"

namespace snake::io {

JointWriter::JointWriter(std::string path, double rate) : CsvWriter(std::move(path), rate) {}

Columns JointWriter::columns(const Model& model) {
  Columns c{{"t", "s", "time of the sample"}};
  for (int jn = 1; jn < model.n; ++jn) {
    const std::string k = std::to_string(jn), l = " of joint " + k + " (between links " + k +
                                                  " and " + std::to_string(jn + 1) + ")";
    c.push_back({"alpha_h_" + k, "rad", "measured horizontal cardan angle" + l + " (eq. 53)"});
    c.push_back({"alpha_v_" + k, "rad", "measured vertical cardan angle" + l + " (eq. 53)"});
    c.push_back(
        {"alpha_h_ref_" + k, "rad", "the gait's horizontal reference" + l + " at t (eq. 63)"});
    c.push_back({"alpha_v_ref_" + k, "rad", "the gait's vertical reference" + l + " at t"});
    c.push_back({"tau_h_" + k, "N m", "PD torque about e_y of the rear link" + l + " (eq. 61)"});
    c.push_back({"tau_v_" + k, "N m", "PD torque about e_x of the front link" + l + " (eq. 62)"});
  }
  return c;
}

void JointWriter::on_start(const Model& model, const Options&, const State&) {
  if (!open(columns(model))) return;
  poses_.resize(static_cast<std::size_t>(model.n));
  line_.reserve(1 + 6 * static_cast<std::size_t>(model.n), 1);
}

void JointWriter::on_sample(const Model& model, const State& s, const std::vector<ContactForce>&) {
  if (!writable()) return;
  link_poses(model, s.q, poses_.data());
  line_.clear();
  line_.number(s.t);
  for (int i = 0; i + 1 < model.n; ++i) {
    const LinkPose& P_i = poses_[static_cast<std::size_t>(i)];
    const LinkPose& P_n = poses_[static_cast<std::size_t>(i + 1)];
    // The gait's references at the row's t (a table's too: gait_reference reads every gait
    // type) and the PD law (61)-(62) on them; the measured angles come from the same R_rel as
    // the torques.
    const JointReference r = gait_reference(model.gait, model.n - 1, i, s.t);
    JointAngles a;
    const JointTorques tq =
        pd_torques(model.control, P_i, P_n, s.u.segment<3>(6 * i + 3),
                   s.u.segment<3>(6 * (i + 1) + 3), JointCommand{r.alpha_h, r.alpha_v}, &a);
    const double v[6] = {a.alpha_h, a.alpha_v, r.alpha_h, r.alpha_v, tq.tau_h, tq.tau_v};
    for (double x : v) line_.field(x);
  }
  line_.put('\n');
  write_row(line_.view());
}

}  // namespace snake::io
