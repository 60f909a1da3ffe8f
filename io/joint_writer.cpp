#include "io/joint_writer.hpp"

#include "engine/control.hpp"
#include "engine/gait.hpp"
#include "io/csv_number.hpp"

namespace snake::io {

JointWriter::JointWriter(std::string path, double rate) : path_(std::move(path)), rate_(rate) {}

void JointWriter::on_start(const Model& model, const Options&, const State&) {
  if (!file_.open(path_, error_)) return;
  std::string h = "t";
  for (int j = 1; j < model.n; ++j) {
    const std::string k = std::to_string(j);
    h += ",alpha_h_" + k + ",alpha_v_" + k + ",alpha_h_ref_" + k + ",alpha_v_ref_" + k + ",tau_h_" +
         k + ",tau_v_" + k;
  }
  h += "\n";
  file_.write(h);
  poses_.resize(static_cast<std::size_t>(model.n));
  line_.reserve(1 + 6 * static_cast<std::size_t>(model.n), 1);
}

void JointWriter::on_sample(const Model& model, const State& s, const std::vector<ContactForce>&) {
  if (!file_.is_open() || file_.failed()) return;
  link_poses(model, s.q, poses_.data());
  line_.clear();
  line_.number(s.t);
  for (int i = 0; i + 1 < model.n; ++i) {
    const LinkPose& P_i = poses_[static_cast<std::size_t>(i)];
    const LinkPose& P_n = poses_[static_cast<std::size_t>(i + 1)];
    const JointAngles a = joint_angles(P_i.R, P_n.R);
    const JointTorques tq = pd_torques(model, P_i, P_n, s.u.segment<3>(6 * i + 3),
                                       s.u.segment<3>(6 * (i + 1) + 3), i, s.t);
    const double v[6] = {
        a.alpha_h, a.alpha_v, alpha_h_ref(model.gait, i, s.t), alpha_v_ref(model.gait, i, s.t),
        tq.tau_h,  tq.tau_v};
    for (double x : v) line_.field(x);
  }
  line_.put('\n');
  file_.write(line_.view());
}

void JointWriter::on_finish(const Model&, const State&, const RunResult&) {
  if (file_.is_open()) file_.commit(error_);
}

}  // namespace snake::io
